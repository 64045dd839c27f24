"""Coherent four-wheel response, RMS by three methods, H2, closed forms."""

import math
import warnings

import control
import numpy as np
import pytest
import scipy.signal as ss

from railride._errors import ModelError, ParameterError, TrackError, WeightingError
from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters
from railride.analysis.random_response import coherent_input, integration_grid, ride_metric, speed_sweep, track_response_rms, output_psd
from railride.comfort.indices import ride_index
from railride.analysis.frequency_response import h2_norm, sine_response, transmissibility
from railride.track.spectra import TRACK_SPECTRA, random_profile, track_spectrum, wheel_delays

Z = ["z_w1", "z_w2", "z_w3", "z_w4"]


@pytest.fixture(scope="module")
def model():
    return HalfVehicle()


@pytest.fixture(scope="module")
def model0():
    return HalfVehicle(VehicleParameters().scaled(primary=0, secondary=0))


def _erri_closed_forms(name):
    d = TRACK_SPECTRA[name]
    g, a, b = d["A_v"] * d["Omega_c"] ** 2, d["Omega_r"], d["Omega_c"]
    var = g * math.pi / (2 * a * b * (a + b))

    def cos_int(dist):   # integral_0^inf S(x) cos(x d) dx
        return g / (b * b - a * a) * (math.pi / 2) * (math.exp(-a * dist) / a - math.exp(-b * dist) / b)
    return var, cos_int


# ----------------------------------------------------------------- H2
def test_h2_first_order_and_structural_removal():
    a = 3.0
    G = control.ss([[-a]], [[1.0]], [[1.0]], [[0.0]])
    assert h2_norm(G) ** 2 == pytest.approx(1 / (2 * a), rel=1e-12)     # white noise -> 1/(s+a)
    # add an uncontrollable integrator seen by the output: control.norm says inf, we do not
    Gi = control.ss([[-a, 0], [0, 0]], [[1.0], [0.0]], [[1.0, 1.0]], [[0.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert not math.isfinite(control.norm(Gi, 2))
    assert h2_norm(Gi) ** 2 == pytest.approx(1 / (2 * a), rel=1e-10)
    with pytest.warns(RuntimeWarning, match="D != 0"):
        assert h2_norm(control.ss([[-a]], [[1.0]], [[1.0]], [[1.0]])) == math.inf
    # a controllable and observable integrator: genuinely infinite
    with pytest.warns(RuntimeWarning, match="marginal"):
        assert h2_norm(control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]])) == math.inf


# ------------------------------------------------- delays, by hand
def _two_wheel_system():
    D = np.array([[1.0, 1.0, 0, 0], [1.0, -1.0, 0, 0]])
    return control.ss(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), D, inputs=Z,
                      outputs=["sum", "diff"])


@pytest.mark.parametrize("speed", [5.0, 120.0, 500.0])
def test_two_wheel_sum_and_difference_closed_form(speed):
    # y = z(t) +- z(t - tau): PSD (2 +- 2 cos(w tau)) S_t; w tau = Omega * 2 l_b, so
    # var = 2 sigma^2 +- 2 integral S(x) cos(2 l_b x) dx, independent of speed.
    sys = _two_wheel_system()
    var, cos_int = _erri_closed_forms("erri-low")
    d = 2 * VehicleParameters().l_b
    for out, sign in (("sum", 1), ("diff", -1)):
        exact = math.sqrt(2 * var + sign * 2 * cos_int(d))
        # covariance: Lyapunov + expm, exact up to rounding
        assert track_response_rms(sys, out, "erri-low", speed, method="covariance") == pytest.approx(exact, rel=1e-9)
        # frequency integral: tolerance 2e-4 (grid/quadrature, see the convergence test)
        assert track_response_rms(sys, out, "erri-low", speed) == pytest.approx(exact, rel=2e-4)
    # four independent noises would give 2 sigma^2 for both: the coherent answer differs a lot
    assert track_response_rms(sys, "diff", "erri-low", 120.0) < 0.5 * math.sqrt(2 * var)


def test_coherent_sum_by_whole_periods_and_by_a_time_shift(model):
    # Kernel analysis.random_response.coherent_sum (the one coherent sum). At a frequency whose
    # period divides every delay, every phasor is 1 and the sum is sum_i H_i; a common extra
    # delay d multiplies the sum by exp(-j 2 pi f d) (a pure time shift). Independent of the
    # implementation: H from the model's direct solve, the phasors written here.
    from railride.analysis.random_response import coherent_response, coherent_sum
    tau = np.array([0.0, 0.5, 1.5, 2.0])                       # s; period 0.5 s divides each
    f = np.array([2.0, 4.0])                                   # Hz
    H = model.frequency_response(f, Z, ["z_front_ddot"]).response[0]      # (4, n_f)
    atol = 1e-13 * np.abs(H).sum()          # the wheels partly cancel: roundoff of the terms, not the sum
    np.testing.assert_allclose(coherent_sum(H, f, tau), H.sum(axis=0), rtol=1e-12, atol=atol)
    d = 0.0123
    np.testing.assert_allclose(coherent_sum(H, f, tau + d), np.exp(-2j * np.pi * f * d) * H.sum(axis=0),
                               rtol=1e-12, atol=atol)
    # batched leading axes (designs), and the public entry for a model
    assert coherent_sum(np.stack([H, 2 * H]), f, tau).shape == (2, 2)
    fk = np.array([0.7, 1.3])
    tau_v = wheel_delays(model.params, 120.0)
    Hk = model.frequency_response(fk, Z, ["z_front_ddot"]).response[0]
    expected = sum(Hk[i] * np.exp(-2j * np.pi * fk * tau_v[i]) for i in range(4))
    np.testing.assert_allclose(coherent_response(model, "z_front_ddot", fk, 120.0), expected, rtol=1e-12)


def test_coherent_input_vector():
    f = np.array([0.0, 0.5, 2.0])
    tau = wheel_delays(None, 90.0)
    E = coherent_input(f, tau)
    assert E.shape == (4, 3)
    np.testing.assert_allclose(E[:, 0], 1.0)
    np.testing.assert_allclose(E[2, 1], np.exp(-1j * 2 * np.pi * 0.5 * 0.7))


# ------------------------------------------- three independent methods
def _simulate_theta(model, prof, speed, t_record, dt):
    sys = model.statespace(inputs=Z, outputs=["theta_c_ddot"])
    t_warm = 30.0
    t = np.arange(-t_warm, t_record, dt)
    u = prof.wheel_inputs(model.params, speed, t).T
    _, y, _ = ss.lsim((sys.A, sys.B, sys.C, sys.D), u, t - t[0])
    return y[t >= 0]


@pytest.mark.parametrize("amplitudes", ["gaussian", "deterministic"])
def test_time_simulation_frequency_and_covariance_agree(model, amplitudes):
    speed, v = 120.0, 120.0 / 3.6
    dx = 0.25
    t_record = 300.0
    L = v * t_record
    prof = random_profile("erri-low", length_m=L, dx_m=dx, seed=2024, amplitudes=amplitudes)
    y = _simulate_theta(model, prof, speed, t_record, dx / v)
    rms_sim = math.sqrt(np.mean(y ** 2))
    rms_cov = track_response_rms(model, "theta_c_ddot", "erri-low", speed, method="covariance")
    rms_frq = track_response_rms(model, "theta_c_ddot", "erri-low", speed)
    assert rms_frq == pytest.approx(rms_cov, rel=2e-4)
    # statistics of the record: harmonic k carries variance m_k = |H_c(f_k)|^2 S dOmega,
    # exponentially distributed for Gaussian coefficients -> std of the sample variance is
    # sqrt(sum m_k^2); the harmonics below the profile's Nyquist only are represented.
    k = np.arange(1, int(round(L / dx)) // 2)
    fk = k * v / prof.length_m
    Hc = np.sum(model.frequency_response(fk, inputs=Z, outputs=["theta_c_ddot"]).response[0]
                * coherent_input(fk, wheel_delays(model.params, speed)), axis=0)
    m_k = np.abs(Hc) ** 2 * track_spectrum("erri-low").spatial_psd(2 * np.pi * k / prof.length_m) \
        * 2 * np.pi / prof.length_m
    rel_std_rms = 0.5 * math.sqrt(np.sum(m_k ** 2)) / m_k.sum()
    # discretisation: lsim with linear interpolation at dt = 7.5 ms, profile sampled at 0.25 m
    disc = 0.01
    tol = (4 * rel_std_rms if amplitudes == "gaussian" else 0.0) + disc
    assert rms_sim == pytest.approx(rms_cov, rel=tol)
    if amplitudes == "deterministic":
        # one full period: the sample variance is the Riemann sum sum m_k, no randomness
        assert rms_sim == pytest.approx(math.sqrt(m_k.sum()), rel=disc)


def test_frequency_grid_convergence(model):
    # Doubling every density of the grid changes the result by < 5e-5 (relative):
    # the stated accuracy of the default grid.
    base = track_response_rms(model, "theta_c_ddot", "erri-high", 200.0)
    fine = track_response_rms(model, "theta_c_ddot", "erri-high", 200.0, points_per_decade=200,
                              points_per_period=32)
    assert fine == pytest.approx(base, rel=5e-5)
    cov = track_response_rms(model, "theta_c_ddot", "erri-high", 200.0, method="covariance")
    assert fine == pytest.approx(cov, rel=5e-5)


def test_pade_error_is_reported_and_shrinks(model):
    exact = track_response_rms(model, "theta_c_ddot", "erri-low", 120.0, method="covariance")
    errs = []
    for order in (2, 10, 14):
        r = ride_metric(model, "theta_c_ddot", "erri-low", 120.0, method="pade", pade_order=order)
        assert r.pade_relative_error == pytest.approx(r.rms / exact - 1, abs=1e-12)
        errs.append(abs(r.pade_relative_error))
    assert errs[2] < errs[1] < errs[0]
    assert errs[2] < 0.01
    with pytest.raises(ParameterError, match="pade_order"):
        ride_metric(model, "theta_c_ddot", "erri-low", 120.0, method="pade", pade_order=30)


# -------------------------------- every output, rigid modes, speeds
@pytest.mark.slow
def test_every_output_zero_weights_frequency_equals_covariance(model0):
    # 120 km/h, all 66 outputs; rigid-body x modes (zero weights) are removed as
    # uncontrollable; tolerance 1e-3 (grid accuracy ~1e-4, see above).
    for out in model0.outputs:
        a = track_response_rms(model0, out, "erri-high", 120.0)
        b = track_response_rms(model0, out, "erri-high", 120.0, method="covariance")
        assert math.isfinite(a) and a == pytest.approx(b, rel=1e-3, abs=1e-15), out
    # x_c, x_b1 are decoupled from vertical inputs at zero longitudinal weights: exactly 0
    assert track_response_rms(model0, "x_c", "erri-high", 120.0) == 0.0
    assert track_response_rms(model0, "x_b1_ddot", "erri-high", 120.0, method="covariance") == 0.0


SUBSET = ["theta_c_ddot", "z_c_ddot", "z_front_ddot", "z_centre_ddot", "z_rear_ddot", "z_c", "x_c",
          "x_c_dot", "theta_b1_ddot", "deflection_z1_w4", "damper_force_z1_w1", "force_x2_front"]


@pytest.mark.slow
@pytest.mark.parametrize("speed", [5.0, 500.0])
@pytest.mark.parametrize("weights", [{}, {"primary": 0, "secondary": 0}])
def test_extreme_speeds_subset(speed, weights):
    m = HalfVehicle(VehicleParameters().scaled(**weights))
    for out in SUBSET:
        a = track_response_rms(m, out, "erri-low", speed)
        b = track_response_rms(m, out, "erri-low", speed, method="covariance")
        assert math.isfinite(a) and a == pytest.approx(b, rel=1e-3, abs=1e-15), out


def test_floor_points_parallelogram_identity(model):
    # z_front = z_c'' + l_c theta'', z_rear = z_c'' - l_c theta'' for any input, so
    # var(front) + var(rear) = 2 var(z_c'') + 2 l_c^2 var(theta''), and var(centre) = var(z_c'').
    r = {o: track_response_rms(model, o, "erri-low", 160.0, method="covariance") ** 2
         for o in ("z_front_ddot", "z_rear_ddot", "z_centre_ddot", "z_c_ddot", "theta_c_ddot")}
    lc = model.params.l_c
    assert r["z_front_ddot"] + r["z_rear_ddot"] == pytest.approx(
        2 * r["z_c_ddot"] + 2 * lc ** 2 * r["theta_c_ddot"], rel=1e-9)
    assert r["z_centre_ddot"] == pytest.approx(r["z_c_ddot"], rel=1e-12)


def test_statespace_path_equals_model_path(model):
    # A plain StateSpace (as an active-suspension closed loop would be) gives the same RMS.
    sys = model.statespace(inputs=Z + ["x_w1"], outputs=["theta_c_ddot", "z_c"])
    for out in ("theta_c_ddot", "z_c"):
        for method in ("frequency", "covariance"):
            a = track_response_rms(sys, out, "erri-low", 120.0, method=method)
            b = track_response_rms(model, out, "erri-low", 120.0, method=method)
            assert a == pytest.approx(b, rel=2e-4), (out, method)


def test_unbounded_variance_is_a_clear_error():
    # y = integral of z_w1: a marginal mode, excited and seen -> unbounded under ERRI
    sys = control.ss([[0.0]], [[1.0, 0, 0, 0]], [[1.0]], [[0, 0, 0, 0]], inputs=Z, outputs=["y"])
    for method in ("frequency", "covariance"):
        with pytest.raises(TrackError, match="unbounded variance"):
            track_response_rms(sys, "y", "erri-low", 100.0, method=method)
    # FRA is used with a long-wavelength cut-off: finite by the frequency method ...
    assert math.isfinite(track_response_rms(sys, "y", "fra-4", 100.0))
    # ... and not a rational spectrum for the covariance method
    with pytest.raises(TrackError, match="rational"):
        track_response_rms(sys, "y", "fra-4", 100.0, method="covariance")


def test_unstable_system_is_error():
    sys = control.ss([[1.0]], [[1.0, 0, 0, 0]], [[1.0]], [[0, 0, 0, 0]], inputs=Z, outputs=["y"])
    with pytest.raises(ModelError, match="unstable"):
        track_response_rms(sys, "y", "erri-low", 100.0, method="covariance")


# --------------------------------------------------------- weighting
def test_weighted_rms_methods_agree_and_custom_weighting(model):
    a = track_response_rms(model, "theta_c_ddot", "erri-low", 120.0, weighting="We")
    b = track_response_rms(model, "theta_c_ddot", "erri-low", 120.0, weighting="We", method="covariance")
    assert a == pytest.approx(b, rel=5e-4)
    # a TF weighting equal to 1 gives the unweighted result
    one = control.tf([1.0], [1.0])
    assert track_response_rms(model, "z_c_ddot", "erri-low", 80.0, weighting=one, method="covariance") == \
        pytest.approx(track_response_rms(model, "z_c_ddot", "erri-low", 80.0, method="covariance"), rel=1e-12)
    with pytest.raises(WeightingError):
        track_response_rms(model, "z_c_ddot", "erri-low", 80.0, weighting="Wzz")
    with pytest.raises(WeightingError, match="improper"):
        track_response_rms(model, "z_c_ddot", "erri-low", 80.0, weighting=control.tf([1.0, 0.0], [1.0]))


# ------------------------------------------------------ sine, metrics
def test_sine_response_against_time_simulation(model):
    r = sine_response(model, "theta_c_ddot", frequency_hz=1.0, amplitude=0.01)
    sys = model.statespace(inputs=["z_w1"], outputs=["theta_c_ddot"])
    t = np.arange(0, 60.0, 0.002)
    _, y, _ = ss.lsim((sys.A, sys.B, sys.C, sys.D), 0.01 * np.sin(2 * np.pi * t), t)
    last = y[t > 50.0]                                         # 10 cycles after the transient
    assert r.amplitude == pytest.approx(0.5 * (last.max() - last.min()), rel=1e-3)
    assert r.rms == pytest.approx(r.amplitude / math.sqrt(2), rel=1e-15)
    assert r.ride_index == pytest.approx(4.42 * r.rms ** 0.3, rel=1e-15)


def test_ride_index_eq1():
    assert ride_index(1.0) == pytest.approx(4.42)
    assert ride_index(0.01) == pytest.approx(4.42 * 0.01 ** 0.3)
    with pytest.raises(ParameterError):
        ride_index(-1.0)


def test_ride_metric_and_sweep(model):
    r = ride_metric(model, "theta_c_ddot", "erri-low", 120.0, weighting="We")
    assert r.to_dict()["weighting"] == "We" and r.ride_index == pytest.approx(4.42 * r.rms ** 0.3)
    sw = speed_sweep(model, "theta_c_ddot", "erri-low", [60.0, 120.0], method="covariance")
    assert sw.rms[1] == pytest.approx(track_response_rms(model, "theta_c_ddot", "erri-low", 120.0,
                                                         method="covariance"), rel=1e-12)


def test_output_psd_integrates_to_rms_and_transmissibility(model):
    f = integration_grid(track_spectrum("erri-low"), 120.0, model.params, points_per_period=64, f_max_hz=200.0)
    p = output_psd(model, "theta_c_ddot", "erri-low", 120.0, frequency_hz=f)
    from railride.analysis.random_response import integrate_psd

    assert math.sqrt(integrate_psd(f, p.psd, from_zero=True)) == pytest.approx(p.rms, rel=1e-3)
    tr = transmissibility(model, "theta_c_ddot", "track", [1.0, 2.0], speed_kmh=120.0)
    H = model.frequency_response([1.0, 2.0], inputs=Z, outputs=["theta_c_ddot"]).response[0]
    np.testing.assert_allclose(tr.response, np.sum(H * coherent_input([1.0, 2.0], wheel_delays(None, 120.0)), 0))
    assert any(abs(m["frequency_hz"] - 1.1018) < 1e-3 for m in tr.modes)   # body pitch mode


def test_bad_inputs(model):
    with pytest.raises(TrackError, match="speed_kmh"):
        track_response_rms(model, "theta_c_ddot", "erri-low", 0.0)
    with pytest.raises(ModelError, match="unknown"):
        track_response_rms(model, "nope", "erri-low", 10.0)
    with pytest.raises(ParameterError, match="method"):
        track_response_rms(model, "theta_c", "erri-low", 10.0, method="magic")
    with pytest.raises(ModelError, match="missing"):
        track_response_rms(model.statespace(inputs=["z_w1"], outputs=["z_c"]), "z_c", "erri-low", 10.0)
    with pytest.raises(TrackError, match="unknown"):
        track_response_rms(model, "z_c", "erri-mid", 10.0)
    with pytest.raises(TrackError, match="speed_kmh"):
        transmissibility(model, "z_c", "track")


def test_inner_functions_take_a_resolved_spectrum():
    # The track is resolved once, at the entry: the integration grid refuses a name or a path
    # (ArgumentTypeError, a TypeError, naming the argument), and takes the spectrum object.
    from railride._errors import ArgumentTypeError
    from railride.analysis._spectral import resolved_spectrum

    with pytest.raises(ArgumentTypeError, match=r"track: expected a resolved TrackSpectrum.*'erri-low'"):
        integration_grid("erri-low", 120.0)
    with pytest.raises(TypeError, match="track"):
        resolved_spectrum("tables/my-track.csv")
    s = track_spectrum("erri-low")
    assert resolved_spectrum(s) is s
    assert integration_grid(s, 120.0).size > 0
