"""Damper optimizer: no worse than the brute-force grid, constraints, Pareto, bad input."""

import numpy as np
import pytest

from railride._errors import OptimizationError, ParameterError
from railride.design.damper_problem import MEASURES, DamperProblem, parse_bounds, parse_constraints
from railride.design.optimization import optimize_dampers
from railride.design.pareto import pareto_front
from railride.comfort.indices import ride_index
from railride.analysis.cases import SineCase, TrackCase
from railride.design.sweeps import sweep

# The optimizer's answer may not be worse than the best point of a brute-force
# grid over the same box by more than this (ride index, dimensionless). The
# grid points lie in the box, so a correct global search plus polish ends at
# or below them; 1e-6 leaves room for the DE/SLSQP stopping tolerances only.
TOL = 1e-6

GRID = np.linspace(0.0, 3.0, 61)


def _grid_measure(name, wp=GRID, ws=GRID, **case):
    """Worst RMS of a measure's outputs on the grid, from independent sweeps."""
    m = MEASURES[name]
    return np.max([sweep(wp, ws, output=o, weighting=m.weighting, **case).rms for o in m.outputs], axis=0)


@pytest.mark.parametrize("objective", ["pitch", "pitch-We", "floor-sperling"])
def test_optimizer_no_worse_than_grid(objective):
    res = optimize_dampers(objective=objective, bounds=(0, 3), popsize=10, maxiter=40, grid_points=0)
    grid_best = ride_index(_grid_measure(objective)).min()
    assert res.feasible
    assert res.ride_index <= grid_best + TOL
    # and it is a real design: re-evaluating it by a sweep at that point agrees
    at = sweep([res.optimum["primary"]], [res.optimum["secondary"]], output=MEASURES[objective].outputs[0],
               weighting=MEASURES[objective].weighting)
    if objective != "floor-sperling":
        assert at.ride_index[0, 0] == pytest.approx(res.ride_index, rel=1e-12)


def test_optimizer_no_worse_than_grid_sine_at_other_frequency():
    res = optimize_dampers(objective="pitch", case=SineCase(frequency_hz=1.6, amplitude=0.005), popsize=10,
                           maxiter=40, grid_points=0)
    grid_best = ride_index(_grid_measure("pitch", case=SineCase(frequency_hz=1.6, amplitude=0.005))).min()
    assert res.ride_index <= grid_best + TOL


def test_coefficients_no_worse_than_own_grid_check():
    res = optimize_dampers(objective="pitch", variables="coefficients", bounds=(0, 2), popsize=8,
                           maxiter=30, grid_points=5)
    g = res.grid_check
    assert set(res.optimum) == {"k_1x", "c_1x", "k_2x", "c_2x"}
    assert g["points"] == 5 ** 4 and g["no_worse"]
    assert res.ride_index <= g["ride_index"] + TOL
    # the stage optimum is a special case of the coefficient problem (k=c per stage)
    stage = optimize_dampers(objective="pitch", bounds=(0, 2), popsize=10, maxiter=40, grid_points=0)
    assert res.ride_index <= stage.ride_index + TOL


def test_constraint_respected_and_no_worse_than_feasible_grid():
    # Damper force grows with the weights, so a limit at its 30 % grid quantile
    # excludes the unconstrained optimum (checked below: the constraint is active).
    force = _grid_measure("damper-force")
    limit = float(np.quantile(force, 0.3))
    res = optimize_dampers(objective="pitch", constraints={"damper-force": limit}, popsize=12,
                           maxiter=60, grid_points=0)
    ri = ride_index(_grid_measure("pitch"))
    feasible_best = ri[force <= limit].min()
    assert ri.min() < feasible_best - 1e-3
    assert res.feasible
    c = res.constraints[0]
    assert c["name"] == "damper-force" and c["value"] <= limit * (1 + 1e-9) and c["satisfied"]
    assert res.ride_index <= feasible_best + TOL


def test_infeasible_constraint_is_reported_not_raised():
    res = optimize_dampers(objective="pitch", constraints=["bogie-pitch=1e-9"], popsize=5,
                           maxiter=5, grid_points=5)
    assert res.feasible is False
    assert "no design" in res.message
    assert res.grid_check["best"] is None and res.grid_check["feasible_points"] == 0
    assert res.constraints[0]["satisfied"] is False


def test_baselines_equal_sweep_values():
    res = optimize_dampers(objective="pitch", popsize=5, maxiter=3, grid_points=0)
    s = sweep([0.0, 1.0], [0.0, 1.0])
    assert res.baseline["as_given"]["ride_index"] == pytest.approx(s.ride_index[1, 1], rel=1e-13)
    assert res.baseline["no_longitudinal"]["ride_index"] == pytest.approx(s.ride_index[0, 0], rel=1e-13)
    # the optimum improves on Table 2 (the paper: longitudinal dampers help)
    assert res.ride_index < res.baseline["as_given"]["ride_index"]


def test_zero_weight_box_works():
    # Bounds that touch 0 (rigid-body modes at the corner) and a box at small weights.
    res = optimize_dampers(objective="pitch", bounds=[(0, 0.2), (0, 0.2)], popsize=6, maxiter=20,
                           grid_points=11)
    assert np.isfinite(res.ride_index) and res.grid_check["no_worse"]


def test_pareto_front_is_exactly_the_non_dominated_set():
    wp = ws = np.linspace(0, 3, 9)
    front = pareto_front("bogie-pitch", objective="pitch", points=9, bounds=(0, 3))
    ri = ride_index(_grid_measure("pitch", wp, ws)).ravel()
    bp = _grid_measure("bogie-pitch", wp, ws).ravel()
    # brute force O(n^2): a point is dominated if another is <= in both and < in one
    dom = np.array([np.any((ri <= ri[i]) & (bp <= bp[i]) & ((ri < ri[i]) | (bp < bp[i]))) for i in range(ri.size)])
    expected = {(round(r, 12), round(b, 12)) for r, b in zip(ri[~dom], bp[~dom])}
    got = {(round(r, 12), round(b, 12)) for r, b in zip(front.ride_index, front.value)}
    assert got == expected
    assert np.all(np.diff(front.ride_index) >= 0) and np.all(np.diff(front.value) < 0)
    rows = front.table()
    assert set(rows[0]) == {"primary", "secondary", "ride_index", "bogie-pitch"}
    ax = front.plot()
    assert "bogie-pitch" in ax.get_xlabel()


def test_pareto_damper_force_reuses_grid():
    prob = DamperProblem(objective="pitch", extra_measures=["damper-force"], bounds=(0, 3))
    res = optimize_dampers(prob, popsize=5, maxiter=5, grid_points=7)
    f = pareto_front("damper-force", prob, grid=res.grid)
    # zero weights: no longitudinal damper, zero force, the front's last point
    assert f.value[-1] == 0.0 and f.x[-1].tolist() == [0.0, 0.0]
    with pytest.raises(OptimizationError, match="not evaluated"):
        pareto_front("bogie-pitch", prob, grid=res.grid)


def test_result_plot_marks_both_optima():
    res = optimize_dampers(objective="pitch", popsize=5, maxiter=10, grid_points=9)
    ax = res.plot()
    assert len(ax.lines) == 2
    coeff = optimize_dampers(objective="pitch", variables="coefficients", popsize=3, maxiter=2, grid_points=0)
    with pytest.raises(OptimizationError, match="stage"):
        coeff.plot()


@pytest.mark.parametrize("bounds,match", [
    ((3.0, 1.0), "LO < HI"),
    ((1.0, 1.0), "LO < HI"),
    ((-1.0, 2.0), ">= 0"),
    ([(0, 1), (0, 1), (0, 1)], "expected one LO:HI or 2"),
    ("0:x", "LO:HI"),
    ((0.0, np.inf), "finite"),
])
def test_bad_bounds(bounds, match):
    with pytest.raises(OptimizationError, match=match):
        parse_bounds(bounds, "stage")


def test_bounds_per_variable_text():
    b = parse_bounds("0:1,0:2,0.5:3,1:4", "coefficients")
    assert b.tolist() == [[0, 1], [0, 2], [0.5, 3], [1, 4]]


@pytest.mark.parametrize("kwargs,exc,match", [
    ({"objective": "comfort"}, OptimizationError, "objective 'comfort'"),
    ({"objective": "bogie-pitch"}, OptimizationError, "expected one of pitch"),
    ({"variables": "all"}, OptimizationError, "variables"),
    ({"constraints": {"body-roll": 1.0}}, OptimizationError, "body-roll"),
    ({"constraints": {"bogie-pitch": -1.0}}, OptimizationError, "limit > 0"),
    ({"constraints": ["bogie-pitch"]}, OptimizationError, "NAME=LIMIT"),
    ({"constraints": ["bogie-pitch=abc"]}, OptimizationError, "number"),
    ({"case": "random"}, ParameterError, "case"),
    ({"case": []}, ParameterError, "TrackCase"),
    ({"case": [TrackCase("erri-low", 80.0), TrackCase("erri-high", 80.0)]}, ParameterError, "one track"),
])
def test_bad_problem(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        DamperProblem(**kwargs)


def test_bad_search_settings():
    with pytest.raises(OptimizationError, match="popsize"):
        optimize_dampers(popsize=0)
    with pytest.raises(OptimizationError, match="grid_points"):
        optimize_dampers(grid_points=1)


def test_parse_constraints_forms():
    assert parse_constraints(["bogie-pitch=0.5", "deflection-x2=2e-3"]) == {"bogie-pitch": 0.5, "deflection-x2": 0.002}
    assert parse_constraints(None) == {}


def test_track_case_optimizer_no_worse_than_grid():
    # Coherent ERRI-low input, two speeds (worst over them); small search.
    res = optimize_dampers(objective="pitch", case=[TrackCase("erri-low", 100.0), TrackCase("erri-low", 140.0)],
                           bounds=(0.2, 3),
                           popsize=5, maxiter=8, grid_points=5)
    assert res.case["speeds_kmh"] == [100.0, 140.0]
    assert res.grid_check["no_worse"] and res.ride_index <= res.grid_check["ride_index"] + TOL
