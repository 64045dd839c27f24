"""The default search box keeps the wheelsets guided; the study optimizes its reference design over its speeds."""

from __future__ import annotations

import numpy as np
import pytest

import railride as rr
from railride.analysis.cases import TrackCase
from railride.analysis.random_response import track_response_rms
from railride.design.damper_problem import MIN_PRIMARY_WEIGHT, DamperProblem, default_bounds
from railride.design.optimization import optimize_dampers
from railride.study.evaluation import evaluate_study
from railride.study.spec import Case, Design, OptimizationSpec, Study, study_from_dict
from railride.vehicle.model import HalfVehicle

FAST = {"popsize": 6, "maxiter": 15, "grid_points": 0}


def test_default_bounds():
    assert MIN_PRIMARY_WEIGHT > 0
    assert DamperProblem().bounds.tolist() == [[MIN_PRIMARY_WEIGHT, 3.0], [0.0, 3.0]]
    c = DamperProblem(variables="coefficients").bounds
    assert c.tolist() == [[MIN_PRIMARY_WEIGHT, 3.0], [0.0, 3.0], [0.0, 3.0], [0.0, 3.0]]   # k_1x, c_1x, k_2x, c_2x
    assert DamperProblem(bounds=(0, 3)).bounds.tolist() == [[0.0, 3.0], [0.0, 3.0]]        # widened by the user
    assert OptimizationSpec().bounds == default_bounds("stage")
    s = study_from_dict({"optimization": {"bounds": {"secondary": [0.0, 2.0]}}})
    assert s.optimization.bounds == ((MIN_PRIMARY_WEIGHT, 3.0), (0.0, 2.0))


def test_no_k1x_zero_optimum_unless_the_bounds_allow_it():
    # floor-sperling on ERRI low at 120 km/h prefers no primary longitudinal element (optimum on 0)
    kw = {"objective": "floor-sperling", "case": TrackCase("erri-low", 120.0), **FAST}
    wide = optimize_dampers(bounds=(0, 3), **kw)
    assert wide.optimum["primary"] == pytest.approx(0.0, abs=1e-6)
    assert any("k_1x = 0" in w for w in wide.warnings)
    res = optimize_dampers(**kw)
    assert res.optimum["primary"] >= MIN_PRIMARY_WEIGHT
    assert not any("k_1x = 0" in w for w in res.warnings)
    # an optimum on the default lower bound is named as the guidance limit (the floor landscape is too
    # flat for a fast search to land exactly on it, so the warning rule is checked directly)
    from railride.design.optimization import _warnings

    base = {"as_given": {"feasible": True}}
    w = _warnings(DamperProblem(), np.array([MIN_PRIMARY_WEIGHT, 1.0]), True, ["primary"], 5.0, 1.0, base, "W_z")
    assert len(w) == 1 and "wheelsets guided" in w[0]


@pytest.mark.slow
def test_study_optimizes_its_reference_design_over_its_speeds():
    ref = Design("soft", {}, {"k_1z": 4.0e5})
    study = Study("t", rr.VehicleParameters(), "Table 2", (ref, Design("other", {"primary": 2.0})),
                  Case(tracks=("erri-low",), speeds_kmh=(80.0, 160.0), pitch=False),
                  optimization=OptimizationSpec(track="erri-low", speeds_kmh=(80.0, 160.0)))
    res = evaluate_study(study, parts=("comfort", "optimization"))
    opt = res.optimization
    assert opt.case["speeds_kmh"] == [80.0, 160.0]
    # as given = the reference design: its worst Sperling-weighted floor RMS over both speeds, by quadrature
    m = HalfVehicle(ref.parameters(study.vehicle))
    worst = max(track_response_rms(m, o, "erri-low", v, weighting="sperling-vertical")
                for o in ("z_front_ddot", "z_centre_ddot", "z_rear_ddot") for v in (80.0, 160.0))
    assert opt.baseline["as_given"]["objective"] == pytest.approx(worst, rel=2e-3)   # residue engine vs quadrature
    assert res.optimization_effect.speeds_kmh == (80.0, 160.0)
    assert np.isfinite(res.optimization_effect.centre_change_pct)
    assert res.summary.optimization is not None and "80 and 160 km/h" in res.summary.optimization
