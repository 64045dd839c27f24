"""The batched engines (sine, grid, residue) on vehicles with suspension networks.

References: the single-design functions, design by design (the model built
from the design's parameters, `ride_metric` with its covariance method
(exact, Lyapunov) or its frequency method, and the model's direct
frequency response); they share no code with the batched realization of
railride.analysis.batched._networks but the model's matrices.
"""

import numpy as np
import pytest

from railride._errors import ParameterError
from railride.analysis.batched.affine import AffineHalfVehicle
from railride.analysis.batched.evaluator import ResponseEvaluator
from railride.analysis.cases import SineCase, TrackCase
from railride.analysis.random_response import ride_metric
from railride.vehicle.model import HalfVehicle
from railride.vehicle.networks import Networks
from railride.vehicle.parameters import VehicleParameters

P0 = VehicleParameters()
MAXWELL = {"secondary_longitudinal": "parallel(spring(k_2x), series(damper(c_2x), spring(5.0e6)))"}
INERTER = {"secondary_vertical": "parallel(spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))"}
SIGNALS = [("z_front_ddot", "sperling-vertical"), ("z_centre_ddot", None)]


def _designs(model, n=5, seed=3):
    rng = np.random.default_rng(seed)
    return model.base[None, :] * rng.uniform(0.2, 3.0, (n, len(model.coefficients)))


def _reference(model, theta, method):
    return np.array([[ride_metric(HalfVehicle(model.parameters(t)), o, "erri-low", 120.0, weighting=w,
                                  method=method).rms for t in theta] for o, w in SIGNALS])


@pytest.mark.parametrize("nets, constants", [(MAXWELL, ()), (INERTER, ("b_2z",))])
def test_residue_engine_against_covariance(nets, constants):
    # both exact (residues vs Lyapunov): agreement to roundoff; 1e-7 leaves
    # room for the conditioning of the eigenvectors (observed 1e-8)
    model = AffineHalfVehicle(P0.replace(networks=Networks(nets)), constants=constants)
    theta = _designs(model)
    ev = ResponseEvaluator(SIGNALS, TrackCase("erri-low", 120.0), model=model)
    assert ev.method == "residue" and type(ev).__name__ == "NetworkResidueEvaluator"
    np.testing.assert_allclose(ev.rms(theta), _reference(model, theta, "covariance"), rtol=1e-7)


@pytest.mark.parametrize("nets, constants", [(MAXWELL, ()), (INERTER, ("b_2z",))])
def test_grid_engine_against_covariance(nets, constants):
    # the grid quadrature (the base design's grid for every design) is
    # accurate to ~3e-5 of the exact variance; 3e-4 on the RMS
    model = AffineHalfVehicle(P0.replace(networks=Networks(nets)), constants=constants)
    theta = _designs(model, n=4)
    ev = ResponseEvaluator(SIGNALS, TrackCase("erri-low", 120.0), model=model, method="frequency")
    np.testing.assert_allclose(ev.rms(theta), _reference(model, theta, "covariance"), rtol=3e-4)


def test_sine_engine_against_direct_response():
    model = AffineHalfVehicle(P0.replace(networks=Networks({**MAXWELL, **INERTER})), constants=("b_2z",))
    theta = _designs(model, n=4)
    case = SineCase(1.3, 0.01, "z_w1")
    got = ResponseEvaluator([("theta_c_ddot", None)], case, model=model).rms(theta)[0]
    ref = [abs(HalfVehicle(model.parameters(t)).frequency_response([1.3], inputs=["z_w1"],
                                                                    outputs=["theta_c_ddot"])
               .response[0, 0, 0]) * 0.01 / np.sqrt(2) for t in theta]
    np.testing.assert_allclose(got, ref, rtol=1e-10)      # the same direct solve, other assembly


def test_degenerate_designs_fall_back():
    # a zero damper weight leaves the Maxwell node undamped (the batched
    # realization is not regular there), zero primary weights leave rigid
    # modes: the engines solve those designs directly
    model = AffineHalfVehicle(P0.replace(networks=Networks(MAXWELL)))
    theta = model.base[None, :] * np.array([[1.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0], [1.0, 1.0, 0.0, 0.0]])
    ev = ResponseEvaluator(SIGNALS, TrackCase("erri-low", 120.0), model=model)
    np.testing.assert_allclose(ev.rms(theta), _reference(model, theta, "frequency"), rtol=3e-4)


def test_constant_changes_the_mass_matrix():
    model = AffineHalfVehicle(P0.replace(networks=Networks(INERTER)), constants=("b_2z",))
    theta = np.array([np.r_[model.base[:4], b] for b in (0.0, 500.0, 7000.0)])
    for t, M in zip(theta, model.mass(theta)):
        np.testing.assert_allclose(M, HalfVehicle(model.parameters(t)).M, rtol=1e-12, atol=1e-9)


def test_bad_networks_and_constants_refused():
    with pytest.raises(ParameterError, match="not affine"):
        AffineHalfVehicle(P0.replace(networks=Networks(
            {"secondary_longitudinal": "parallel(series(spring(k_2x), spring(5.0e6)), damper(c_2x))"})))
    with pytest.raises(ParameterError, match="b_9"):
        AffineHalfVehicle(P0.replace(networks=Networks(INERTER)), constants=("b_9",))
    model = AffineHalfVehicle(P0.replace(networks=Networks(INERTER)), constants=("b_2z",))
    with pytest.raises(ParameterError, match=r"shape \(N, 5\)"):
        model.check_theta(np.ones((2, 4)))


def test_plain_model_unchanged():
    model = AffineHalfVehicle(P0)
    assert not model.has_networks and model.coefficients == ("k_1x", "c_1x", "k_2x", "c_2x")
    assert "M" not in model.parts


@pytest.mark.parametrize("nets", [
    pytest.param(                                      # its covariance reference: ~4 s
        {"secondary_longitudinal": "parallel(spring(k_2x), series(damper(c_2x), spring(5.0e6)))",
         "primary_vertical": "parallel(spring(k_1z), damper(c_1z), series(spring(1.0e6), "
                             "parallel(spring(2.0e6), series(spring(3.0e6), damper(1.0e4)))))"},
        marks=pytest.mark.slow),
    {"secondary_vertical": "parallel(spring(k_2z), damper(c_2z), series(spring(1.0e6), inerter(500.0)))"},
])
def test_residue_blocks_with_flexible_body_and_junctions(nets):
    # symmetry blocks on M, K, C with massless, damped and spring-only junctions, and a bending mode
    from railride.vehicle.car_body import CarBody

    p = P0.replace(networks=Networks(nets), car_body=CarBody([9.0], 0.02))
    model = AffineHalfVehicle(p)
    theta = _designs(model, n=3, seed=7)
    ev = ResponseEvaluator(SIGNALS, TrackCase("erri-low", 120.0), model=model)
    assert len(ev._block_parts()) > 1                      # the symmetry split applies
    np.testing.assert_allclose(ev.rms(theta), _reference(model, theta, "covariance"), rtol=1e-7)
