"""Help texts and figure labels name comfort indices honestly (comfort/naming.py), never a bare "ride index"."""

from __future__ import annotations

import contextlib
import io

import matplotlib
import pytest

matplotlib.use("Agg")

from railride.cli import main  # noqa: E402


def _help(command):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), pytest.raises(SystemExit):
        main([command, "--help"])
    return " ".join(buf.getvalue().split())


def _summary():
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), pytest.raises(SystemExit):
        main(["--help"])
    return " ".join(buf.getvalue().split())


@pytest.mark.parametrize("command", ["ride", "sweep", "optimize"])
def test_help_says_no_bare_ride_index(command):
    text = _help(command).lower() + " " + _summary().lower()
    assert "ride index" not in text and "ride-index" not in text


def test_help_names_the_indices_that_apply():
    ride = _help("ride")
    assert "Sperling W_z" in ride and "paper pitch index" in ride and "ISO 2631-1" in ride
    opt = _help("optimize")
    assert "paper pitch index" in opt and "Sperling W_z" in opt and "pitch-We has no Eq. 1 index" in opt


@pytest.mark.parametrize("objective,label", [("pitch", "paper pitch index of pitch"),
                                              ("floor-sperling", "Sperling W_z of floor-sperling"),
                                              ("pitch-We", "no comfort index")])
def test_pareto_axis_names_the_index(objective, label):
    import matplotlib.pyplot as plt

    from railride.analysis.cases import SineCase
    from railride.design.damper_problem import DamperProblem
    from railride.design.optimization import grid_search
    from railride.design.pareto import pareto_front

    problem = DamperProblem(objective=objective, case=SineCase(), extra_measures=["bogie-pitch"])
    front = pareto_front("bogie-pitch", problem, grid=grid_search(problem, 3))
    fig, ax = plt.subplots()
    front.plot(ax=ax)
    assert label in ax.get_ylabel() and "ride index" not in ax.get_ylabel()
    plt.close(fig)
