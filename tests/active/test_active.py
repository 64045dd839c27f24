"""Tests of the actuated plants and the active-suspension controllers."""

import math

import control
import numpy as np
import pytest

from railride._errors import ControllerError, ModelError
from railride.active.tuning import design_controller
from railride.active.problem import design_problem, passive_design
from railride.active.evaluation import evaluate_controller
from railride.active.h2 import h2_lmi_design
from railride.active.lqg import lqg_design
from railride.active.lqr import lqr_design, lqr_gain
from railride.active.skyhook import skyhook_design
from railride.active.names import ACTUATOR_LAYOUTS
from railride.active.plants import actuated_plant
from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters

ZERO_WEIGHTS = dict(primary=0.0, secondary=0.0)


@pytest.fixture(scope="module")
def vehicle():
    return HalfVehicle()


@pytest.fixture(scope="module")
def vertical(vehicle):
    return actuated_plant(vehicle, "secondary-vertical")


@pytest.fixture(scope="module")
def track_filter():
    from railride.track.spectra import track_spectrum

    return track_spectrum("erri-low").shaping_filter(120.0)[0, 0]


def _assert_same_response(cl, sys, outs):
    """The design's closed loop against python-control's interconnection, at three frequencies."""
    idx = [list(cl.output_labels).index(o) for o in outs]
    for f in (0.5, 1.3, 6.0):
        ref = _siso_response(np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.C),
                             np.asarray(sys.D), f)
        got = _siso_response(cl.A, cl.B, cl.C[idx], cl.D[idx], f)
        np.testing.assert_allclose(got, ref, rtol=1e-8, atol=1e-10 * np.abs(ref).max())


def _siso_response(A, B, C, D, f_hz):
    s = 2j * np.pi * f_hz
    return C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D


# ------------------------------------------------------------- LQR core
@pytest.mark.parametrize("a, b, q, r", [(1.0, 1.0, 3.0, 1.0), (-0.5, 2.0, 3.0, 0.7),
                                        (4.0, 0.3, 1e-2, 5.0)])
def test_scalar_lqr_matches_closed_form(a, b, q, r):
    # x' = a x + b u: P = (a + sqrt(a^2 + b^2 q / r)) r / b^2, K = b P / r.
    # Tolerance 1e-10 relative: a Riccati solve of a 1x1 problem.
    P_ref = (a + math.sqrt(a * a + b * b * q / r)) * r / (b * b)
    K, P = lqr_gain([[a]], [[b]], [[q]], [[r]])
    assert P[0, 0] == pytest.approx(P_ref, rel=1e-10)
    assert K[0, 0] == pytest.approx(b * P_ref / r, rel=1e-10)


def test_double_integrator_lqr_matches_hand_solution():
    # x1' = x2, x2' = u, Q = diag(1, 0), R = 1: the Riccati equation gives
    # p12 = 1, p22 = sqrt(2), p11 = sqrt(2) (solved by hand), K = [1, sqrt(2)].
    K, P = lqr_gain([[0, 1], [0, 0]], [[0], [1]], np.diag([1.0, 0.0]), [[1.0]])
    r2 = math.sqrt(2.0)
    np.testing.assert_allclose(P, [[r2, 1.0], [1.0, r2]], rtol=1e-10)
    np.testing.assert_allclose(K, [[1.0, r2]], rtol=1e-10)


@pytest.mark.parametrize("Q, R, match", [
    ([[-1.0]], [[1.0]], "Q: expected a positive semidefinite"),
    ([[1.0]], [[0.0]], "R: expected a positive definite"),
    ([[1.0]], [[-2.0]], "R: expected a positive definite"),
])
def test_lqr_rejects_indefinite_weights(Q, R, match):
    with pytest.raises(ControllerError, match=match):
        lqr_gain([[1.0]], [[1.0]], Q, R)


def test_lqr_rejects_unstabilizable_and_undetectable():
    # Unstable mode at s = 1 that the input cannot reach.
    with pytest.raises(ControllerError, match="not stabilizable"):
        lqr_gain(np.diag([1.0, -1.0]), [[0.0], [1.0]], np.eye(2), [[1.0]])
    # Unstable mode with zero cost.
    with pytest.raises(ControllerError, match="not detectable"):
        lqr_gain(np.diag([1.0, -1.0]), [[1.0], [1.0]], np.diag([0.0, 1.0]), [[1.0]])


# ---------------------------------------------------------------- plant
@pytest.mark.parametrize("layout", list(ACTUATOR_LAYOUTS))
def test_force_columns_match_direct_solve(vehicle, layout):
    # Independent reference: (-w^2 M + j w C + K) Q = -A_F, with A_F the element
    # coefficient vectors, then body accelerations -w^2 Q. Tolerance 1e-9:
    # two exact linear solves in double precision.
    plant = actuated_plant(vehicle, layout)
    A_F = np.column_stack([e.a for e in vehicle.elements if e.name in ACTUATOR_LAYOUTS[layout]])
    C, _, Du = plant.output_matrices(["z_c_ddot", "theta_c_ddot", "deflection_" + plant.actuators[0]])
    for f in (0.3, 1.7, 9.0):
        w = 2 * np.pi * f
        Qd = np.linalg.solve(-w * w * vehicle.M + 1j * w * vehicle.C + vehicle.K, -A_F)
        ref = np.vstack([-w * w * Qd[[0, 2]], A_F[:, :1].T @ Qd])
        got = _siso_response(plant.A, plant.B_u, C, Du, f)
        np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


def test_track_columns_match_model_frequency_response(vehicle, vertical):
    # The disturbance part is the model's own displacement form; compared with
    # the model's direct solve (a different code path). Tolerance 1e-9.
    outs = ["z_front_ddot", "theta_c_ddot", "deflection_z2_front"]
    C, Dw, _ = vertical.output_matrices(outs)
    fr = vehicle.frequency_response([0.8, 4.0], inputs=["z_w1", "z_w2", "z_w3", "z_w4"], outputs=outs)
    for k, f in enumerate(fr.frequency_hz):
        got = _siso_response(vertical.A, vertical.B_w, C, Dw, f)
        np.testing.assert_allclose(got, fr.response[:, :, k], rtol=1e-9)


def test_unknown_layout_and_output_are_rejected(vehicle, vertical):
    with pytest.raises(ControllerError, match="actuators: unknown layout 'tertiary'"):
        actuated_plant(vehicle, "tertiary")
    with pytest.raises(ModelError, match="z_b1_ddot"):
        vertical.output_matrices(["z_b1_ddot"])


def test_zero_weights_vertical_actuators_design_on_coupled_subsystem():
    # With zero longitudinal weights x_c, x_b1, x_b2 are free rigid bodies that
    # neither the vertical track nor vertical actuators can move: the plant
    # drops those 6 states (eigenvalue 0), the I/O map is unchanged, and LQR
    # works on the rest.
    m0 = HalfVehicle(VehicleParameters().scaled(**ZERO_WEIGHTS))
    plant = actuated_plant(m0, "secondary-vertical")
    assert plant.nstates == 12
    np.testing.assert_allclose(plant.removed_modes, 0.0, atol=1e-8)
    C, Dw, _ = plant.output_matrices(["theta_c_ddot", "z_front_ddot"])
    fr = m0.frequency_response([1.1], inputs=["z_w1", "z_w2", "z_w3", "z_w4"],
                               outputs=["theta_c_ddot", "z_front_ddot"])
    np.testing.assert_allclose(_siso_response(plant.A, plant.B_w, C, Dw, 1.1),
                               fr.response[:, :, 0], rtol=1e-9)
    d = lqr_design(plant, rho=1.0)
    assert d.max_real_pole < 0


def test_zero_weights_longitudinal_actuators_need_a_deflection_weight():
    # The secondary longitudinal actuators move x_b - x_c (a free double
    # integrator at zero weights) which the ride cost does not see: undetectable.
    # The common translation is removed (no input reaches it).
    m0 = HalfVehicle(VehicleParameters().scaled(**ZERO_WEIGHTS))
    plant = actuated_plant(m0, "secondary-longitudinal")
    assert plant.removed_modes.size == 2
    with pytest.raises(ControllerError, match="not detectable"):
        lqr_design(plant, rho=1.0)
    d = lqr_design(plant, rho=1.0, deflection_weight=1.0)
    assert d.max_real_pole < 0


# ---------------------------------------------------------- controllers
@pytest.mark.parametrize("layout", list(ACTUATOR_LAYOUTS))
def test_lqr_closed_loop_is_stable(vehicle, layout):
    d = lqr_design(actuated_plant(vehicle, layout), rho=0.1)
    assert d.max_real_pole < 0
    assert set(d.closed_loop.input_labels) == {"z_w1", "z_w2", "z_w3", "z_w4"}


@pytest.mark.parametrize("kwargs, match", [
    (dict(rho=0.0), "rho: expected a finite number > 0"),
    (dict(rho=-1.0), "rho"),
    (dict(performance={"z_front_ddot": -1.0}), "positive semidefinite"),
    (dict(deflection_weight=-0.5), "deflection_weight"),
    (dict(performance={"z_b1_ddot": 1.0}), "z_b1_ddot"),
])
def test_design_problem_rejects_bad_weights(vertical, kwargs, match):
    with pytest.raises((ControllerError, ModelError), match=match):
        design_problem(vertical, **kwargs)


def test_skyhook_equals_dampers_to_the_sky(vehicle, vertical):
    # Independent reference: the passive model with the skyhook force pair
    # written into the damping matrix. The actuator force F_i = -c_sky g_i.q_dot
    # (g = e_zc +/- l_c e_thc, the body point above pivot i) acts as the
    # generalized force -a_i F_i (a_i the secondary element's coefficients: on
    # the body +g_i F_i, the reaction on the bogie), so
    # C_sky = C - c_sky sum_i a_i g_i^T (not symmetric), solved directly.
    c_sky = 3.0e4
    d = skyhook_design(vertical, c_sky)
    lc = vehicle.params.l_c
    g = np.zeros((9, 2))
    g[0], g[2] = 1.0, [lc, -lc]
    a = np.column_stack([e.a for e in vehicle.elements if e.name in ("z2_front", "z2_rear")])
    Csky = vehicle.C - c_sky * a @ g.T
    cl = d.closed_loop
    idx = [list(cl.output_labels).index(o) for o in ("theta_c_ddot", "z_front_ddot")]
    for f in (0.7, 2.5):
        w = 2 * np.pi * f
        Qd = np.linalg.solve(-w * w * vehicle.M + 1j * w * Csky + vehicle.K,
                             vehicle.K_u[:, :4] + 1j * w * vehicle.C_u[:, :4])
        ref = -w * w * np.vstack([Qd[2], Qd[0] + lc * Qd[2]])
        got = _siso_response(cl.A, cl.B, cl.C[idx], cl.D[idx], f)
        np.testing.assert_allclose(got, ref, rtol=1e-9)


def test_skyhook_refuses_longitudinal_layouts(vehicle):
    with pytest.raises(ControllerError, match="secondary-vertical"):
        skyhook_design(actuated_plant(vehicle, "secondary-longitudinal"), 1e4)
    with pytest.raises(ControllerError, match="c_sky"):
        skyhook_design(actuated_plant(vehicle, "secondary-vertical"), -1.0)


def test_lqg_closed_loop_matches_interconnection(vertical, track_filter):
    # The closed loop assembled by hand against python-control's interconnect
    # of the plant with the controller written as its own system:
    # xe' = Ae xe + Be F + L (y - Ce xe - D F), F = -Ke xe, with y the plant's
    # measured outputs (which contain D F). Tolerance 1e-8 relative: two
    # realizations of one system compared at three frequencies.
    d = lqg_design(vertical, track_filter, rho=1.0)
    assert d.max_real_pole < 0
    est, L, Ke = d.info["estimator"], d.info["kalman_gain"], d.gain
    assert np.max(np.linalg.eigvals(est["A"] - L @ est["C"]).real) < 0   # estimator converges
    meas = list(d.info["measurements"])
    outs = ["theta_c_ddot", "actuator_force_z2_front"]
    plant_sys = vertical.statespace(outputs=meas + outs[:1])
    Ac = est["A"] - L @ est["C"] - (est["B"] - L @ est["D"]) @ Ke
    ctrl = control.ss(Ac, L, -Ke, np.zeros((Ke.shape[0], len(meas))),
                      inputs=meas, outputs=list(vertical.force_inputs), name="ctrl")
    force = control.ss([], [], [], [[1.0, 0.0]], inputs=list(vertical.force_inputs),
                       outputs=outs[1:], name="force")
    sys = control.interconnect([plant_sys, ctrl, force], inputs=["z_w1", "z_w2", "z_w3", "z_w4"],
                               outputs=outs)
    _assert_same_response(d.closed_loop, sys, outs)


def test_lqg_rejects_bad_sensors(vertical, track_filter):
    with pytest.raises(ControllerError, match="accelerometer_noise"):
        lqg_design(vertical, track_filter, accelerometer_noise=0.0)
    with pytest.raises(ControllerError, match="measurements"):
        lqg_design(vertical, track_filter, measurements=[])


# ------------------------------------------------------- LMI cross-check
@pytest.fixture(scope="module")
def lmi_design(vertical):
    return h2_lmi_design(vertical, rho=0.1)


@pytest.mark.slow                                  # the lmi_design fixture: a 27-state LMI, 3-4 s
def test_h2_lmi_agrees_with_lqr_on_the_vehicle(vertical, lmi_design):
    # Two independent methods on the 27-state vehicle problem (18 plant + 9
    # Sperling filter states): cvxpy/Clarabel LMI vs the Riccati equation.
    # Objective (squared H2 norm) to 1e-6 relative: the solver's gap
    # tolerance is 1e-9, relative to a normalized cost of order 1. Gain to
    # 1e-4 relative: the cost is flat (quadratic) around the optimum, so the
    # gain is determined to about the square root of the objective accuracy.
    K_lqr = lqr_design(vertical, rho=0.1, cost="sperling-weighted").gain
    assert np.linalg.norm(lmi_design.gain - K_lqr) / np.linalg.norm(K_lqr) < 1e-4
    assert lmi_design.info["lmi_objective"] == pytest.approx(lmi_design.info["lqr_objective"], rel=1e-6)
    assert lmi_design.max_real_pole < 0


@pytest.mark.slow                                  # the lmi_design fixture
def test_h2_lmi_is_a_lower_bound_for_other_gains(vertical, lmi_design):
    # Any other stabilizing state feedback (here skyhook, extended by zero on
    # the filter states) has a larger H2 cost on the same problem.
    import scipy.linalg

    prob = lmi_design.problem
    K_sky = skyhook_design(vertical, 2e4).gain
    K = np.hstack([K_sky, np.zeros((2, prob.n_filter_states))])
    Acl = prob.A - prob.B @ K
    Cz = prob.C_z - prob.D_zu @ K
    obj, Bw = lmi_design.info["lmi_objective"], lmi_design.info["lmi_disturbance"]
    X = scipy.linalg.solve_continuous_lyapunov(Acl, -Bw @ Bw.T)
    assert np.trace(Cz @ X @ Cz.T) > obj


def test_design_controller_rejects_unknown(vertical):
    with pytest.raises(ControllerError, match="controller: unknown 'pid'"):
        design_controller(vertical, "pid", "erri-low", 120.0)
    with pytest.raises(ControllerError, match="max_force_rms"):
        design_controller(vertical, "lqr", "erri-low", 120.0, max_force_rms=-5.0)


# ------------------------------------------------- LQR cost diagnostics
def test_lqr_cost_is_the_riccati_trace_and_a_lower_bound(vertical):
    # lqr_cost solves a Lyapunov equation for the given gain; at the LQR gain
    # it must equal trace(P) of the Riccati equation (two different solvers):
    # tolerance 1e-8 relative, double-precision Lyapunov/Riccati residuals on
    # a 27-state problem. Any other stabilizing gain (skyhook, extended by
    # zero on the filter states) has P_K >= P, so a larger trace.
    from railride.active.lqr import lqr_cost

    d = lqr_design(vertical, rho=0.1)
    assert lqr_cost(d.problem, d.gain) == pytest.approx(np.trace(d.info["riccati"]), rel=1e-8)
    assert lqr_cost(d.problem, skyhook_design(vertical, 5e4).gain) > np.trace(d.info["riccati"])
    assert lqr_cost(d.problem, -1e7 * d.gain) == math.inf          # destabilizing gain
    with pytest.raises(ControllerError, match="gain: expected shape"):
        lqr_cost(d.problem, np.zeros((3, 3)))


@pytest.mark.slow
def test_track_cost_agrees_with_covariance_method(vertical):
    # track_cost integrates each term over frequency with ride's own Sperling
    # weighting. Independent route: rows of the design problem's cost output
    # z = (C_z - D_zu K) x (the design's own Sperling filter states inside
    # the loop), variances by the exact lagged-covariance method. Checked for
    # the front floor and a force term (2 s each). Tolerance 2e-3
    # relative: the frequency rule's quadrature error.
    import control

    from railride.active.evaluation import track_cost
    from railride.analysis.random_response import track_response_rms

    from railride.active.problem import physical_state_shift

    d = lqr_design(vertical, rho=1e-3, deflection_weight=0.5, cost="sperling-weighted")
    prob = d.problem
    Acl = prob.A - prob.B @ d.gain
    Cz = prob.C_z - prob.D_zu @ d.gain
    # The gain acts on the physical state x + S z_w: input matrix B_w - B K S,
    # feedthrough -D_zu K S on the cost rows.
    S = np.vstack([physical_state_shift(vertical), np.zeros((prob.A.shape[0] - vertical.nstates, 4))])
    # Rows of C_z: 3 performance outputs, 2 deflections, 2 forces.
    rows = {"z_front_ddot": 0, "force_z2_rear": 6}
    idx = list(rows.values())
    Dz = -(prob.D_zu @ d.gain @ S)[idx]
    assert np.abs(Dz[0]).max() == 0.0   # the Sperling filter output has no feedthrough
    sys = control.ss(Acl, prob.B_w - prob.B @ d.gain @ S, Cz[idx], Dz,
                     inputs=["z_w1", "z_w2", "z_w3", "z_w4"], outputs=list(rows))
    ref = {o: track_response_rms(sys, o, "erri-low", 120.0, params=vertical.model.params,
                                 method="covariance") ** 2 for o in rows}
    tc = track_cost(prob, d, "erri-low", 120.0)
    assert set(tc["performance"]) == {"z_front_ddot", "z_centre_ddot", "z_rear_ddot"}
    assert tc["performance"]["z_front_ddot"] == pytest.approx(ref["z_front_ddot"], rel=2e-3)
    assert set(tc["deflection"]) == {"z2_front", "z2_rear"}
    assert tc["force"]["z2_rear"] == pytest.approx(ref["force_z2_rear"], rel=2e-3)
    parts = [v for k in ("performance", "deflection", "force") for v in tc[k].values()]
    assert tc["total"] == pytest.approx(sum(parts), rel=1e-12)
    assert track_cost(prob, passive_design(vertical), "erri-low", 120.0)["force"] == {
        "z2_front": 0.0, "z2_rear": 0.0}


# --------------------------------------------------------- lqr-track
@pytest.fixture(scope="module")
def track_design(vertical, track_filter):
    from railride.active.lqr import lqr_track_design

    return lqr_track_design(vertical, track_filter, rho=1e-3)


def test_lqr_track_feedback_part_is_the_lqr_gain(vertical, track_design):
    # The track filters are an exogenous stable system: the Riccati equation
    # of the augmented model has the plain LQR solution in its plant block,
    # so the feedback gain on [plant; filter] equals lqr_design's at the same
    # rho (textbook result, independent of our code). Tolerance 1e-6 relative:
    # two Riccati solves of different size.
    K = lqr_design(vertical, rho=1e-3, cost="sperling-weighted").gain
    Kx = track_design.gain[:, :K.shape[1]]
    assert np.linalg.norm(Kx - K) / np.linalg.norm(K) < 1e-6
    assert track_design.max_real_pole < 0
    assert track_design.info["track_gain"].shape == (2, 8)


def test_lqr_track_closed_loop_matches_interconnection(vertical, track_design):
    # The closed loop assembled by hand against python-control's interconnect
    # of: the plant (track and force inputs), the Sperling filters driven by
    # the floor accelerations, a differentiator s/(1 + s/wd) per wheel, and the
    # static controller F = -Kx [x_p; x_f] - G [z_w; z_w_dot] with the track
    # gain of track_gain. Tolerance 1e-8 relative at three frequencies.
    import control

    d, prob = track_design, track_design.problem
    wd = 2 * np.pi * d.info["velocity_bandwidth_hz"]
    perf = list(prob.performance)
    n, nd = vertical.nstates, prob.A.shape[0]
    outs = ["theta_c_ddot", "actuator_force_z2_front"]
    plant_sys = vertical.statespace(outputs=perf + outs)
    Af, Bf, Cf, Df = prob.filter_blocks()
    # Controller state: plant state is taken from the plant as an output.
    plant_x = control.ss(vertical.A, np.hstack([vertical.B_w, vertical.B_u]), np.eye(n),
                         np.zeros((n, 6)), inputs=["z_w1", "z_w2", "z_w3", "z_w4"] + list(vertical.force_inputs),
                         outputs=[f"x{i}" for i in range(n)], name="px")
    filt = control.ss(Af, Bf, np.eye(Af.shape[0]), np.zeros((Af.shape[0], len(perf))), inputs=perf,
                      outputs=[f"f{i}" for i in range(Af.shape[0])], name="filt")
    diff = [control.ss([[-wd]], [[wd]], [[-wd]], [[wd]], inputs=[f"z_w{i}"], outputs=[f"v{i}"],
                       name=f"diff{i}") for i in range(1, 5)]
    G = d.info["track_gain"]
    Kx = d.gain[:, :nd]
    ins = [f"x{i}" for i in range(n)] + [f"f{i}" for i in range(Af.shape[0])]
    wv = [s for i in range(1, 5) for s in (f"z_w{i}", f"v{i}")]
    ctrl = control.ss([], [], [], np.hstack([-Kx, -G]), inputs=ins + wv,
                      outputs=list(vertical.force_inputs), name="ctrl")
    sys = control.interconnect([plant_sys, plant_x, filt, *diff, ctrl],
                               inputs=["z_w1", "z_w2", "z_w3", "z_w4"], outputs=outs)
    _assert_same_response(d.closed_loop, sys, outs)


def test_lqr_track_result_does_not_hang_on_the_velocity_bandwidth(vertical, track_filter):
    # The differentiator stands for the track-velocity sensor; 100 Hz and
    # 400 Hz must give the same ride and force RMS to 1 % (the responses
    # that matter lie below 20 Hz), otherwise the bandwidth drives the result.
    from railride.active.lqr import lqr_track_design

    from railride.analysis.random_response import track_response_rms

    front, forces = [], []
    for f in (100.0, 400.0):
        d = lqr_track_design(vertical, track_filter, rho=5e-5, velocity_bandwidth_hz=f)
        forces.append(evaluate_controller(d, "erri-low", 120.0, forces_only=True).rms_n)
        front.append(track_response_rms(d.closed_loop, "z_front_ddot", "erri-low", 120.0,
                                        weighting="sperling-vertical"))
    assert front[1] == pytest.approx(front[0], rel=1e-2)
    np.testing.assert_allclose(forces[1], forces[0], rtol=1e-2)


@pytest.mark.parametrize("layout", ["secondary-longitudinal", "primary-longitudinal"])
def test_lqr_track_is_stable_on_longitudinal_layouts_and_zero_weights(layout, track_filter):
    from railride.active.lqr import lqr_track_design

    assert lqr_track_design(actuated_plant(HalfVehicle(), layout), track_filter, rho=0.1).max_real_pole < 0
    m0 = HalfVehicle(VehicleParameters().scaled(**ZERO_WEIGHTS))
    d = lqr_track_design(actuated_plant(m0, "secondary-vertical"), track_filter, rho=0.1)
    assert d.max_real_pole < 0


def test_lqr_track_rejects_bad_input(vertical, track_filter):
    import control

    from railride.active.lqr import lqr_track_design

    with pytest.raises(ControllerError, match="velocity_bandwidth_hz"):
        lqr_track_design(vertical, track_filter, velocity_bandwidth_hz=0.0)
    with pytest.raises(ControllerError, match="relative degree two"):
        lqr_track_design(vertical, control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]))
    with pytest.raises(ControllerError, match="stable shaping filter"):
        lqr_track_design(vertical, control.ss([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]]))
    with pytest.raises(ControllerError, match="track_filter: expected a python-control"):
        lqr_track_design(vertical, "erri-low")
    with pytest.raises(ControllerError, match="unknown option"):
        design_controller(vertical, "lqr-track", "erri-low", 120.0, noise=1.0)


def test_closed_loop_modal_response_equals_direct_solve(vertical, track_filter):
    # The closed loop's outputs share one eigendecomposition (modal form,
    # balanced). Independent route: the direct solve of (jw I - A) X = B at
    # every frequency. Tolerance 1e-9 relative to the largest response
    # entry: the modal form's roundoff, ~eps cond(V) with cond(V) < 1e6.
    from railride.analysis._plant import _Responses, _ss_response
    from railride.active.evaluation import _io_system

    d = lqg_design(vertical, track_filter, 1e-2)
    sys = _io_system(d.closed_loop)
    resp = _Responses(sys)
    assert resp._setup() is not False                 # the loop is evaluated in modal form
    f = np.geomspace(0.01, 200.0, 400)
    ins = [list(sys.input_labels).index(u) for u in ("z_w1", "z_w2", "z_w3", "z_w4")]
    rows = list(range(sys.noutputs))
    A, B, C, D = (np.asarray(m, float) for m in (sys.A, sys.B, sys.C, sys.D))
    direct = _ss_response(A, B[:, ins], C, D[:, ins], f)
    modal = resp.response(rows, ins, f)
    scale = np.abs(direct).max(axis=(1, 2))[:, None, None]     # per output
    assert np.all(np.abs(modal - direct) <= 1e-9 * scale)


def test_evaluate_controller_outputs_subset(vertical):
    # outputs=... computes only the named outputs; each equals the full
    # evaluation's value exactly (same engine, same grids), the forces are
    # always there, and an unknown name is an error naming it.
    d = lqr_design(vertical, rho=1e-2)
    full = evaluate_controller(d, "erri-low", 120.0)
    part = evaluate_controller(d, "erri-low", 120.0, outputs=("z_front_ddot", "theta_c_ddot"))
    assert set(part.sperling_rms) == {"z_front_ddot"} and set(part.rms) == {"z_front_ddot", "theta_c_ddot"}
    assert part.sperling_rms["z_front_ddot"] == full.sperling_rms["z_front_ddot"]
    assert part.rms["theta_c_ddot"] == full.rms["theta_c_ddot"]
    assert part.we_rms == full.we_rms and part.deflection_rms_m == {}
    assert part.actuator_force_rms_n == full.actuator_force_rms_n
    assert "z_front_ddot_sperling_rms" in part.metrics() and "z_rear_ddot_rms" not in part.metrics()
    with pytest.raises(ControllerError, match="z_roof"):
        evaluate_controller(d, "erri-low", 120.0, outputs=("z_roof",))


def test_actuator_forces_is_a_result_not_a_sequence():
    # railride keeps no compatibility behaviour: the force RMS values are rms_n, their largest max_n
    from railride.active.evaluation import ActuatorForces

    f = ActuatorForces(("secondary_vertical_front", "secondary_vertical_rear"), (120.0, 340.0))
    assert f.max_n == 340.0 and f.rms_n == (120.0, 340.0)
    assert ActuatorForces((), ()).max_n == 0.0
    for use in (len, iter, lambda x: x[0]):
        with pytest.raises(TypeError):
            use(f)
