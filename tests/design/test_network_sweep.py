"""Sweeps over named network constants (``sweep(constants=...)``, ``railride sweep --axis``).

References: `ride_metric` (covariance method: Lyapunov, exact) on a model
built design by design from a network expression with the constant written
into it by hand (no named constant, no ``with_constants``), and the
optimizer (`optimize_dampers`, differential evolution and SLSQP) on the same
problem; they share no code with the sweep's grid or the batch engine but
the model's matrices.
"""

import numpy as np
import pytest

from railride._errors import ParameterError
from railride.analysis.cases import TrackCase
from railride.analysis.random_response import ride_metric
from railride.design.damper_problem import DamperProblem
from railride.design.optimization import optimize_dampers
from railride.design.sweeps import sweep
from railride.vehicle.model import HalfVehicle
from railride.vehicle.networks import Networks
from railride.vehicle.parameters import VehicleParameters

P0 = VehicleParameters()
INERTER = "parallel(spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))"
MOUNT = "parallel(spring(k_2x), series(damper(c_2x), spring(k_m = 5.0e6)))"
TRACK = TrackCase("erri-low", 120.0)
FLOOR = ("z_front_ddot", "z_centre_ddot", "z_rear_ddot")
#: residue engine against the covariance method, both exact: roundoff and the
#: conditioning of the eigenvectors (the tolerance of tests/analysis/test_batched_networks.py)
EXACT = 1e-7


def _by_hand(group, text, output, weighting="sperling-vertical", wp=1.0, ws=1.0):
    p = P0.replace(networks=Networks({group: text}), k_1x=wp * P0.k_1x, c_1x=wp * P0.c_1x,
                   k_2x=ws * P0.k_2x, c_2x=ws * P0.c_2x)
    return ride_metric(HalfVehicle(p), output, "erri-low", 120.0, weighting=weighting, method="covariance").rms


def test_inerter_sweep_against_ride_metric_by_hand():
    p = P0.replace(networks=Networks({"secondary_vertical": INERTER}))
    values = np.array([0.0, 1500.0, 6000.0])
    r = sweep(case=TRACK, output="z_front_ddot", weighting="sperling-vertical", params=p,
              constants={"b_2z": values})
    assert r.rms.shape == (1, 1, 3) and r.evaluations == 3
    for k, b in enumerate(values):
        # b = 0 removes the inerter: the expression without it
        text = ("parallel(spring(k_2z), damper(c_2z))" if b == 0 else
                f"parallel(spring(k_2z), damper(c_2z), inerter({float(b)!r}))")
        assert r.rms[0, 0, k] == pytest.approx(_by_hand("secondary_vertical", text, "z_front_ddot"), rel=EXACT)


def test_weight_by_constant_map_against_ride_metric_by_hand():
    # end-mount stiffness of the longitudinal dampers against the secondary weight
    p = P0.replace(networks=Networks({"secondary_longitudinal": MOUNT}))
    ws, km = np.array([0.5, 2.0]), np.array([1e6, 2e7])
    r = sweep([1.0], ws, case=TRACK, output="theta_c_ddot", weighting=None, params=p, constants={"k_m": km})
    assert r.rms.shape == (1, 2, 2) and r.constant_units == {"k_m": "N/m"}
    for j, w in enumerate(ws):
        for k, s in enumerate(km):
            text = f"parallel(spring(k_2x), series(damper(c_2x), spring({float(s)!r})))"
            ref = _by_hand("secondary_longitudinal", text, "theta_c_ddot", weighting=None, ws=w)
            assert r.rms[0, j, k] == pytest.approx(ref, rel=EXACT)
    o = r.optimum
    assert set(o) >= {"primary", "secondary", "k_m", "rms"}
    assert o["rms"] == float(np.min(r.rms))
    d = r.to_dict()
    assert d["constants"] == {"k_m": [1e6, 2e7]} and d["optimum"]["k_m"] == o["k_m"]


def test_inerter_sweep_optimum_agrees_with_optimize():
    # the optimizer's floor-sperling objective is the worst of the three floor points: the same
    # problem on the grid is the pointwise maximum of three sweeps
    p = P0.replace(networks=Networks({"secondary_vertical": INERTER}))
    values = np.linspace(0.0, 10000.0, 21)
    worst = np.max([sweep(case=TRACK, output=o, weighting="sperling-vertical", params=p,
                          constants={"b_2z": values}).rms.ravel() for o in FLOOR], axis=0)
    b_grid = values[int(np.argmin(worst))]
    assert 0 < b_grid < 10000                                        # an interior optimum on the grid
    res = optimize_dampers(DamperProblem("floor-sperling", "b_2z:0:10000", case=TRACK, params=p),
                           seed=0, popsize=8, maxiter=30, grid_points=0)
    # a smooth objective with one minimum: the continuous optimum lies within one grid
    # spacing of the best grid point
    assert abs(res.optimum["b_2z"] - b_grid) <= values[1] - values[0]
    assert res.objective["value"] <= worst.min() * (1 + 1e-9)


def test_bad_constants_are_refused_by_name():
    p = P0.replace(networks=Networks({"secondary_vertical": INERTER}))
    for constants, match in (({"b_9": [1.0]}, "b_9"), ({"b_2z": [-1.0]}, "b_2z"), ({"b_2z": [np.nan]}, "b_2z"),
                             ({"b_2z": []}, "b_2z"), ({"b_2z": [[1.0, 2.0]]}, "b_2z"), ([("b_2z", 1.0)], "dict")):
        with pytest.raises(ParameterError, match=match):
            sweep(params=p, constants=constants)
    with pytest.raises(ParameterError, match="none"):
        sweep(constants={"b_2z": [1.0]})                             # the default vehicle names no constant
