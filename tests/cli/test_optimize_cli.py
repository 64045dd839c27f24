"""``railride sweep`` and ``railride optimize``: JSON, figures, exit codes, no partial files."""

import json

import numpy as np
import pytest

from railride.cli import main
from railride.design.sweeps import sweep

FAST = ["--popsize", "6", "--maxiter", "15"]


def _json(capsys, argv, rc=0):
    assert main(argv) == rc
    out, err = capsys.readouterr()
    assert err == ""
    assert out.count("\n") == 1          # exactly one JSON object, nothing else
    return json.loads(out)


def test_sweep_json_equals_library(capsys):
    d = _json(capsys, ["sweep", "--primary", "0:3:4", "--secondary", "0,1,2", "--json"])
    ref = sweep(np.linspace(0, 3, 4), [0.0, 1.0, 2.0])
    np.testing.assert_allclose(d["rms"], ref.rms, rtol=1e-15)
    lib = dict(ref.optimum)
    lib["paper_pitch_index"] = lib.pop("ride_index")        # the library's attribute name -> the index's key
    assert d["optimum"] == pytest.approx(lib)
    # Eq. (1) by hand on the optimum's RMS, under the index's one key
    assert d["optimum"]["paper_pitch_index"] == pytest.approx(4.42 * d["optimum"]["rms"] ** 0.3, rel=1e-12)
    assert "ride_index" not in d and "ride_index" not in d["optimum"]
    assert d["case"] == "sine" and d["frequency_hz"] == 1.0 and d["amplitude"] == 0.01


def test_sweep_workers_equal_serial(capsys):
    a = _json(capsys, ["sweep", "--primary", "0:3:5", "--secondary", "0:3:5", "--json"])
    b = _json(capsys, ["sweep", "--primary", "0:3:5", "--secondary", "0:3:5", "--workers", "2", "--json"])
    np.testing.assert_allclose(b["rms"], a["rms"], rtol=1e-13)


def test_sweep_text_and_map(tmp_path, capsys):
    out = tmp_path / "map.png"
    assert main(["sweep", "--primary", "0:3:7", "--secondary", "0:3:7", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "optimum" in text and "paper pitch index" in text and out.stat().st_size > 1000


@pytest.mark.parametrize("argv,match", [
    (["sweep", "--primary", "3:-1:4"], "primary"),
    (["sweep", "--primary", "0:3"], "LO:HI:N"),
    (["sweep", "--output", "theta_x"], "theta_x"),
    (["sweep", "--amplitude", "-1"], "amplitude"),
    (["sweep", "--weighting", "nope"], "nope"),
])
def test_sweep_bad_input_exit_2(argv, match, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and match in err and "Traceback" not in err


def test_optimize_json_keys(capsys):
    d = _json(capsys, ["optimize", "--grid", "11", "--json", *FAST])
    assert set(d["optimum"]) == {"primary", "secondary"}
    for key in ("paper_pitch_index", "objective", "evaluations", "baseline", "grid_check", "feasible"):
        assert key in d
    assert "ride_index" not in json.dumps(d)                             # one key per value
    assert set(d["baseline"]) == {"as_given", "no_longitudinal"}
    assert d["grid_check"]["points"] == 121 and d["grid_check"]["no_worse"] is True
    assert d["paper_pitch_index"] <= d["grid_check"]["paper_pitch_index"] + 1e-6
    assert d["objective"]["name"] == "pitch" and d["objective"]["unit"] == "rad/s^2"


def test_optimize_coefficients_per_variable_bounds(capsys):
    d = _json(capsys, ["optimize", "--variables", "coefficients", "--bounds", "0:1,0:2,0:1,0:2",
                       "--grid", "3", "--json", *FAST])
    assert set(d["optimum"]) == {"k_1x", "c_1x", "k_2x", "c_2x"}
    assert d["bounds"]["c_1x"] == [0.0, 2.0]
    for k, (lo, hi) in d["bounds"].items():
        assert lo <= d["optimum"][k] <= hi


def test_optimize_infeasible_exit_1_with_report(capsys):
    d = _json(capsys, ["optimize", "--max", "bogie-pitch=1e-9", "--grid", "3", "--json", *FAST], rc=1)
    assert d["feasible"] is False and d["constraints"][0]["satisfied"] is False


def test_optimize_pareto_and_figure(tmp_path, capsys):
    out = tmp_path / "opt.png"
    d = _json(capsys, ["optimize", "--grid", "7", "--bounds", "0:3", "--pareto", "bogie-pitch,damper-force",
                       "--out", str(out), "--json", *FAST])
    assert set(d["pareto"]) == {"bogie-pitch", "damper-force"}
    front = d["pareto"]["damper-force"]["front"]
    assert front[-1]["damper-force"] == 0.0 and d["pareto"]["damper-force"]["unit"] == "N"
    assert out.stat().st_size > 1000


def test_optimize_text_output(capsys):
    assert main(["optimize", "--grid", "5", "--max", "damper-force=2000", "--pareto", "damper-force", *FAST]) == 0
    text = capsys.readouterr().out
    assert "grid check" in text and "vehicle as given" in text and "damper-force <= 2000" in text
    assert "Pareto front" in text


@pytest.mark.parametrize("argv,match", [
    (["--bounds", "3:1"], "LO < HI"),
    (["--bounds", "1:1"], "LO < HI"),
    (["--bounds=-1:2"], ">= 0"),
    (["--bounds", "0:1,0:2,0:3"], "expected one LO:HI or 2"),
    (["--max", "body-roll=1"], "body-roll"),
    (["--max", "bogie-pitch=-1"], "limit > 0"),
    (["--max", "bogie-pitch"], "NAME=LIMIT"),
    (["--pareto", "comfort"], "comfort"),
    (["--grid", "1"], "--grid"),
    (["--case", "track", "--speeds", "100,x"], "--speeds"),
])
def test_optimize_bad_input_exit_2(argv, match, capsys):
    try:
        rc = main(["optimize", *argv, *FAST])
    except SystemExit as exc:        # argparse refuses a bad option value (here --speeds)
        rc = exc.code
    assert rc == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and match in err


def test_unknown_objective_is_argparse_error(capsys):
    with pytest.raises(SystemExit) as e:
        main(["optimize", "--objective", "comfort"])
    assert e.value.code == 2
    assert "comfort" in capsys.readouterr().err


def test_bad_figure_name_leaves_no_file(tmp_path, capsys):
    out = tmp_path / "fig.txt"
    assert main(["optimize", "--out", str(out), *FAST]) == 2
    assert not out.exists() and list(tmp_path.iterdir()) == []
    assert main(["sweep", "--out", str(tmp_path / "nodir" / "m.png")]) == 2
    assert list(tmp_path.iterdir()) == []
