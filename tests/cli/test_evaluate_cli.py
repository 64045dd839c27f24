"""The ``weighting`` and ``evaluate`` commands, and CSV validation."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from railride._errors import SignalError
from railride.cli import main
from railride.comfort.measured import load_measurement
from railride.comfort.filters import weighting_response

FS = 1000.0


def _write(path, header, columns, fmt="%.9g"):
    data = np.column_stack(columns)
    np.savetxt(path, data, delimiter=",", header=",".join(header), comments="", fmt=fmt)
    return str(path)


@pytest.fixture
def record(tmp_path):
    t = np.arange(0, 20, 1 / FS)
    x = 0.2 * np.sin(2 * np.pi * 1.0 * t)
    y = 0.1 * np.sin(2 * np.pi * 2.0 * t)
    z = 0.5 * np.sin(2 * np.pi * 5.0 * t)
    return _write(tmp_path / "rec.csv", ["t", "x", "y", "z"], [t, x, y, z])


def _run(capsys, argv):
    rc = main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


# --- railride weighting ------------------------------------------------------

def test_weighting_json_default_bands(capsys):
    rc, out, err = _run(capsys, ["weighting", "Wk", "--json"])
    assert rc == 0 and err == ""
    d = json.loads(out)
    assert set(d) == {"name", "frequency_hz", "magnitude", "phase_deg", "provenance"}
    assert d["frequency_hz"][0] == 0.1 and d["frequency_hz"][-1] == 400.0
    i = d["frequency_hz"].index(1.0)
    assert d["magnitude"][i] == pytest.approx(0.482, abs=5e-4)    # ISO 2631-1 Table 3


def test_weighting_given_frequencies_and_table(capsys):
    rc, out, _ = _run(capsys, ["weighting", "sperling-vertical", "--frequency", "5", "--json"])
    d = json.loads(out)
    assert d["magnitude"][0] == pytest.approx(abs(weighting_response("sperling-vertical", [5.0])[0]))
    rc, out, _ = _run(capsys, ["weighting", "Wd", "--frequency", "1", "2"])
    assert rc == 0 and "frequency_hz" in out and len(out.strip().splitlines()) == 4


@pytest.mark.parametrize("argv,match", [
    (["weighting", "Wz"], "expected one of Wk"),
    (["weighting", "Wk", "--frequency", "-1"], "--frequency"),
])
def test_weighting_errors(capsys, argv, match):
    rc, out, err = _run(capsys, argv)
    assert rc == 2 and out == ""
    assert match in err and len(err.strip().splitlines()) == 1


# --- railride evaluate -----------------------------------------------------

def test_evaluate_json_keys_and_values(capsys, record):
    rc, out, err = _run(capsys, ["evaluate", record, "--channel", "z", "--json"])
    assert rc == 0 and err == ""
    d = json.loads(out)
    for key in ("channel", "weighting", "fs_hz", "duration_s", "rms", "vdv", "mtvv", "peak",
                "crest_factor", "sperling_wz", "comfort"):
        assert key in d
    assert d["weighting"] == "Wk" and d["fs_hz"] == pytest.approx(FS) and d["duration_s"] == pytest.approx(20.0)
    # steady 5 Hz sine: rms = 0.5 |Wk(5)| / sqrt2 = 0.367; the first seconds
    # (start-up transient of the 0.4 Hz high-pass) shift it by < 1 %.
    expected = 0.5 * abs(weighting_response("Wk", [5.0])[0]) / math.sqrt(2)
    assert d["rms"] == pytest.approx(expected, rel=0.01)
    wz = 4.42 * (0.5 * abs(weighting_response("sperling-vertical", [5.0])[0]) / math.sqrt(2)) ** 0.3
    assert d["sperling_wz"] == pytest.approx(wz, rel=0.01)
    assert d["comfort"] == "a little uncomfortable"


def test_evaluate_with_fs_instead_of_time(capsys, tmp_path):
    z = 0.5 * np.sin(2 * np.pi * 5.0 * np.arange(0, 10, 1 / FS))
    path = _write(tmp_path / "z.csv", ["z"], [z])
    rc, out, _ = _run(capsys, ["evaluate", path, "--fs", "1000", "--weighting", "Wb", "--json"])
    assert rc == 0
    d = json.loads(out)
    assert d["channel"] == "z" and d["weighting"] == "Wb"
    rc, out, _ = _run(capsys, ["evaluate", path, "--fs", "1000"])
    assert rc == 0 and "sperling Wz" in out


def test_evaluate_nmv(capsys, record):
    rc, out, _ = _run(capsys, ["evaluate", record, "--nmv", "--json"])
    assert rc == 0
    d = json.loads(out)
    ex = 0.2 * abs(weighting_response("Wd", [1.0])[0]) / math.sqrt(2)
    ey = 0.1 * abs(weighting_response("Wd", [2.0])[0]) / math.sqrt(2)
    ez = 0.5 * abs(weighting_response("Wb-EN12299", [5.0])[0]) / math.sqrt(2)
    assert d["nmv"] == pytest.approx(6 * math.sqrt(ex ** 2 + ey ** 2 + ez ** 2), rel=0.01)
    assert d["n_windows"] == 4


def _bad(tmp_path, text, name="bad.csv"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize("text,extra,match", [
    ("", [], "empty"),
    ("t,z\n", [], "sample row"),
    ("t,z\n0,1\n0.001,abc\n0.002,1\n", [], "not a number"),
    ("t,z\n0,1\n0.001,nan\n0.002,1\n", [], "finite"),
    ("t,z\n0,1\n0.001,inf\n0.002,1\n", [], "finite"),
    ("t,z\n0,1\n0.001,1\n0.001,1\n", [], "not increasing at row 4"),
    ("t,z\n0,1\n0.001,1\n0.0025,1\n0.0035,1\n", [], "irregular time stamps"),
    ("t,z\n0,1\n0.001,1,5\n", [], "fields"),
    ("z\n1\n2\n3\n", [], "no 't' column"),
    ("t\n0\n1\n", [], "no acceleration column"),
    ("t,z,z\n0,1,1\n1,1,1\n", [], "duplicate"),
])
def test_evaluate_bad_files(capsys, tmp_path, text, extra, match):
    path = _bad(tmp_path, text)
    rc, out, err = _run(capsys, ["evaluate", path, "--json", *extra])
    assert rc == 2 and out == ""
    assert match in err and len(err.strip().splitlines()) == 1


def test_irregular_message_says_by_how_much(tmp_path):
    path = _bad(tmp_path, "t,z\n0,1\n0.001,1\n0.0025,1\n0.0035,1\n")
    with pytest.raises(SignalError, match=r"step before row 4 is 0.0015 s against a mean of 0.00116667 s"):
        load_measurement(path)


@pytest.mark.parametrize("argv_tail,match", [
    (["--channel", "q"], "unknown name 'q'"),
    (["--channel", "z", "--weighting", "Wq"], "expected one of Wk"),
    ([], "name one"),
    (["--nmv", "--channel", "z"], "do not combine"),
    (["--fs", "500"], "disagrees"),
])
def test_evaluate_bad_options(capsys, record, argv_tail, match):
    rc, out, err = _run(capsys, ["evaluate", record, "--json", *argv_tail])
    assert rc == 2 and out == ""
    assert match in err and len(err.strip().splitlines()) == 1


def test_evaluate_rate_too_low_and_record_too_short(capsys, tmp_path):
    low = _write(tmp_path / "low.csv", ["z"], [np.zeros(2000)])
    rc, out, err = _run(capsys, ["evaluate", low, "--fs", "200"])
    assert rc == 2 and out == "" and "too low" in err
    short = _write(tmp_path / "short.csv", ["z"], [np.zeros(500)])
    rc, out, err = _run(capsys, ["evaluate", short, "--fs", "1000"])
    assert rc == 2 and out == "" and "at least 1 s" in err
    nmv_short = _write(tmp_path / "xyz.csv", ["x", "y", "z"], [np.zeros(3000)] * 3)
    rc, out, err = _run(capsys, ["evaluate", nmv_short, "--fs", "1000", "--nmv"])
    assert rc == 2 and out == "" and "5-s window" in err


def test_evaluate_missing_axes_for_nmv(capsys, tmp_path):
    path = _write(tmp_path / "xz.csv", ["x", "z"], [np.zeros(6000)] * 2)
    rc, out, err = _run(capsys, ["evaluate", path, "--fs", "1000", "--nmv"])
    assert rc == 2 and out == "" and "missing y" in err


def test_evaluate_missing_file(capsys, tmp_path):
    rc, out, err = _run(capsys, ["evaluate", str(tmp_path / "nope.csv")])
    assert rc == 2 and out == "" and "nope.csv" in err


def test_load_measurement_accepts_consistent_fs(tmp_path, record):
    m = load_measurement(record, fs=1000.0)
    assert m.fs_hz == 1000.0 and m.n_samples == 20000
    assert list(m.channels) == ["x", "y", "z"]
