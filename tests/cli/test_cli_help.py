"""``railride --help`` and every ``railride COMMAND --help`` load none of the numerical stack.

Each check runs in a fresh interpreter (the test process has long since
imported everything) and lists ``sys.modules`` after the help was printed.
The option choices the commands register from :mod:`railride.cli._choices`
are compared with the library's definitions, so the copies cannot drift.
No timing is asserted here; ``benchmarks/bench_cli.py`` measures the times.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = str(Path(__file__).resolve().parents[2] / "src")

#: Modules whose import costs 0.1-1.4 s each; none is needed to print help.
HEAVY = ("control", "scipy", "matplotlib", "cvxpy", "numpy", "typst", "dask", "distributed")

_PROBE = r"""
import contextlib, io, json, sys
from railride.cli import build_parser, main
commands = sorted(build_parser()._subparsers._group_actions[0].choices)
out = {}
for argv in [["--help"]] + [[c, "--help"] for c in commands]:
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        try:
            main(argv)
            code = None
        except SystemExit as exc:
            code = exc.code
    out[" ".join(argv)] = {"code": code, "chars": len(buf.getvalue()),
                           "heavy": sorted({m.split(".")[0] for m in sys.modules} & set(HEAVY))}
print(json.dumps({"commands": commands, "runs": out}))
"""


def _run(code: str) -> dict:
    env = dict(os.environ, PYTHONPATH=SRC + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run([sys.executable, "-c", f"HEAVY = {HEAVY!r}\n" + code], capture_output=True,
                          text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_help_of_every_command_imports_no_numerical_module():
    # one interpreter, help after help: the modules loaded accumulate, so the
    # last entry shows everything that any --help loaded
    res = _run(_PROBE)
    assert len(res["commands"]) >= 14            # every cmd_*.py registered
    for argv, r in res["runs"].items():
        assert r["code"] == 0, argv
        assert r["chars"] > 200, argv             # the help text was printed
        assert r["heavy"] == [], f"railride {argv} imported {r['heavy']}"


def test_console_script_help_in_a_fresh_interpreter():
    # the entry point exactly as the console script calls it, one command per process
    code = r"""
import contextlib, io, json, sys
from railride.cli import main
argv = sys.argv[1:]
with contextlib.redirect_stdout(io.StringIO()):
    try:
        main(argv)
    except SystemExit:
        pass
print(json.dumps(sorted({m.split(".")[0] for m in sys.modules} & set(HEAVY))))
"""
    for argv in (["--help"], ["sweep", "--help"], ["report", "--help"], ["lqr", "--help"]):
        env = dict(os.environ, PYTHONPATH=SRC + os.pathsep + os.environ.get("PYTHONPATH", ""))
        proc = subprocess.run([sys.executable, "-c", f"HEAVY = {HEAVY!r}\n" + code, *argv],
                              capture_output=True, text=True, env=env, timeout=120)
        assert proc.returncode == 0, proc.stderr
        assert json.loads(proc.stdout) == [], argv


def test_bad_option_exits_2_before_the_numerical_stack():
    code = r"""
import contextlib, io, json, sys
from railride.cli import main
err = io.StringIO()
with contextlib.redirect_stderr(err):
    try:
        main(["sweep", "--no-such-option"])
        code = None
    except SystemExit as exc:
        code = exc.code
print(json.dumps({"code": code, "err": err.getvalue(),
                  "heavy": sorted({m.split(".")[0] for m in sys.modules} & set(HEAVY))}))
"""
    r = _run(code)
    assert r["code"] == 2
    assert "--no-such-option" in r["err"] and r["err"].count("\n") == 1
    assert r["heavy"] == []


def test_registered_choices_equal_the_library():
    from railride.active.lqr import TRACK_VELOCITY_BANDWIDTH_HZ
    from railride.active.names import ACTUATOR_LAYOUTS, CONTROLLERS
    from railride.analysis.cases import CASES
    from railride.analysis.random_response import RIDE_METHODS
    from railride.cli import _choices
    from railride.comfort.filters import weighting_names
    from railride.comfort.weighting_sets import WEIGHTING_PARAMETERS
    from railride.design.damper_problem import MEASURES, OBJECTIVES, VARIABLES
    from railride.cli import cmd_report
    from railride.report.study_report import STUDY_SECTIONS
    from railride.vehicle.model import FORMULATIONS
    from railride.vehicle.suspension import WHEEL_INPUTS

    assert _choices.FORMULATIONS == FORMULATIONS
    assert _choices.WHEEL_INPUTS == WHEEL_INPUTS
    assert _choices.CASES == CASES
    assert _choices.RIDE_METHODS == RIDE_METHODS
    assert _choices.MEASURE_UNITS == {m.name: m.unit for m in MEASURES.values()}
    assert list(_choices.MEASURE_UNITS) == list(MEASURES)
    assert _choices.OBJECTIVES == OBJECTIVES
    assert _choices.VARIABLES == tuple(VARIABLES)
    assert _choices.CONTROLLERS == CONTROLLERS
    assert _choices.ACTUATOR_LAYOUTS == tuple(ACTUATOR_LAYOUTS)
    assert _choices.TRACK_VELOCITY_BANDWIDTH_HZ == TRACK_VELOCITY_BANDWIDTH_HZ
    assert cmd_report._SECTIONS == STUDY_SECTIONS
    from railride.active.problem import COSTS, FEEDBACK_STATES
    assert _choices.COSTS == tuple(COSTS)
    assert _choices.FEEDBACK_STATES == FEEDBACK_STATES
    assert tuple(WEIGHTING_PARAMETERS) == weighting_names()   # what evaluate/weighting --help list


@pytest.mark.parametrize("command, dest, expected", [
    ("lqr", "controller", "CONTROLLERS"), ("lqr", "actuators", "ACTUATOR_LAYOUTS"),
    ("optimize", "objective", "OBJECTIVES"),
    ("sweep", "case", "CASES"), ("sweep", "wheel", "WHEEL_INPUTS"), ("ride", "method", "RIDE_METHODS"),
    ("modes", "formulation", "FORMULATIONS"),
])
def test_parsers_use_the_choices(command, dest, expected):
    from railride.cli import _choices, build_parser

    sub = build_parser()._subparsers._group_actions[0].choices[command]
    action = next(a for a in sub._actions if a.dest == dest)
    assert tuple(action.choices) == tuple(getattr(_choices, expected))


def test_optimize_variables_help_names_the_weight_sets():
    # --variables is free text (a weight set and/or named network constants NAME:LO:HI), no choices
    from railride.cli import _choices, build_parser

    sub = build_parser()._subparsers._group_actions[0].choices["optimize"]
    action = next(a for a in sub._actions if a.dest == "variables")
    assert action.choices is None and all(v in action.help for v in _choices.VARIABLES)
