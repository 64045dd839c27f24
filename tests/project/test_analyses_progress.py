"""The analyses scripts show a tqdm bar on a terminal only, and never with --json."""

from __future__ import annotations

import importlib.util
import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

ANALYSES = Path(__file__).resolve().parents[2] / "analyses"
SRC = Path(__file__).resolve().parents[2] / "src"


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def _module(name):
    spec = importlib.util.spec_from_file_location(f"_analyses_{name}", ANALYSES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _argv(name, tmp_path):
    return ["--out-dir", str(tmp_path)] if name == "flexible_body" else []


# flexible_body takes 3-6 s a run (its FE reference): slow
SCRIPTS = ["parameter_sets", "optimize_dampers", pytest.param("flexible_body", marks=pytest.mark.slow)]


@pytest.mark.parametrize("name", SCRIPTS)
def test_no_progress_when_stderr_is_not_a_terminal(name, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(SRC) + os.pathsep + os.environ.get("PYTHONPATH", ""),
           "MPLBACKEND": "Agg"}
    r = subprocess.run([sys.executable, str(ANALYSES / f"{name}.py"), *_argv(name, tmp_path)], cwd=tmp_path,
                       env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""                        # stderr is a pipe here: no bar, no carriage returns
    assert r.stdout


@pytest.mark.parametrize("name", SCRIPTS)
def test_progress_on_a_terminal_and_not_with_json(name, tmp_path, monkeypatch, capsys):
    mod = _module(name)
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert mod.main(_argv(name, tmp_path)) == 0
    assert name in term.getvalue() and ("it/s" in term.getvalue() or "s/it" in term.getvalue())   # tqdm's rate
    capsys.readouterr()
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert mod.main([*_argv(name, tmp_path), "--json"]) == 0
    assert term.getvalue() == ""
