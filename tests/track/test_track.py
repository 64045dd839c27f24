"""Track spectra, spatial -> temporal conversion, delays, profiles, tables."""

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from railride._errors import TrackError
from railride.vehicle.parameters import VehicleParameters
from railride.analysis.frequency_response import h2_norm
from railride.track.spectra import (TRACK_SPECTRA, TrackSpectrum, load_track, random_profile,
                            track_spectrum, wheel_delays)

DATA = Path(__file__).parents[1] / "data"


def _rows(name):
    with open(DATA / name) as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


# ------------------------------------------------------------ constants
def test_erri_high_matches_gensys_table():
    # GENSYS lists the ORE B176 high level in m^2/(1/m); S_n(n) = 2 pi S(2 pi n).
    # Tolerance 2e-4: the table has 5 significant digits.
    s = track_spectrum("erri-high")
    for row in _rows("erri_b176_high_gensys.csv"):
        n = 1.0 / float(row["wavelength_m"])
        expected = float(row["psd_m2_per_cycle_per_m"])
        got = 2 * math.pi * float(s.spatial_psd(2 * math.pi * n))
        assert got == pytest.approx(expected, rel=2e-4), row


def test_erri_low_is_high_scaled_by_av_ratio():
    # Same Omega_c, Omega_r; A_v 4.032e-7 vs 1.080e-6 m rad (ERRI B176).
    om = np.geomspace(1e-3, 10, 7)
    ratio = track_spectrum("erri-low").spatial_psd(om) / track_spectrum("erri-high").spatial_psd(om)
    np.testing.assert_allclose(ratio, 4.032e-7 / 1.080e-6, rtol=1e-12)


def test_fra_constants_and_formula_by_hand():
    for row in _rows("fra_class_parameters.csv"):
        s = track_spectrum(f"fra-{row['class']}")
        av = float(row["A_v_cm2_rad_per_m"]) * 1e-4        # cm^2 -> m^2
        oc = float(row["Omega_c_rad_per_m"])
        # at Omega = Omega_c: k A Oc^2 / (Oc^2 * 2 Oc^2) = k A / (2 Oc^2)
        assert float(s.spatial_psd(oc)) == pytest.approx(0.25 * av / (2 * oc ** 2), rel=1e-12)
        assert s.max_wavelength_m == pytest.approx(100.0)
        assert float(s.spatial_psd(2 * math.pi / 101.0)) == 0.0     # below the cut-off


# --------------------------------------------------------- conversions
@pytest.mark.parametrize("speed", [5.0, 120.0, 500.0])
def test_temporal_psd_is_spatial_psd_transformed(speed):
    v = speed / 3.6
    f = np.array([0.01, 0.3, 2.0, 17.0])
    s = track_spectrum("erri-low")
    np.testing.assert_allclose(s.temporal_psd(f, speed), (2 * np.pi / v) * s.spatial_psd(2 * np.pi * f / v),
                               rtol=1e-14)


def _rational_variance(g, a, b):
    # integral_0^inf g / ((x^2+a^2)(x^2+b^2)) dx = g pi / (2 a b (a + b))
    return g * math.pi / (2 * a * b * (a + b))


def _fra_variance(name, lam_max):
    d = TRACK_SPECTRA[name]
    k, av, oc = d["k"], d["A_v"], d["Omega_c"]
    o0 = 2 * math.pi / lam_max
    # k A Oc^2 / (x^2 (x^2 + Oc^2)) = k A (1/x^2 - 1/(x^2 + Oc^2)), integrated from o0
    return k * av * (1 / o0 - (math.pi / 2 - math.atan(o0 / oc)) / oc)


@pytest.mark.parametrize("name", list(TRACK_SPECTRA))
@pytest.mark.parametrize("speed", [5.0, 500.0])
def test_variance_on_integration_grid_matches_closed_form(name, speed):
    # The same grid + integration rule + [0, f_lo] rectangle the RMS engine uses.
    # Tolerance 1e-4: the piecewise power-law rule on 100 points/decade (error ~ h^2/12 of
    # the log-log curvature, h = ln(10)/100).
    from railride.analysis.random_response import integrate_psd, integration_grid

    s = track_spectrum(name)
    f = integration_grid(s, speed, points_per_period=0)
    var = integrate_psd(f, s.temporal_psd(f, speed), from_zero=s.min_wavenumber == 0)
    d = TRACK_SPECTRA[name]
    if d["form"] == "erri":
        expected = _rational_variance(d["A_v"] * d["Omega_c"] ** 2, d["Omega_r"], d["Omega_c"])
    else:
        expected = _fra_variance(name, 100.0)
    # the grid stops at 100 corners above Omega_c: the missing tail ~ (1/3)(1/100)^3 of the rest
    assert var == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize("name", ["erri-low", "erri-high", "fra-3"])
@pytest.mark.parametrize("speed", [5.0, 120.0, 500.0])
def test_shaping_filter_psd_and_lyapunov_variance(name, speed):
    s = track_spectrum(name)
    if not s.is_rational:
        with pytest.raises(TrackError, match="regularised"):
            s.shaping_filter(speed)
        s = s.regularised()                                   # Omega^2 -> Omega^2 + (2 pi/100)^2
    G = s.shaping_filter(speed)
    # one-sided PSD of the output of unit-intensity white noise: 2 |G(j w)|^2
    f = np.geomspace(1e-3, 100, 9)
    h = np.array([G(2j * np.pi * fk)[0, 0] for fk in f])
    np.testing.assert_allclose(2 * np.abs(h) ** 2, s.temporal_psd(f, speed), rtol=1e-10)
    # variance by Lyapunov (h2_norm) against the closed form of the spatial integral
    assert h2_norm(G[0, 0]) ** 2 == pytest.approx(_rational_variance(s.gain, s.a, s.b), rel=1e-10)


def test_regularised_fra_close_to_original_at_short_wavelengths():
    s = track_spectrum("fra-4")
    r = s.regularised()
    om = 2 * math.pi / np.array([10.0, 5.0, 1.0])              # wavelengths <= 100 m / 10
    np.testing.assert_allclose(r.spatial_psd(om), s.spatial_psd(om), rtol=0.011)


# --------------------------------------------------------------- delays
def test_wheel_delays_by_hand():
    p = VehicleParameters()                     # 2 l_b = 2.5 m, 2 l_c = 17.5 m
    np.testing.assert_allclose(wheel_delays(p, 90.0), [0, 2.5 / 25, 17.5 / 25, 20.0 / 25])
    p2 = p.replace(l_c=5.0, l_b=1.0)
    np.testing.assert_allclose(wheel_delays(p2, 36.0), [0, 0.2, 1.0, 1.2])


@pytest.mark.parametrize("bad", [0.0, -10.0, float("nan"), float("inf"), "fast"])
def test_bad_speed_is_track_error(bad):
    with pytest.raises(TrackError, match="speed_kmh"):
        wheel_delays(None, bad)
    with pytest.raises(TrackError, match="speed_kmh"):
        track_spectrum("erri-low").temporal_psd([1.0], bad)


def test_unknown_track_and_bad_cutoffs():
    with pytest.raises(TrackError, match="unknown"):
        track_spectrum("erri-medium")
    with pytest.raises(TrackError, match="unknown"):
        load_track("nonexistent")
    with pytest.raises(TrackError, match="max_wavelength_m"):
        track_spectrum("fra-2", max_wavelength_m=math.inf)      # unbounded at Omega -> 0
    with pytest.raises(TrackError, match="max_wavelength_m"):
        track_spectrum("fra-2", max_wavelength_m=-3)
    assert track_spectrum("fra-2", max_wavelength_m=300).min_wavenumber == pytest.approx(2 * math.pi / 300)


# -------------------------------------------------------------- profiles
def test_random_profile_deterministic_amplitudes_variance_exact():
    s = track_spectrum("erri-low")
    prof = random_profile(s, length_m=2000.0, dx_m=0.5, seed=1, amplitudes="deterministic")
    L = prof.length_m
    k = np.arange(1, prof.position_m.size // 2)
    expected = np.sum(s.spatial_psd(2 * np.pi * k / L)) * 2 * np.pi / L   # sum S dOmega
    assert np.var(prof.elevation_m) + np.mean(prof.elevation_m) ** 2 == pytest.approx(expected, rel=1e-10)
    # and the Riemann sum is close to the closed-form variance (lowest harmonic 2 pi / 2000 m)
    d = TRACK_SPECTRA["erri-low"]
    assert expected == pytest.approx(_rational_variance(d["A_v"] * d["Omega_c"] ** 2, d["Omega_r"],
                                                        d["Omega_c"]), rel=0.05)


def test_random_profile_gaussian_variance_within_statistical_tolerance():
    s = track_spectrum("erri-high")
    prof = random_profile(s, length_m=20000.0, dx_m=0.5, seed=7)
    L = prof.length_m
    k = np.arange(1, prof.position_m.size // 2)
    m_k = s.spatial_psd(2 * np.pi * k / L) * 2 * np.pi / L
    # each harmonic's variance is exponential with mean m_k: std of the sum = sqrt(sum m_k^2)
    tol = 4 * np.sqrt(np.sum(m_k ** 2))
    assert abs(np.mean(prof.elevation_m ** 2) - m_k.sum()) < tol
    # periodogram averaged over wavenumber bands matches the spectrum (band of 200 harmonics:
    # relative std 1/sqrt(200) = 7 %, tolerance 4 sigma)
    Z = np.fft.rfft(prof.elevation_m) / prof.position_m.size
    per = 2 * np.abs(Z[1:-1]) ** 2 / (2 * np.pi / L)                # one-sided, m^2/(rad/m)
    for lo in (10, 1000, 5000):
        band = slice(lo, lo + 200)
        ratio = per[band].mean() / s.spatial_psd(2 * np.pi * k[band] / L).mean()
        assert ratio == pytest.approx(1.0, abs=4 / np.sqrt(200))


def test_profile_wheel_inputs_are_shifted_copies():
    prof = random_profile("erri-low", length_m=1000.0, dx_m=0.25, seed=3)
    t = np.arange(0, 10, 0.0075)                                  # 120 km/h: V dt = 0.25 m
    u = prof.wheel_inputs(None, 120.0, t)
    np.testing.assert_allclose(u[1, 10:], u[0, :-10], atol=1e-15)   # 2.5 m = 10 samples
    np.testing.assert_allclose(u[3, 80:], u[0, :-80], atol=1e-15)   # 20 m = 80 samples


def test_random_profile_bad_arguments():
    with pytest.raises(TrackError):
        random_profile("erri-low", length_m=1.0, dx_m=0.5)
    with pytest.raises(TrackError, match="amplitudes"):
        random_profile("erri-low", length_m=100.0, amplitudes="uniform")


# ---------------------------------------------------------- user tables
def _write(tmp_path, text, name="t.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_csv_table_unit_conversion(tmp_path):
    # A table of erri-low written in mm^2/(1/m) against cycles/m: converting back by hand,
    # S [m^2/(rad/m)] = S_n [mm^2/(1/m)] * 1e-6 / (2 pi), Omega = 2 pi n.
    ref = track_spectrum("erri-low")
    n = np.geomspace(0.005, 2.0, 40)
    Sn_mm = ref.spatial_psd(2 * np.pi * n) * 2 * np.pi * 1e6
    lines = ["# synthetic table for the test", "wavenumber [1/m],psd [mm^2/(1/m)]"]
    lines += [f"{a:.12e},{b:.12e}" for a, b in zip(n, Sn_mm)]
    t = TrackSpectrum.from_csv(_write(tmp_path, "\n".join(lines)))
    assert t.kind == "table" and t.min_wavenumber == pytest.approx(2 * np.pi * 0.005)
    np.testing.assert_allclose(t.spatial_psd(2 * np.pi * n), ref.spatial_psd(2 * np.pi * n), rtol=1e-10)
    # outside the table: zero (stated convention)
    assert float(t.spatial_psd(2 * np.pi * 3.0)) == 0.0
    # log-log interpolation between points stays within the curvature of the spectrum (~1 %)
    mid = np.sqrt(n[:-1] * n[1:]) * 2 * np.pi
    np.testing.assert_allclose(t.spatial_psd(mid), ref.spatial_psd(mid), rtol=0.01)
    # the same numbers with units given as arguments (no header)
    body = "\n".join(f"{a:.12e},{b:.12e}" for a, b in zip(n, Sn_mm))
    t2 = TrackSpectrum.from_csv(_write(tmp_path, body, "u.csv"), wavenumber_unit="1/m", psd_unit="mm^2/(1/m)")
    np.testing.assert_allclose(t2.psd, t.psd)
    # two-sided declared: doubled
    t3 = TrackSpectrum.from_csv(_write(tmp_path, body, "v.csv"), wavenumber_unit="1/m",
                                psd_unit="mm^2/(1/m)", sided="two")
    np.testing.assert_allclose(t3.psd, 2 * t.psd)


@pytest.mark.parametrize("text, match", [
    ("1,2\n2,3\n", "not declared"),
    ("wavenumber [rad/m],psd [m^2/(rad/m)]\n1,2\nx,3\n", "line 3"),
    ("wavenumber [rad/m],psd [m^2/(rad/m)]\n1,2,3\n2,3,4\n", "2 columns"),
    ("wavenumber [rad/m],psd [m^2/(rad/m)]\n2,2\n1,3\n", "strictly increasing"),
    ("wavenumber [rad/m],psd [m^2/(rad/m)]\n1,2\n2,0\n", "PSD values > 0"),
    ("wavenumber [rad/m],psd [m^2/(rad/m)]\n1,2\n", "at least 2 rows"),
    ("wavenumber [furlong],psd [m^2/(rad/m)]\n1,2\n2,3\n", "wavenumber_unit"),
    ("wavenumber [rad/m],psd [m^3]\n1,2\n2,3\n", "psd_unit"),
    ("wavenumber [rad/m],psd [m^2/(rad/m)]\n1,nan\n2,3\n", "finite"),
])
def test_malformed_tables_are_track_errors(tmp_path, text, match):
    with pytest.raises(TrackError, match=match):
        TrackSpectrum.from_csv(_write(tmp_path, text))


def test_table_units_contradicting_header(tmp_path):
    p = _write(tmp_path, "wavenumber [rad/m],psd [m^2/(rad/m)]\n1,2\n2,3\n")
    with pytest.raises(TrackError, match="contradicts"):
        TrackSpectrum.from_csv(p, wavenumber_unit="1/m")
    with pytest.raises(TrackError, match="cannot read"):
        TrackSpectrum.from_csv(tmp_path / "missing.csv")


def test_csv_table_takes_the_cut_off_wavelengths(tmp_path):
    # --max-wavelength used to be dropped for a table: now its band is narrowed, as a named
    # spectrum's is. A table of erri-low (0.05-1000 m) cut at 50 m equals erri-low cut at 50 m.
    ref = track_spectrum("erri-low")
    om = np.geomspace(2 * np.pi / 1000, 2 * np.pi / 0.05, 400)
    lines = ["wavenumber [rad/m],psd [m^2/(rad/m)]"] + [f"{a:.17g},{b:.17g}" for a, b in zip(om, ref.spatial_psd(om))]
    path = _write(tmp_path, "\n".join(lines))
    cut = load_track(str(path), max_wavelength_m=50.0)
    named = load_track("erri-low", max_wavelength_m=50.0)
    assert cut.min_wavenumber == named.min_wavenumber == 2 * np.pi / 50.0
    assert cut.max_wavenumber == om[-1]                     # the table's own upper limit stays
    # at the table's own rows (no interpolation between them): zero below the cut, the table above
    below, above = om[om < 2 * np.pi / 50.0][-2:], om[om > 2 * np.pi / 50.0][[0, 100, -1]]
    assert cut.spatial_psd(below).tolist() == [0.0, 0.0]
    np.testing.assert_allclose(cut.spatial_psd(above), named.spatial_psd(above), rtol=1e-12)
    # a short cut-off narrows the top; inf and one beyond the table change nothing
    assert load_track(str(path), min_wavelength_m=1.0).max_wavenumber == 2 * np.pi
    for lam in (np.inf, 5000.0):
        assert load_track(str(path), max_wavelength_m=lam).min_wavenumber == om[0]
    with pytest.raises(TrackError, match=r"max_wavelength_m: track table 't\.csv' covers wavelengths "
                                         r"0\.05-1000 m; expected a cut-off that leaves a band of it, got 0\.01 m"):
        load_track(str(path), max_wavelength_m=0.01)
    with pytest.raises(TrackError, match=r"max_wavelength_m: expected a wavelength > 0 m \(or inf\), got -3"):
        load_track(str(path), max_wavelength_m=-3)
