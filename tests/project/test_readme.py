"""Every command line of the README's command-line block runs as pasted (exit 0, no traceback)."""

import os
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RAILRIDE = Path(sys.executable).with_name("railride")


def _blocks():
    """The README's shell blocks after the quick start (the quick start's ``make`` lines are CI itself)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return [b.split("```", 1)[0] for b in text.split("```sh")[1:]]


def _runnable(line):
    return line.startswith((".venv/bin/railride", ".venv/bin/python"))


def _command_lines():
    return [line for b in _blocks() for line in b.splitlines() if _runnable(line)]


def test_blocks_that_write_into_out_make_it_first():
    # each block runs as pasted on its own, after the install command: one that writes
    # into out/ creates it first (out/ is git-ignored, so a fresh clone has none)
    for b in _blocks():
        lines = [ln for ln in b.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
        if any(_runnable(ln) and " out/" in ln for ln in lines):
            assert lines[0] == "mkdir -p out", f"block without 'mkdir -p out' first:\n{b}"


def test_readme_has_command_lines():
    lines = _command_lines()
    assert len(lines) >= 15
    commands = {shlex.split(line, comments=True)[1] for line in lines}
    assert {"modes", "ride", "bode", "evaluate", "report", "sweep", "optimize", "lqr"} <= commands


def _run(line, workdir):
    argv = shlex.split(line, comments=True)
    argv[0] = str(RAILRIDE) if argv[0].endswith("railride") else sys.executable
    (workdir / "out").mkdir()                    # what the block's 'mkdir -p out' does
    for d in ("examples", "analyses"):
        (workdir / d).symlink_to(ROOT / d)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run(argv, cwd=workdir, capture_output=True, text=True, timeout=600, env=env)


@pytest.fixture(scope="module")
def readme_runs(tmp_path_factory):
    """Every line run once, two at a time (each in its own fresh folder): the lines are
    independent processes, and a 2-core machine runs two of them in the time of one."""
    from concurrent.futures import ThreadPoolExecutor

    if not RAILRIDE.exists():
        pytest.skip("the railride console script is not installed next to this interpreter")
    lines = _command_lines()
    dirs = [tmp_path_factory.mktemp("readme") for _ in lines]
    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(zip(lines, pool.map(_run, lines, dirs)))


@pytest.mark.slow
@pytest.mark.xdist_group("readme")      # one worker runs the 95 s fixture, not each of them
@pytest.mark.parametrize("line", _command_lines())
def test_readme_line_runs_as_pasted(line, readme_runs):
    r = readme_runs[line]
    assert r.returncode == 0, f"{line}\n{r.stderr}"
    assert "Traceback" not in r.stderr
    if "/python " in line:                       # the analyses scripts: no progress bar off a terminal
        assert r.stderr == "", r.stderr
