"""Sweeps and optimizations of vehicles with networks; a named constant as a variable.

References: `ride_metric` (covariance method, exact) on the model built from
the design's parameters, design by design, written here.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from railride._errors import OptimizationError
from railride.analysis.cases import TrackCase
from railride.analysis.random_response import ride_metric
from railride.design.damper_problem import DamperProblem, parse_variables
from railride.design.sweeps import sweep
from railride.vehicle.model import HalfVehicle
from railride.vehicle.networks import Networks
from railride.vehicle.parameters import VehicleParameters

INERTER = "parallel(spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))"
MAXWELL = "parallel(spring(k_2x), series(damper(c_2x), spring(5.0e6)))"
CLI = [sys.executable, "-c", "import sys; from railride.cli import main; sys.exit(main())"]
FLOOR = ("z_front_ddot", "z_centre_ddot", "z_rear_ddot")


def _floor(params):
    m = HalfVehicle(params)
    return max(ride_metric(m, o, "erri-low", 120.0, weighting="sperling-vertical", method="covariance").rms
               for o in FLOOR)


def test_sweep_with_maxwell_dampers_against_ride_metric():
    p = VehicleParameters().replace(networks=Networks({"secondary_longitudinal": MAXWELL}))
    r = sweep([0.5, 2.0], [0.0, 1.0, 2.5], case=TrackCase("erri-low", 120.0), output="z_front_ddot",
              weighting="sperling-vertical", params=p)
    rms = np.asarray(r.rms)
    for i, wp in enumerate([0.5, 2.0]):
        for j, ws in enumerate([0.0, 1.0, 2.5]):
            q = p.replace(k_1x=wp * p.k_1x, c_1x=wp * p.c_1x, k_2x=ws * p.k_2x, c_2x=ws * p.c_2x)
            ref = ride_metric(HalfVehicle(q), "z_front_ddot", "erri-low", 120.0, weighting="sperling-vertical",
                              method="covariance").rms
            # residue engine (exact) or, at ws = 0 (undamped Maxwell node), the grid fallback (~3e-5)
            assert rms[i, j] == pytest.approx(ref, rel=3e-4)


def test_parse_variables():
    assert parse_variables("stage") == ("stage", {})
    assert parse_variables("b_2z:0:10000") == (None, {"b_2z": (0.0, 10000.0)})
    assert parse_variables(" coefficients , b_2z:10:20") == ("coefficients", {"b_2z": (10.0, 20.0)})
    for bad in ("b_2z:0", "b_2z:5:1", "b_2z:0:inf", "stage,coefficients", "b_2z:0:1,b_2z:0:2", "1b:0:1", ""):
        with pytest.raises(OptimizationError):
            parse_variables(bad)


def test_problem_maps_constants_after_the_weights():
    p = VehicleParameters().replace(networks=Networks({"secondary_vertical": INERTER}))
    prob = DamperProblem("floor-sperling", "stage,b_2z:0:10000", case=TrackCase("erri-low", 120.0), params=p)
    assert prob.names == ("primary", "secondary", "b_2z")
    # the weights' default box (the primary weight at least MIN_PRIMARY_WEIGHT = 0.3: the wheelsets
    # stay guided), then the constant's own range
    np.testing.assert_array_equal(prob.bounds, [[0.3, 3], [0, 3], [0, 10000]])
    th = prob.theta([[2.0, 0.5, 4000.0]])[0]
    np.testing.assert_allclose(th, [2 * p.k_1x, 2 * p.c_1x, 0.5 * p.k_2x, 0.5 * p.c_2x, 4000.0])
    alone = DamperProblem("floor-sperling", "b_2z:0:10000", case=TrackCase("erri-low", 120.0), params=p)
    np.testing.assert_allclose(alone.theta([[300.0]])[0], [p.k_1x, p.c_1x, p.k_2x, p.c_2x, 300.0])
    # the baseline "no longitudinal" of a constants-only problem: stage weights 0, the constant as given
    np.testing.assert_allclose(alone.theta(alone.weights_for(0.0, 0.0)[None])[0], [0, 0, 0, 0, 2000.0])
    got = alone.signal_rms([[0.0], [6000.0]])
    for k, b in enumerate((0.0, 6000.0)):
        q = p.replace(networks=p.networks.with_constants({"b_2z": b}))
        assert got[:, k].max() == pytest.approx(_floor(q), rel=1e-7)     # both exact (residues, Lyapunov)


@pytest.mark.slow
def test_cli_optimizes_the_named_inerter():
    out = subprocess.run([*CLI, "optimize", "--variables", "b_2z:0:10000",
                          "--network", f"secondary_vertical={INERTER}", "--case", "track", "--speed", "120",
                          "--objective", "floor-sperling", "--json"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    res = json.loads(out.stdout)
    b = res["optimum"]["b_2z"]
    p = VehicleParameters().replace(networks=Networks({"secondary_vertical": INERTER}))
    value = _floor(p.replace(networks=p.networks.with_constants({"b_2z": b})))
    assert res["objective"]["value"] == pytest.approx(value, rel=1e-7)
    # no inertance of an independent scan (ride_metric) is better than the optimum
    scan = [_floor(p.replace(networks=p.networks.with_constants({"b_2z": x}))) for x in (0.0, 2500.0, 5000.0,
                                                                                           7500.0, 10000.0)]
    assert value <= min(scan) * (1 + 1e-9)
    assert 0.0 < b < 10000.0


@pytest.mark.slow
def test_cli_refuses_bad_constants_in_one_line():
    for args in (["--variables", "b_9:0:10"], ["--variables", "b_2z:5:1"]):
        out = subprocess.run([*CLI, "optimize", *args, "--network",
                              f"secondary_vertical={INERTER}"], capture_output=True, text=True, timeout=120)
        assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1, out.stderr
        assert "Traceback" not in out.stderr


@pytest.mark.slow
def test_study_optimizes_a_named_constant(tmp_path):
    from railride.study.evaluation import evaluate_study
    from railride.study.spec import load_study

    (tmp_path / "v.toml").write_text(f'[networks]\nsecondary_vertical = "{INERTER}"\n')
    (tmp_path / "s.toml").write_text('[vehicle]\nfile = "v.toml"\n[optimization]\nvariables = "b_2z:0:8000"\n'
                                     'objective = "floor-sperling"\n')
    study = load_study(tmp_path / "s.toml")
    r = evaluate_study(study, parts=("optimization",))
    b = r.optimization.optimum["b_2z"]
    assert 0.0 < b <= 8000.0
    p = study.vehicle
    assert r.optimization.objective["value"] == pytest.approx(
        _floor(p.replace(networks=p.networks.with_constants({"b_2z": b}))), rel=1e-7)
