"""Hostile input to the command line: every case exits 2 (or 130/143 on a signal)
with one line on stderr naming the user's option or file, and writes nothing.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from railride.cli import main

SRC = str(Path(__file__).resolve().parents[2] / "src")


def _run(capsys, argv):
    try:
        rc = main(argv)
    except SystemExit as exc:          # argparse errors
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.fixture
def files(tmp_path):
    d = {}

    def put(name, data):
        p = tmp_path / name
        p.write_bytes(data if isinstance(data, bytes) else data.encode())
        d[name] = str(p)

    put("big.toml", "m_c = 1" + "0" * 400 + "\n")
    put("latin.toml", "m_c = 4e4 # \xe9\n".encode("latin-1"))
    put("binary.toml", bytes(range(256)) * 4)
    put("longstr.toml", 'k_1z = "' + "x" * 100_000 + '"\n')
    put("k300.toml", "k_1z = 1e300\n")
    put("latin.csv", "t,z\xe9\n0,1\n0.01,1\n0.02,1\n".encode("latin-1"))
    put("under.csv", "t,z\n0,1_000\n0.01,2\n0.02,3\n")
    put("long.csv", "t,z\n0," + "7" * 100_000 + "q\n0.01,2\n0.02,3\n")
    put("nt.csv", "z\n1\n2\n3\n4\n")
    put("old.png", b"old")
    put("deep.toml", b"a = " + b"[" * 3000 + b"]" * 3000 + b"\n")
    put("title.toml", b'title = "' + b"x" * 2_000_000 + b'"\n')
    put("speeds.toml", b"[case]\nspeeds_kmh = [" + b"100.0, " * 200_000 + b"]\n")
    put("flex.toml", "m_c = 40000.0\n[car_body]\nbending_frequencies = [9.0]\n")
    put("flexrep.toml", '[vehicle]\nfile = "flex.toml"\n[report]\nreproduce_paper = true\n')
    put("netveh.toml", '[networks]\nsecondary_vertical = "series(spring(k_2z), damper(c_2z))"\n')
    put("typo.toml", "[[design]]\nname = 'a'\nweights = { c_2 = 0.5 }\n")
    put("optspeed.toml", "[optimization]\nspeeds_kmh = -1\n")
    put("ms300.csv", "xi,m1\n-12,1e300\n-6,-1e300\n6,-1e300\n12,1e300\n")
    put("vfifo.toml", '[vehicle]\nfile = "pipe.csv"\n')
    os.mkfifo(str(tmp_path / "pipe.csv"))
    d["pipe.csv"] = str(tmp_path / "pipe.csv")
    (tmp_path / "adir.png").mkdir()
    d["adir.png"] = str(tmp_path / "adir.png")
    d["dir"] = str(tmp_path)
    return d


CASES = [
    # (argv with {placeholders}, needle in stderr)
    (["reproduce", "--amplitude", "inf"], "--amplitude: expected a finite number"),
    (["simulate", "--case", "track", "--seed", "-1", "--csv", "{dir}/o.csv"], "--seed: expected a seed >= 0"),
    (["simulate", "--csv", "{dir}/o.csv", "--fs", "nan"], "--fs: expected a finite number"),
    (["simulate", "--csv", "{dir}/o.csv", "--duration", "1e9"], "at most 2000000"),
    (["simulate", "--csv", "{dir}", "--out", "{old.png}"], "is a directory"),
    (["simulate", "--csv", "{dir}/same.png", "--out", "{dir}/same.png"], "the same file"),
    (["simulate", "--csv", "{dir}/o.csv", "--case", "track", "--duration", "1"], "--duration"),
    (["sweep", "--primary", "0:2:100000", "--secondary", "0:2:100000"], "at most 4000000"),
    (["ride", "--track", "erri-low", "--output", "theta_c_ddot", "--speeds", "1:1000:10000000000"],
     "--speeds: 10000000000 values requested; at most 1000000"),
    (["bode", "--output", "theta_c_ddot", "--points", "10000000000"], "--points: 10000000000 frequencies"),
    (["psd", "--track", "erri-low", "--output", "theta_c_ddot", "--speed", "100", "--points", "10000000000"],
     "--points"),
    (["optimize", "--grid", "100000"], "--grid"),
    (["optimize", "--popsize", "100000000"], "--popsize"),
    (["modes", "--vehicle", "/dev/zero"], "'/dev/zero': is a device; expected a regular file"),
    (["evaluate", "/dev/zero"], "/dev/zero: is a device; expected a regular file"),
    (["evaluate", "{dir}"], "is a directory"),
    (["modes", "--vehicle", "{big.toml}"], "beyond the range of a float"),
    (["modes", "--vehicle", "{latin.toml}"], "not UTF-8 text"),
    (["modes", "--vehicle", "{binary.toml}"], "not UTF-8 text"),
    (["modes", "--vehicle", "{longstr.toml}"], "k_1z: expected a real number, got 'xxx"),
    (["modes", "--vehicle", "{k300.toml}"], "spread"),
    (["evaluate", "{latin.csv}"], "not UTF-8 text"),
    (["evaluate", "{under.csv}"], "'1_000' is not a number"),
    (["evaluate", "{long.csv}"], "(100001 characters)"),
    (["weighting", "Wk", "--frequency", "1e160"], "--frequency"),
    (["psd", "--track", "erri-low", "--output", "theta_c_ddot", "--speed", "100", "--psd-unit", "parsecs"],
     "--psd-unit: applies to a CSV table only"),
    (["model", "--out", "{adir.png}"], "--out"),
    (["model", "--out", "/no/such/dir/v.toml"], "does not exist"),
    (["report", "--out", "/no/such/dir/r.pdf"], "does not exist"),
    (["ride", "--track", "erri-low", "--output", "theta_c_ddot", "--speed", "0"], "--speed"),
    # a sample count beyond the limit is written in 3 digits, not as a 300-digit integer
    (["simulate", "--csv", "{dir}/o.csv", "--fs", "1e300"], "gives 2e+301 samples; expected at most 2000000"),
    (["reproduce", "--amplitude", "1e308"], "--amplitude: 1e+308 m at 1 Hz gives a wheel velocity"),
    (["reproduce", "--frequency", "1e-300"], "--frequency: the dynamic stiffness is singular at one of the "
                                             "frequencies (the lowest is 1e-300 Hz"),
    (["evaluate", "{nt.csv}", "--fs", "0"], "--fs: got 0.0; expected a finite sampling rate > 0"),
    # sizes, depth, non-regular files, the flag or key the user wrote
    (["modes", "--bending", "1e300"], "--bending[0]: 1e+300 Hz; expected a bending frequency <= 10000 Hz"),
    (["modes", "--bending", "1_0"], "--bending: expected a number or a comma list of numbers, got '1_0'"),
    (["modes", "--bending", ",".join(str(9 + k) for k in range(10_000))],
     "--bending: 10000 values requested; at most 1000"),
    (["modes", "--vehicle", "{deep.toml}"], "not valid TOML (arrays or tables nested too deeply)"),
    (["modes", "--bending", "9", "--mode-shapes", "{ms300.csv}"], "expected shapes of unit modal mass"),
    (["modes", "--bending", "9", "--mode-shapes", "{pipe.csv}"], "is a FIFO (named pipe); expected a regular file"),
    (["evaluate", "{pipe.csv}"], "pipe.csv: is a FIFO (named pipe); expected a regular file"),
    (["audit", "--bending", "9"], "--bending: the printed Eqs. (2)-(10) have no car-body bending"),
    # reproduce ran the rigid parameter set and dropped --bending (its provenance named the body)
    (["reproduce", "--bending", "9"], "--bending: the printed Eqs. (2)-(10) have no car-body bending"),
    (["reproduce", "--parameter-set", "cited-source", "--bending", "9"], "--bending: the printed Eqs."),
    (["reproduce", "--vehicle", "{netveh.toml}"], "[networks]: 'railride reproduce' reproduces the paper's "
                                                  "spring-damper vehicle"),
    # a speed of --speeds named as --speeds; a zero and a negative sine frequency / amplitude refused alike
    (["ride", "--track", "erri-low", "--speeds", "40:5000:3", "--output", "theta_c_ddot"],
     "--speeds: 2520 km/h; expected speeds > 0 and <= 1000 km/h"),
    (["simulate", "--csv", "{dir}/s.csv", "--frequency", "-1"], "--frequency: expected a finite number > 0 Hz"),
    (["simulate", "--csv", "{dir}/s.csv", "--frequency", "0"], "--frequency: expected a finite number > 0 Hz"),
    (["reproduce", "--amplitude", "-1"], "--amplitude: expected a finite number > 0 m, got -1.0"),
    (["reproduce", "--amplitude", "0"], "--amplitude: expected a finite number > 0 m, got 0.0"),
    (["report", "{pipe.csv}", "--out", "{dir}/r.pdf"], "is a FIFO"),
    (["report", "{deep.toml}", "--out", "{dir}/r.pdf"], "nested too deeply"),
    (["report", "{title.toml}", "--out", "{dir}/r.pdf"], "bytes; at most 1048576 bytes are accepted"),
    (["report", "{speeds.toml}", "--out", "{dir}/r.pdf"], "bytes; at most 1048576 bytes are accepted"),
    (["report", "{flexrep.toml}", "--out", "{dir}/r.pdf"], "report reproduce_paper: the printed Eqs."),
    (["report", "{typo.toml}", "--out", "{dir}/r.pdf"], "unknown weight 'c_2' (did you mean 'c_2x'?)"),
    (["report", "{optspeed.toml}", "--out", "{dir}/r.pdf"], "[optimization] speeds_kmh: expected a number > 0"),
    # a campaign of new cases: outputs onto a FIFO, inputs behind a study, malformed lists
    (["model", "--out", "{pipe.csv}"], "is a FIFO (named pipe); expected a regular file or a new name"),
    (["report", "{vfifo.toml}", "--out", "{dir}/r.pdf"], "pipe.csv': is a FIFO (named pipe)"),
    (["sweep", "--primary", "0:1:2", "--secondary", "0:1:2", "--out", "{dir}/x.txt"],
     "--out '"),
    (["modes", "--bending", "9,,10"], "--bending: expected a number or a comma list of numbers, got '9,,10'"),
]


@pytest.mark.parametrize("argv,needle", CASES, ids=[" ".join(a[:3])[:60] for a, _ in CASES])
def test_hostile_cli_case_is_refused_cleanly(capsys, files, argv, needle):
    before = {p: Path(p).read_bytes() for p in Path(files["dir"]).iterdir() if p.is_file()}
    for key, value in files.items():
        argv = [a.replace("{" + key + "}", value) for a in argv]
    rc, out, err = _run(capsys, argv)
    assert rc == 2, err
    assert out == ""
    assert err.count("\n") == 1 and "Traceback" not in err and len(err) < 500, err
    assert needle in err, err
    assert ".tmp" not in err and "/." not in err               # never the temporary's name
    # nothing written, nothing clobbered, no temporary left behind
    after = {p: Path(p).read_bytes() for p in Path(files["dir"]).iterdir() if p.is_file()}
    assert after == before


def test_valid_data_that_used_to_be_refused(capsys, tmp_path):
    # simulate at 30 kHz, then evaluate its own output (the stamps used to be %.6f; 1 s is
    # 30,000 of them, a third of the 2 s run's time)
    csv = tmp_path / "s.csv"
    rc, _, err = _run(capsys, ["simulate", "--csv", str(csv), "--duration", "1", "--fs", "30000"])
    assert rc == 0, err
    rc, out, err = _run(capsys, ["evaluate", str(csv), "--channel", "z_c_ddot", "--json"])
    assert rc == 0 and '"fs_hz": 30000.0' in out, err
    # a vehicle TOML and a CSV with a byte-order mark
    v = tmp_path / "v.toml"
    v.write_bytes(b"\xef\xbb\xbfm_c = 40000.0\n")
    rc, _, err = _run(capsys, ["modes", "--vehicle", str(v)])
    assert rc == 0, err
    text = "t,z\n" + "".join(f"{k / 500:.6f},{(k % 5) / 10}\n" for k in range(2000))
    c = tmp_path / "bom.csv"
    c.write_bytes(b"\xef\xbb\xbf" + text.encode())
    rc, out, err = _run(capsys, ["evaluate", str(c), "--json"])
    assert rc == 0 and '"fs_hz": 500.0' in out, err


def test_reproduce_with_longitudinal_wheel_input(capsys):
    for wheel in ("x_w1", "x_w2", "x_w4"):
        rc, out, err = _run(capsys, ["reproduce", "--wheel", wheel, "--json"])
        assert rc == 0 and err == ""
        assert '"model": null' in out                       # the improvement is undefined, not a crash


def test_reproduce_figures_are_committed_together(capsys, tmp_path):
    d = tmp_path / "figs"
    d.mkdir()
    (d / "sine_theta_c_ddot.png").mkdir()                   # one target is a directory
    (d / "sine_z_c_ddot.png").write_bytes(b"old")
    rc, out, err = _run(capsys, ["reproduce", "--out", str(d)])
    assert rc == 2 and "sine_theta_c_ddot.png" in err and err.count("\n") == 1
    assert (d / "sine_z_c_ddot.png").read_bytes() == b"old"
    assert sorted(p.name for p in d.iterdir()) == ["sine_theta_c_ddot.png", "sine_z_c_ddot.png"]


def _child(argv, tmp_path):
    code = ("import sys; from railride.cli import main; sys.stderr.write('ready\\n'); sys.stderr.flush(); "
            "sys.exit(main(sys.argv[1:]))")
    env = {**os.environ, "PYTHONPATH": SRC}
    return subprocess.Popen([sys.executable, "-c", code, *argv], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_sigint_during_imports_is_one_line_exit_130(tmp_path):
    p = _child(["modes"], tmp_path)
    assert p.stderr.readline() == "ready\n"
    time.sleep(0.15)                                         # into main: importing numpy/matplotlib (> 0.5 s)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert err.strip().splitlines() == ["railride: interrupted"] or err.strip().endswith("interrupted")
    assert "Traceback" not in err and err.count("\n") == 1


@pytest.mark.slow                                  # a fresh interpreter each: about 3.5 s
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_signal_while_writing_leaves_no_temporary(tmp_path, sig):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    p = _child(["simulate", "--csv", str(out_dir / "s.csv"), "--out", str(out_dir / "s.png"),
                "--duration", "1900", "--fs", "1000"], tmp_path)
    assert p.stderr.readline() == "ready\n"
    deadline = time.time() + 120
    while time.time() < deadline and not any(out_dir.iterdir()):
        time.sleep(0.05)                                     # the outputs are staged before the work
    assert any(out_dir.iterdir()), "no temporary was staged"
    time.sleep(0.5)
    p.send_signal(sig)
    out, err = p.communicate(timeout=120)
    assert p.returncode == (130 if sig == signal.SIGINT else 128 + sig), err
    assert "Traceback" not in err and err.count("\n") == 1, err
    assert list(out_dir.iterdir()) == []


# A later campaign: refusals must name the user's flag and print plain numbers.
@pytest.mark.parametrize("argv, expected", [
    (["optimize", "--min-k1x", "-1"], "--min-k1x: expected a finite number >= 0 N/m, got -1"),
    (["optimize", "--max-damper-force", "0"], "--max-damper-force: expected a finite number > 0 N, got 0"),
    (["weighting", "Wk", "--frequency", "-1"], "--frequency: got -1"),
])
def test_refusals_name_the_users_flag(capsys, argv, expected):
    from railride.cli import main

    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and expected in err[0]


def test_non_finite_sample_is_printed_as_a_number(tmp_path, capsys):
    from railride.cli import main

    f = tmp_path / "rec.csv"
    f.write_text("t,z\n" + "".join(f"{k / 500},{'nan' if k == 7 else 0.1}\n" for k in range(2000)))
    assert main(["evaluate", str(f)]) == 2
    err = capsys.readouterr().err
    assert "column 'z': nan;" in err and "np.float64" not in err
