"""Comfort indices under their honest names in ride/psd JSON and text; resonance peaks in bode/psd."""

import json

import numpy as np
import pytest

from railride.analysis.frequency_response import Transmissibility
from railride.analysis.random_response import RideMetric, SpeedSweep
from railride.cli import main

_INDEX_KEYS = {"ride_index", "sperling_wz", "paper_pitch_index"}


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("weighting", ["Wb", "Wk", "Wd"])
def test_ride_iso_weighted_has_no_sperling_or_ride_index_key(capsys, weighting):
    rc, out, err = run(capsys, "ride", "--track", "erri-low", "--speed", "100", "--output", "z_front_ddot",
                       "--weighting", weighting, "--json")
    assert rc == 0 and err == ""
    d = json.loads(out)
    assert not _INDEX_KEYS & set(d) and not any("sperling" in k for k in d)
    # ISO 2631-1 Annex C: below 0.315 m/s^2 "not uncomfortable" (the weighted rms here is ~0.04-0.05)
    assert d["rms"] < 0.315 and d["iso2631_comfort"] == "not uncomfortable"


def test_ride_iso_weighted_text_says_no_sperling(capsys):
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speed", "100", "--output", "z_front_ddot",
                     "--weighting", "Wb")
    assert rc == 0 and "Sperling" not in out and "ride index" not in out and "ISO 2631-1" in out


def test_ride_pitch_unweighted_is_the_paper_pitch_index(capsys):
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speed", "100", "--output", "theta_c_ddot",
                     "--json")
    d = json.loads(out)
    assert rc == 0 and "sperling_wz" not in d
    # Eq. (1) by hand on the reported rms, under its one key
    assert d["paper_pitch_index"] == pytest.approx(4.42 * d["rms"] ** 0.3, rel=1e-12)
    assert "ride_index" not in d
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speed", "100", "--output", "theta_c_ddot")
    assert "paper pitch index" in out and "Sperling" not in out


def test_ride_sperling_weighted_translational_is_wz(capsys):
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speed", "100", "--output", "z_front_ddot",
                     "--weighting", "sperling-vertical", "--json")
    d = json.loads(out)
    assert rc == 0 and "paper_pitch_index" not in d
    assert d["sperling_wz"] == pytest.approx(4.42 * d["rms"] ** 0.3, rel=1e-12) and "ride_index" not in d


def test_ride_unweighted_floor_has_no_index(capsys):
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speed", "100", "--output", "z_front_ddot",
                     "--json")
    assert rc == 0 and not _INDEX_KEYS & set(json.loads(out))


def test_ride_speeds_iso_weighted_json_and_table(capsys):
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speeds", "80,120", "--output", "z_front_ddot",
                     "--weighting", "Wb", "--json")
    d = json.loads(out)
    assert rc == 0 and not _INDEX_KEYS & set(d) and len(d["iso2631_comfort"]) == 2
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speeds", "80,120", "--output", "theta_c_ddot",
                     "--json")
    d = json.loads(out)
    assert d["paper_pitch_index"] == pytest.approx([4.42 * r ** 0.3 for r in d["rms"]], rel=1e-12)
    assert "ride_index" not in d


def test_ride_metric_to_dict_by_hand():
    # hand-built results: the keys depend on the signal only, the values on Eq. (1) of the rms
    r = RideMetric(0.7, 4.42 * 0.7 ** 0.3, "frequency", "t", 100.0, "z_front_ddot", "Wb", "m/s^2 (Wb-weighted)")
    d = r.to_dict()
    assert not _INDEX_KEYS & set(d)
    assert d["iso2631_comfort"] == "fairly uncomfortable"       # Annex C: 0.5-1 m/s^2, only band at 0.7
    r = RideMetric(0.5, 4.42 * 0.5 ** 0.3, "frequency", "t", 100.0, "z_rear_ddot", "sperling-lateral",
                   "m/s^2 (sperling-lateral-weighted)")
    assert r.to_dict()["sperling_wz"] == pytest.approx(4.42 * 0.5 ** 0.3)
    s = SpeedSweep(np.array([50.0, 60.0]), np.array([0.01, 0.02]), 4.42 * np.array([0.01, 0.02]) ** 0.3,
                   "theta_c_ddot", "t", "frequency", None, "rad/s^2")
    d = s.to_dict()
    assert s.index_key == "paper_pitch_index" and "ride_index" not in d
    assert d["paper_pitch_index"] == pytest.approx(4.42 * np.array([0.01, 0.02]) ** 0.3, rel=1e-15)


def test_peaks_never_the_grid_edge():
    f = np.geomspace(0.1, 50, 400)
    rising = Transmissibility(f, (1 + 1j) * f ** 2, "y", "z_w1")               # rises to the grid end
    assert rising.peaks == []
    res = Transmissibility(f, 1 / (1 - (f / 2.0) ** 2 + 0.1j * f / 2.0), "y", "z_w1")   # zeta 0.05 at 2 Hz
    pk = res.peaks
    # closed form: |H| peaks at fn sqrt(1 - 2 zeta^2) = 1.99499 Hz, |H|max = 1/(2 zeta sqrt(1-zeta^2)) = 10.0125;
    # tolerance 0.5 % for the 400-point grid refined by a parabola
    assert len(pk) == 1 and pk[0].frequency_hz == pytest.approx(2.0 * np.sqrt(1 - 2 * 0.05 ** 2), rel=5e-3)
    assert pk[0].magnitude == pytest.approx(1 / (0.1 * np.sqrt(1 - 0.05 ** 2)), rel=5e-3)
    assert res.to_dict()["peaks"][0]["frequency_hz"] == pk[0].frequency_hz


def test_bode_json_peaks_are_interior_and_text_names_them(capsys):
    rc, out, _ = run(capsys, "bode", "--output", "theta_c_ddot", "--json")
    d = json.loads(out)
    f = np.asarray(d["frequency_hz"])
    assert rc == 0 and d["peaks"] and d["peaks"] == d["designs"][0]["peaks"]
    for p in d["peaks"]:
        assert f[0] < p["frequency_hz"] < f[-1] and set(p) == {"frequency_hz", "magnitude"}
    mag = np.asarray(d["designs"][0]["magnitude"])
    k = int(np.argmin(abs(f - d["peaks"][0]["frequency_hz"])))
    assert mag[k] >= mag[k - 1] or mag[k] >= mag[k + 1]                     # a local maximum of the data
    rc, out, _ = run(capsys, "bode", "--output", "theta_c_ddot")
    assert "resonance peaks" in out and f"{f[-1]:.3g} Hz;" not in out


def test_bode_says_no_interior_peak(capsys):
    # below every mode (lowest 0.67 Hz) the pitch acceleration per metre rises like f^2: no interior peak
    rc, out, _ = run(capsys, "bode", "--output", "theta_c_ddot", "--fmin", "0.01", "--fmax", "0.1")
    assert rc == 0 and "no interior peak" in out
    rc, out, _ = run(capsys, "bode", "--output", "theta_c_ddot", "--fmin", "0.01", "--fmax", "0.1", "--json")
    assert json.loads(out)["peaks"] == []


def test_psd_json_peaks_and_index(capsys):
    rc, out, _ = run(capsys, "psd", "--track", "erri-low", "--speed", "100", "--output", "theta_c_ddot",
                     "--json")
    d = json.loads(out)
    c = d["curves"][0]
    f = np.asarray(d["frequency_hz"])
    assert rc == 0 and c["paper_pitch_index"] == pytest.approx(4.42 * c["rms"] ** 0.3, rel=1e-12)
    assert c["peaks"] and all(f[0] < p["frequency_hz"] < f[-1] for p in c["peaks"])
    rc, out, _ = run(capsys, "psd", "--track", "erri-low", "--speed", "100", "--output", "z_front_ddot",
                     "--weighting", "Wb", "--json")
    assert not _INDEX_KEYS & set(json.loads(out)["curves"][0])


def test_index_key_is_the_one_rule():
    # comfort.naming.index_key: Eq. (1) is Sperling's W_z only after a Sperling weighting of a
    # translational acceleration, the paper pitch index only on the unweighted body pitch
    # acceleration, and no index otherwise (the table of the module docstring, by hand).
    from railride.comfort.naming import index_key
    assert index_key("z_front_ddot", "sperling-vertical", "m/s^2") == "sperling_wz"
    assert index_key("theta_c_ddot", None, "rad/s^2") == "paper_pitch_index"
    assert index_key("theta_c_ddot", "sperling-vertical", "rad/s^2") is None
    assert index_key("z_front_ddot", None, "m/s^2") is None
    assert index_key("z_front_ddot", "Wb", "m/s^2") is None
