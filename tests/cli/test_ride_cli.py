"""CLI: railride ride / psd / bode -- JSON, figures, exit codes."""

import json

import pytest

from railride.cli import main
from railride.vehicle.model import HalfVehicle
from railride.analysis.random_response import track_response_rms


def run(capsys, *argv):
    try:
        rc = main(list(argv))
    except SystemExit as exc:        # argparse refuses a bad option value (exit status 2)
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


def test_ride_json_keys_and_values(capsys):
    rc, out, err = run(capsys, "ride", "--track", "erri-low", "--speed", "120", "--output", "theta_c_ddot",
                       "--weighting", "We", "--json")
    assert rc == 0 and err == ""
    d = json.loads(out)
    assert {"rms", "method", "track", "speed_kmh", "output", "weighting"} <= set(d)
    # a We-weighted pitch acceleration is neither Sperling's W_z nor the paper's (unweighted) pitch index
    assert not {"ride_index", "sperling_wz", "paper_pitch_index"} & set(d)
    assert d["method"] == "frequency" and d["track"] == "erri-low" and d["weighting"] == "We"
    expected = track_response_rms(HalfVehicle(), "theta_c_ddot", "erri-low", 120.0, weighting="We",
                                  method="covariance")
    assert d["rms"] == pytest.approx(expected, rel=1e-3)            # independent exact method


def test_ride_weights_and_formulation_reach_the_model(capsys):
    rc, out, _ = run(capsys, "ride", "--track", "erri-high", "--speed", "80", "--output", "z_front_ddot",
                     "--primary", "0", "--secondary", "0", "--formulation", "paper", "--method", "covariance",
                     "--json")
    from railride.vehicle.parameters import VehicleParameters

    m = HalfVehicle(VehicleParameters().scaled(primary=0, secondary=0), "paper")
    assert rc == 0
    assert json.loads(out)["rms"] == pytest.approx(
        track_response_rms(m, "z_front_ddot", "erri-high", 80.0, method="covariance"), rel=1e-12)


def test_ride_sweep_table_plot_and_json(capsys, tmp_path):
    png = tmp_path / "sweep.png"
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speeds", "40:300:4", "--output", "theta_c_ddot",
                     "--out", str(png), "--json")
    assert rc == 0
    d = json.loads(out)
    assert d["speed_kmh"] == pytest.approx([40, 126.6667, 213.3333, 300], rel=1e-5)
    assert len(d["rms"]) == len(d["paper_pitch_index"]) == 4
    assert png.stat().st_size > 1000 and png.read_bytes()[:4] == b"\x89PNG"
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speeds", "60,120", "--output", "theta_c_ddot")
    assert rc == 0 and "paper pitch index" in out and len(out.strip().splitlines()) == 4


def test_ride_pade_reports_error(capsys):
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speed", "120", "--output", "theta_c_ddot",
                     "--method", "pade", "--pade-order", "10", "--json")
    assert rc == 0 and abs(json.loads(out)["pade_relative_error"]) < 0.01


def test_ride_speeds_pade_reports_the_error_at_each_speed(capsys):
    # --speeds with --method pade used to print no error (20 % at 40 km/h with order 6)
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speeds", "40,300", "--output", "theta_c_ddot",
                     "--method", "pade", "--json")
    assert rc == 0
    d = json.loads(out)
    assert d["pade_relative_error"][0] > 0.1 > abs(d["pade_relative_error"][1])
    for v, rms, err in zip(d["speed_kmh"], d["rms"], d["pade_relative_error"]):
        exact = track_response_rms(HalfVehicle(), "theta_c_ddot", "erri-low", v, method="covariance")
        assert rms / (1 + err) == pytest.approx(exact, rel=1e-9)       # the error is against the exact RMS
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speeds", "40,300", "--output", "theta_c_ddot")
    assert rc == 0 and "Pade" not in out and "pade_relative_error" not in out


@pytest.mark.parametrize("argv, match", [
    (["--track", "erri-low", "--speed", "0", "--output", "theta_c_ddot"], "--speed: expected a finite speed > 0"),
    (["--track", "erri-low", "--speed", "-5", "--output", "theta_c_ddot"], "--speed: expected a finite speed > 0"),
    (["--track", "nowhere", "--speed", "100", "--output", "theta_c_ddot"], "unknown"),
    (["--track", "erri-low", "--speed", "100", "--output", "theta_c_dddot"], "unknown"),
    (["--track", "fra-4", "--speed", "100", "--output", "theta_c_ddot", "--method", "covariance"], "rational"),
    (["--track", "erri-low", "--output", "theta_c_ddot"], "--speed"),
    (["--track", "erri-low", "--speed", "100", "--speeds", "1:2:2", "--output", "z_c"], "both"),
    (["--track", "erri-low", "--speed", "100", "--output", "z_c", "--weighting", "Wq"], "weighting"),
])
def test_ride_bad_input_one_line_exit_2(capsys, argv, match):
    rc, out, err = run(capsys, "ride", *argv)
    assert rc == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and match in err and "Traceback" not in err


def test_malformed_table_exit_2_and_good_table(capsys, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("wavenumber [rad/m],psd [m^2/(rad/m)]\n0.1,1e-4\nabc,2\n")
    rc, _, err = run(capsys, "ride", "--track", str(bad), "--speed", "100", "--output", "z_c")
    assert rc == 2 and "line 3" in err and len(err.strip().splitlines()) == 1
    good = tmp_path / "good.csv"
    good.write_text("# flat table\nwavenumber [rad/m],psd [m^2/(rad/m)]\n0.05,1e-6\n5,1e-6\n")
    rc, out, _ = run(capsys, "ride", "--track", str(good), "--speed", "100", "--output", "z_c", "--json")
    assert rc == 0 and json.loads(out)["rms"] > 0


def test_max_wavelength_on_a_table_and_inf(capsys, tmp_path):
    # --max-wavelength was ignored for a CSV table, and 'inf' (which its message offered) refused
    import numpy as np

    from railride.track.spectra import track_spectrum

    om = np.geomspace(2 * np.pi / 1000, 2 * np.pi / 0.05, 400)
    table = tmp_path / "erri.csv"
    table.write_text("wavenumber [rad/m],psd [m^2/(rad/m)]\n" + "\n".join(
        f"{a:.17g},{b:.17g}" for a, b in zip(om, track_spectrum("erri-low").spatial_psd(om))))

    def rms(*extra):
        rc, out, err = run(capsys, "ride", "--speed", "120", "--output", "z_front_ddot", "--json", *extra)
        assert rc == 0, err
        return json.loads(out)["rms"]

    whole, cut = rms("--track", str(table)), rms("--track", str(table), "--max-wavelength", "50")
    named = rms("--track", "erri-low", "--max-wavelength", "50")
    assert cut < whole and cut == pytest.approx(named, rel=1e-4)     # the table's log-log interpolation
    assert rms("--track", "erri-low", "--max-wavelength", "inf") == rms("--track", "erri-low")
    rc, _, err = run(capsys, "ride", "--track", str(table), "--speed", "120", "--output", "z_c",
                     "--max-wavelength", "0.01")
    assert rc == 2 and "--max-wavelength: track table 'erri.csv' covers wavelengths 0.05-1000 m" in err


def test_no_partial_figure_on_error(capsys, tmp_path):
    png = tmp_path / "x.png"
    rc, _, _ = run(capsys, "psd", "--track", "erri-low", "--speed", "100", "--output", "nope", "--out", str(png))
    assert rc == 2 and not png.exists() and list(tmp_path.iterdir()) == []


def test_psd_designs_and_speeds(capsys, tmp_path):
    pdf = tmp_path / "psd.pdf"
    rc, out, _ = run(capsys, "psd", "--track", "erri-low", "--speed", "120", "--output", "theta_c_ddot",
                     "--weighting", "We", "--compare", "primary=0,secondary=0", "primary=1,secondary=1",
                     "--out", str(pdf), "--points", "200", "--json")
    assert rc == 0 and pdf.read_bytes()[:4] == b"%PDF"
    d = json.loads(out)
    assert [c["label"] for c in d["curves"]] == ["primary=0,secondary=0", "primary=1,secondary=1"]
    assert len(d["frequency_hz"]) == 200 and all(len(c["psd"]) == 200 for c in d["curves"])
    rc, out, _ = run(capsys, "psd", "--track", "fra-4", "--speeds", "80,160", "--output", "z_rear_ddot",
                     "--points", "50", "--json")
    assert rc == 0 and [c["speed_kmh"] for c in json.loads(out)["curves"]] == [80.0, 160.0]
    # one design of --compare (or of changed weights) at several speeds keeps its name beside each speed
    rc, out, _ = run(capsys, "psd", "--track", "erri-low", "--speeds", "40,80", "--output", "theta_c_ddot",
                     "--compare", "primary=0", "--points", "50", "--json")
    assert rc == 0 and [c["label"] for c in json.loads(out)["curves"]] == ["primary=0, 40 km/h", "primary=0, 80 km/h"]
    rc, out, _ = run(capsys, "psd", "--track", "erri-low", "--speeds", "40,80", "--output", "theta_c_ddot",
                     "--points", "50", "--json")
    assert rc == 0 and [c["label"] for c in json.loads(out)["curves"]] == ["40 km/h", "80 km/h"]
    rc, _, err = run(capsys, "psd", "--track", "erri-low", "--speed", "1", "--output", "z_c",
                     "--compare", "tertiary=2")
    assert rc == 2 and "--compare" in err


def test_bode_png_json_and_track_input(capsys, tmp_path):
    png = tmp_path / "bode.png"
    rc, out, err = run(capsys, "bode", "--wheel", "z_w1", "--output", "theta_c_ddot", "--compare",
                       "primary=0,secondary=0", "primary=1,secondary=1", "--out", str(png))
    assert rc == 0 and png.read_bytes()[:4] == b"\x89PNG" and "modes" in out
    rc, out, _ = run(capsys, "bode", "--wheel", "track", "--speed", "120", "--output", "z_front_ddot",
                     "--points", "20", "--json")
    d = json.loads(out)
    assert rc == 0 and d["speed_kmh"] == 120.0 and len(d["designs"][0]["magnitude"]) == 20
    rc, _, err = run(capsys, "bode", "--wheel", "track", "--output", "z_c")
    assert rc == 2 and "--speed" in err
    rc, _, err = run(capsys, "bode", "--wheel", "z_w9", "--output", "z_c")
    assert rc == 2 and "z_w9" in err
