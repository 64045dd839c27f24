"""Active plants on a vehicle with an inerter between bogie and body (the wheel-velocity input form).

The issue's network ``parallel(spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))``
in the secondary vertical suspension makes the body accelerations improper
from the wheel displacements (a ``u_dot`` term); the plants then take the
wheel velocities. Independent references, written here:

- the per-frequency dynamic-stiffness solve ``D(s) q = F(s) u``, ``D(s) = s^2 M
  + sum_e Z_e(s) g_e g_e^T`` with ``Z = k + c s + b s^2`` in closed form, no
  states (as tests/vehicle/test_networks.py), for the open-loop plant from the
  wheel velocities and from the actuator forces;
- the passive vehicle's ride RMS (``ride_metric`` on the model itself, as
  ``railride ride`` computes it) for the zero-gain closed loop;
- python-control's feedback interconnection of the plant's velocity-input
  form with the augmented gain, for the LQR closed loop;
- the exact lagged-covariance (Lyapunov + matrix exponentials) engine
  against the frequency integral for the closed-loop RMS.
"""

import numpy as np
import pytest

import control

from railride.active.evaluation import evaluate_controller
from railride.active.lqg import lqg_design
from railride.active.lqr import lqr_design, lqr_track_design
from railride.active.plants import actuated_plant
from railride.active.problem import evaluation_outputs, passive_design, physical_state_shift
from railride.active.skyhook import skyhook_design
from railride.analysis.random_response import TrackResponse, ride_metric
from railride.vehicle.car_body import CarBody
from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters
from railride.vehicle.suspension import elements

EXPR = "parallel(spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))"
B_IN = 2000.0                                   # kg, the inerter of EXPR
TRACK, SPEED = "erri-low", 120.0
F_GRID = np.array([0.1, 0.5, 0.9, 1.7, 3.0, 6.0, 12.0, 25.0, 50.0, 200.0])
RHO = 1e-3                                      # a moderate force weight; no tuning in these tests


@pytest.fixture(scope="module")
def params():
    return VehicleParameters(networks={"secondary_vertical": EXPR})


@pytest.fixture(scope="module")
def plant(params):
    return actuated_plant(HalfVehicle(params), "secondary-vertical")


@pytest.fixture(scope="module")
def track_filter():
    from railride.track.spectra import track_spectrum

    return track_spectrum(TRACK).shaping_filter(SPEED)[0, 0]


def _law(e, p):
    """Z_e(s) of each element, closed form: the inerter network on the secondary vertical ones."""
    if (e.stage, e.direction) == ("secondary", "z"):
        return lambda s: p.k_2z + p.c_2z * s + B_IN * s ** 2
    k, c = {("primary", "z"): (p.k_1z, p.c_1z), ("secondary", "x"): (p.k_2x, p.c_2x),
            ("primary", "x"): (p.k_1x, p.c_1x)}[(e.stage, e.direction)]
    return lambda s: k + c * s


def _solve(p, s, rhs=None):
    """q per unit z_w1..z_w4 (rhs None, shape (9, 4)) or per generalized force ``rhs``, no states."""
    M = np.diag([p.m_c, p.m_c, p.I_c, p.m_b, p.m_b, p.I_b, p.m_b, p.m_b, p.I_b]).astype(complex)
    D = s ** 2 * M
    F = np.zeros((9, 8), complex)
    for e in elements(p):
        z = _law(e, p)(s)
        D = D + z * np.outer(e.a, e.a)
        F = F - z * np.outer(e.a, e.b)
    return np.linalg.solve(D, F[:, :4] if rhs is None else rhs)


def _resp(A, B, C, D, f):
    s = 2j * np.pi * f
    return C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D


def test_plant_takes_the_wheel_velocities_only_when_needed(plant):
    """The parallel inerter gives a wheel-velocity feedthrough; a sprung inerter and no network do not."""
    assert plant.velocity_inputs == ("z_w1_dot", "z_w2_dot", "z_w3_dot", "z_w4_dot")
    E = plant.velocity_matrix(["theta_c_ddot", "z_front_ddot", "deflection_z2_front", "z_c_dot"])
    assert np.all(E[:2].any(axis=1)) and not E[2:].any()        # accelerations only, not strokes or velocities
    assert "z_b1_ddot" in plant.outputs                         # proper from the wheel velocities
    sprung = "parallel(spring(k_2z), damper(c_2z), series(spring(1.0e6), inerter(500.0)))"
    for p in (VehicleParameters(), VehicleParameters(networks={"secondary_vertical": sprung})):
        pl = actuated_plant(HalfVehicle(p), "secondary-vertical")
        assert pl.E_w is None and pl.velocity_inputs == ()
        assert "z_b1_ddot" not in pl.outputs


def test_velocity_plant_matches_dynamic_stiffness_solve(plant, params):
    """Wheel velocity -> outputs times j w (per unit wheel displacement), and force -> outputs.

    Outputs: front floor and body pitch accelerations (improper from the
    displacement), the bogie 1 acceleration, the front secondary stroke.
    Tolerance 1e-8 of the largest value per output: the reference is one 9x9
    complex solve per frequency (error ~1e-13); the 18-state realization's
    conditioning costs a few digits.
    """
    p = params
    outs = ["z_front_ddot", "theta_c_ddot", "z_b1_ddot", "deflection_z2_front"]
    sys = plant.statespace(outs, input_form="velocity")
    assert list(sys.input_labels) == [f"z_w{i}_dot" for i in range(1, 5)] + ["F_z2_front", "F_z2_rear"]
    A, B, C, D = (np.asarray(x) for x in (sys.A, sys.B, sys.C, sys.D))
    a = {e.name: e.a for e in elements(p)}

    def rows(s, q):
        return np.array([s ** 2 * (q[0] + p.l_c * q[2]), s ** 2 * q[2], s ** 2 * q[3], a["z2_front"] @ q])

    got = np.array([_resp(A, B, C, D, f) for f in F_GRID])                     # (n_f, 4, 6)
    ref_w = np.array([rows(2j * np.pi * f, _solve(p, 2j * np.pi * f)) for f in F_GRID])
    ref_u = np.array([rows(2j * np.pi * f, _solve(p, 2j * np.pi * f, -np.column_stack([a["z2_front"], a["z2_rear"]])))
                      for f in F_GRID])
    got_w = got[:, :, :4] * (2j * np.pi * F_GRID)[:, None, None]      # velocity = j w displacement
    for i, o in enumerate(outs):
        for g, r in ((got_w, ref_w), (got[:, :, 4:], ref_u)):
            scale = np.abs(r[:, i]).max()
            np.testing.assert_allclose(g[:, i], r[:, i], rtol=0, atol=1e-8 * scale, err_msg=o)
    # the improper growth is really there: |theta_c_ddot / z_w1| ~ f at high frequency (the plant's E_w)
    hi = [abs(rows(2j * np.pi * f, _solve(p, 2j * np.pi * f))[1, 0]) for f in (1e3, 1e4)]
    assert hi[1] / hi[0] == pytest.approx(10.0, rel=1e-2)
    assert abs(plant.velocity_matrix("theta_c_ddot")[0, 0]) == pytest.approx(hi[1] / (2e4 * np.pi), rel=1e-3)
    with pytest.raises(Exception, match="improper"):
        plant.statespace(["theta_c_ddot"], input_form="displacement")


@pytest.mark.parametrize("flexible", [False, True])
def test_zero_gain_reproduces_the_passive_ride(params, flexible):
    """Passive closed loop (zero force) of the velocity plant against ``railride ride``'s computation.

    ``ride_metric`` on the passive model itself (its own velocity-form
    branches) and the plant's closed loop share only the integration rule;
    relative tolerance 1e-8 (both integrate the same PSD on grids built from
    the same poles; observed ~1e-14).
    """
    p = params.replace(car_body=CarBody([9.0], 0.02)) if flexible else params
    model = HalfVehicle(p)
    plant = actuated_plant(model, "secondary-vertical")
    assert plant.E_w is not None
    ev = evaluate_controller(passive_design(plant), TRACK, SPEED)
    for o in ("z_front_ddot", "z_centre_ddot", "z_rear_ddot"):
        ref = ride_metric(model, o, TRACK, SPEED, weighting="sperling-vertical").rms
        assert ev.sperling_rms[o] == pytest.approx(ref, rel=1e-8)
    for o in ("theta_c_ddot", "z_centre_ddot"):
        assert ev.rms[o] == pytest.approx(ride_metric(model, o, TRACK, SPEED).rms, rel=1e-8)
    for e, v in ev.deflection_rms_m.items():
        assert v == pytest.approx(ride_metric(model, f"deflection_{e}", TRACK, SPEED).rms, rel=1e-8)


def test_lqr_closed_loop_matches_the_interconnection(plant):
    """The LQR's closed loop (displacement + velocity inputs) against python-control's feedback.

    Built here: the plant's velocity-input form (wheel displacements as
    integrator states) closed by ``F = -K (x + S w)`` = ``-[K, K S] [x; w]``;
    its response from the wheel velocity times j w must equal the design's
    ``H_w + j w H_wdot``. Tolerance 1e-8 of the largest value.
    """
    d = lqr_design(plant, rho=RHO)                      # body-acceleration cost: no filter states
    K = d.gain
    S = physical_state_shift(plant)
    outs = ["z_front_ddot", "theta_c_ddot", "deflection_z2_front", "actuator_force_z2_front"]
    aug = plant.statespace(outs, input_form="velocity")
    nw, m = 4, len(plant.actuators)
    Kaug = np.hstack([K, K @ S])
    A, B, C, D = (np.asarray(x) for x in (aug.A, aug.B, aug.C, aug.D))
    Bw, Bu, Dw, Du = B[:, :nw], B[:, nw:], D[:, :nw], D[:, nw:]
    ref_sys = control.ss(A - Bu @ Kaug, Bw, C - Du @ Kaug, Dw)
    cl = d.closed_loop
    assert list(cl.input_labels) == list(plant.track_inputs) + list(plant.velocity_inputs)
    idx = [list(cl.output_labels).index(o) for o in outs]
    Ac, Bc, Cc, Dc = (np.asarray(x) for x in (cl.A, cl.B, cl.C, cl.D))
    for f in (0.5, 1.3, 6.0, 30.0):
        jw = 2j * np.pi * f
        H = _resp(Ac, Bc, Cc[idx], Dc[idx], f)
        got = H[:, :nw] + jw * H[:, nw:]
        ref = _resp(*(np.asarray(x) for x in (ref_sys.A, ref_sys.B, ref_sys.C, ref_sys.D)), f) * jw
        for i in range(len(outs)):
            np.testing.assert_allclose(got[i], ref[i], rtol=0, atol=1e-8 * np.abs(ref[i]).max())
    assert m == 2 and d.max_real_pole < 0


@pytest.mark.parametrize("controller", ["lqr-sperling", "skyhook", pytest.param("lqg", marks=pytest.mark.slow),
                                        "lqr-track"])
def test_closed_loop_rms_frequency_and_covariance_agree(plant, track_filter, controller):
    """Closed-loop RMS by the frequency integral and by the exact lagged-covariance engine.

    The covariance engine stacks the shaping filter with each wheel's
    undelayed branch (the velocity input from the filter's velocity state),
    solves one Lyapunov equation and forms the delayed terms with matrix
    exponentials; the frequency engine integrates ``|W (H_w + j w H_wdot)|^2 S``.
    Relative tolerance 1e-4: the frequency rule's documented accuracy
    (power-law pieces, analytic tail); observed ~1e-6.
    """
    if controller == "lqr-sperling":
        d = lqr_design(plant, rho=RHO, cost="sperling-weighted")
        assert d.problem.B_wd is not None and np.any(d.problem.B_wd)   # the filters see the feedthrough
    elif controller == "skyhook":
        d = skyhook_design(plant, 2.0e5)
    elif controller == "lqg":
        d = lqg_design(plant, track_filter, rho=RHO)
    else:
        d = lqr_track_design(plant, track_filter, rho=RHO)
    assert d.max_real_pole < 0
    tr = TrackResponse(d.closed_loop, TRACK, SPEED, plant.model.params)
    for o, wt in (("z_front_ddot", "sperling-vertical"), ("theta_c_ddot", None),
                  ("actuator_force_z2_front", None), ("deflection_z2_rear", None)):
        assert tr(o, wt, method="frequency") == pytest.approx(tr(o, wt, method="covariance"), rel=1e-4), o
    assert set(evaluation_outputs(plant)) <= set(d.closed_loop.output_labels)


def test_active_beats_passive_with_the_inerter(plant):
    """The LQR lowers the front-floor Sperling RMS of the inerter vehicle (a sanity check, not a value)."""
    ev = evaluate_controller(lqr_design(plant, rho=RHO), TRACK, SPEED)
    ev0 = evaluate_controller(passive_design(plant), TRACK, SPEED)
    assert ev.sperling_rms["z_front_ddot"] < ev0.sperling_rms["z_front_ddot"]
    assert max(ev.actuator_force_rms_n) > 0


def test_skyhook_feeds_back_the_true_body_velocity(plant):
    """With the inerter the body velocity states carry the wheel displacement (``v = q' - M^-1 C_u w``).

    The skyhook force must still be -c_sky times the absolute velocity of the
    body above the pivot: the closed-loop force over that velocity, from the
    closed loop's own outputs, is -c_sky at every frequency (relative 1e-9).
    """
    c = 2.0e5
    d = skyhook_design(plant, c)
    cl = d.closed_loop
    labels = list(cl.output_labels)
    # z_c_dot + l_c theta_c_dot is the pivot above bogie 1 (front)
    l_c = plant.model.params.l_c
    Ac, Bc, Cc, Dc = (np.asarray(x) for x in (cl.A, cl.B, cl.C, cl.D))
    for f in (0.4, 1.2, 5.0):
        H = _resp(Ac, Bc, Cc, Dc, f)
        H = H[:, :4] + 2j * np.pi * f * H[:, 4:]
        v = H[labels.index("z_c_dot")] + l_c * H[labels.index("theta_c_dot")]
        F = H[labels.index("actuator_force_z2_front")]
        np.testing.assert_allclose(F, -c * v, rtol=1e-9, atol=1e-9 * np.abs(c * v).max())
    S = physical_state_shift(plant)
    assert np.any(S[:, 0]) and np.any(plant.output_matrices(["z_c_dot"])[1])   # the shift is really needed


def _closed_by_hand(plant, meas, Ak, Bk, Ck, Dk, outs, x_rows=False):
    """Velocity-input plant (integrator states) closed by a controller ``F = Ck xk + Dk y_m``, built here.

    ``y_m``: the plant's augmented states (``x_rows``, then ``[x; w]``) followed
    by the outputs ``meas``; ``xk' = Ak xk + Bk y_m``. The algebraic loop
    through ``D_u`` is solved explicitly. Returns ``(A, B, C, D)`` from the
    wheel velocities to ``outs``.
    """
    nw = len(plant.track_inputs)
    P = plant.statespace(list(outs) + list(meas), input_form="velocity")
    A, B, C, D = (np.asarray(x) for x in (P.A, P.B, P.C, P.D))
    n, no = A.shape[0], len(outs)
    Bv, Bu = B[:, :nw], B[:, nw:]
    Cm, Dmv, Dmu = C[no:], D[no:, :nw], D[no:, nw:]
    if x_rows:
        Cm = np.vstack([np.eye(n), Cm])
        Dmv = np.vstack([np.zeros((n, nw)), Dmv])
        Dmu = np.vstack([np.zeros((n, Bu.shape[1])), Dmu])
    # F = Ck xk + Dk (Cm x + Dmv v + Dmu F)  ->  F = G (Ck xk + Dk Cm x + Dk Dmv v)
    G = np.linalg.inv(np.eye(Bu.shape[1]) - Dk @ Dmu)
    Fx, Fk, Fv = G @ Dk @ Cm, G @ Ck, G @ Dk @ Dmv
    ym_x, ym_k, ym_v = Cm + Dmu @ Fx, Dmu @ Fk, Dmv + Dmu @ Fv
    Acl = np.block([[A + Bu @ Fx, Bu @ Fk], [Bk @ ym_x, Ak + Bk @ ym_k]])
    Bcl = np.vstack([Bv + Bu @ Fv, Bk @ ym_v])
    Ccl = np.hstack([C[:no] + D[:no, nw:] @ Fx, D[:no, nw:] @ Fk])
    Dcl = D[:no, :nw] + D[:no, nw:] @ Fv
    return Acl, Bcl, Ccl, Dcl


def _assert_closed_loop(d, ref, outs, freqs=(0.5, 1.3, 6.0, 30.0)):
    """The design's closed loop, ``H_w + j w H_wdot``, against ``ref`` (velocity inputs) times j w."""
    cl = d.closed_loop
    idx = [list(cl.output_labels).index(o) for o in outs]
    Ac, Bc, Cc, Dc = (np.asarray(x) for x in (cl.A, cl.B, cl.C, cl.D))
    for f in freqs:
        jw = 2j * np.pi * f
        H = _resp(Ac, Bc, Cc[idx], Dc[idx], f)
        got = H[:, :4] + jw * H[:, 4:]
        want = _resp(*ref, f) * jw
        for i, o in enumerate(outs):
            np.testing.assert_allclose(got[i], want[i], rtol=0, atol=1e-8 * np.abs(want[i]).max(), err_msg=o)


OUTS = ["z_front_ddot", "theta_c_ddot", "deflection_z2_front", "actuator_force_z2_rear"]


def test_filtered_lqr_closed_loop_matches_the_interconnection(plant):
    """Sperling-weighted LQR: the weighting filters driven by the plant's outputs (wheel-velocity
    feedthrough included) and ``F = -K_p (x + S w) - K_f x_f``, interconnected here. Tolerance 1e-8."""
    d = lqr_design(plant, rho=RHO, cost="sperling-weighted")
    prob, K = d.problem, d.gain
    n = plant.nstates
    Kp, Kf = K[:, :n], K[:, n:]
    Af, Bf, Cf, Df = prob.filter_blocks()
    perf = list(prob.performance)
    S = physical_state_shift(plant)
    nx = n + 4
    Bk = np.hstack([np.zeros((Af.shape[0], nx)), Bf])
    Dk = np.hstack([-np.hstack([Kp, Kp @ S]), np.zeros((K.shape[0], len(perf)))])
    ref = _closed_by_hand(plant, perf, Af, Bk, -Kf, Dk, OUTS, x_rows=True)
    _assert_closed_loop(d, ref, OUTS)


def test_lqg_closed_loop_matches_the_interconnection(plant, track_filter):
    """LQG: the Kalman estimator (its own model, gain L and regulator K_e from ``info``) driven by the
    measured outputs of the velocity-input plant, interconnected here. Tolerance 1e-8."""
    d = lqg_design(plant, track_filter, rho=RHO)
    est, L, Ke = d.info["estimator"], d.info["kalman_gain"], d.gain
    # xe' = Ae xe + Be F + L (y - Ce xe - De F), F = -Ke xe
    Ak = est["A"] - L @ est["C"] - (est["B"] - L @ est["D"]) @ Ke
    ref = _closed_by_hand(plant, d.info["measurements"], Ak, L, -Ke, np.zeros((Ke.shape[0], L.shape[1])), OUTS)
    _assert_closed_loop(d, ref, OUTS)


def test_vanishing_inerter_recovers_the_plain_vehicle():
    """A 1e-6 kg parallel inerter: the velocity-form plant (its own realization, E_w, the closed loop's
    velocity inputs) against the plain vehicle's displacement-form plant, same rho.

    The inerter changes the dynamics by ~b / m_b = 3e-10 relative; the
    Sperling-weighted floor RMS and the force RMS of the LQR closed loops
    must agree to 1e-6 (a few digits above that, for the Riccati solves).
    """
    tiny = VehicleParameters(networks={"secondary_vertical": "parallel(spring(k_2z), damper(c_2z), inerter(1.0e-6))"})
    fast = actuated_plant(HalfVehicle(tiny), "secondary-vertical")
    plain = actuated_plant(HalfVehicle(VehicleParameters()), "secondary-vertical")
    assert fast.E_w is not None and plain.E_w is None
    for cost in ("body-acceleration", "sperling-weighted"):
        a = evaluate_controller(lqr_design(fast, rho=RHO, cost=cost), TRACK, SPEED)
        b = evaluate_controller(lqr_design(plain, rho=RHO, cost=cost), TRACK, SPEED)
        for o in ("z_front_ddot", "z_centre_ddot", "z_rear_ddot"):
            assert a.sperling_rms[o] == pytest.approx(b.sperling_rms[o], rel=1e-6), (cost, o)
        assert a.actuator_force_rms_n == pytest.approx(b.actuator_force_rms_n, rel=1e-6), cost
