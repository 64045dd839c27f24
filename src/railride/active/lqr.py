"""State-feedback LQR designs: plain LQR on the actuator columns, and lqr-track
(track shaping states in the design), with their quadratic costs.
"""

from __future__ import annotations
import math
import control
import numpy as np
import scipy.linalg
from .._errors import ControllerError
from .._validate import instance_of, real_number
from .._lti import pbh_marginal_mode
from .plants import ActuatedPlant
from .problem import DEFAULT_COST, FEEDBACK_STATES, ControllerDesign, DesignProblem, cost_performance, _as_matrix, _check_psd, _siso_track_filter, _state_feedback_loop, _with_track_states, _closed_loop_system, design_problem, evaluation_outputs

__all__ = ['lqr_gain', 'lqr_design', 'resolve_cost', 'lqr_track_design', 'TRACK_VELOCITY_BANDWIDTH_HZ', 'INFORMATION', 'lqr_cost']



#: Highest accepted track-velocity measurement bandwidth (far above the ride band; a faster
#: filter pole only stiffens the problem beyond what its solvers resolve). [Hz]
MAX_VELOCITY_BANDWIDTH_HZ = 1.0e4


def _require_pbh(A, M, side, what, mode, expected):
    """Raise ControllerError naming the first marginal mode that fails the PBH test."""
    lam = pbh_marginal_mode(A, M, side)
    if lam is not None:
        raise ControllerError(f"{what}: the mode at s = {lam:.4g} rad/s {mode}; expected every "
                              f"mode with Re(s) >= 0 {expected}")



def lqr_gain(A, B, Q, R, N=None):
    """Checked LQR gain ``K`` (``u = -K x``) and Riccati solution ``P``.

    Minimizes ``integral(x^T Q x + 2 x^T N u + u^T R u)``.

    Parameters
    ----------
    A, B : array_like
        State matrix (n, n) and actuator input matrix (n, m) only.
    Q, R : array_like
        State weight (n, n), positive semidefinite; control weight (m, m),
        positive definite.
    N : array_like, optional
        Cross weight (n, m); ``[[Q, N], [N^T, R]]`` must be positive
        semidefinite.

    Returns
    -------
    K : numpy.ndarray
        Gain, shape (m, n).
    P : numpy.ndarray
        Stabilizing solution of the Riccati equation, shape (n, n).

    Raises
    ------
    ControllerError
        For weights that are not positive (semi-)definite, an unstabilizable
        pair (A, B) or an undetectable pair (A, Q): any closed-right-half-plane
        mode the actuators cannot move, or the cost cannot see.

    Examples
    --------
    >>> K, P = lqr_gain([[1.0]], [[1.0]], [[3.0]], [[1.0]])
    >>> round(float(P[0, 0]), 6)   # (a + sqrt(a^2 + b^2 q / r)) r / b^2
    3.0
    """
    A = _as_matrix("A", A)
    n = A.shape[0]
    if A.shape != (n, n):
        raise ControllerError(f"A: expected a square matrix, got shape {A.shape}")
    B = _as_matrix("B", B)
    if B.shape[0] != n:
        raise ControllerError(f"B: expected {n} rows, got shape {B.shape}")
    m = B.shape[1]
    Q = _as_matrix("Q", Q, (n, n))
    R = _as_matrix("R", R, (m, m))
    N = np.zeros((n, m)) if N is None else _as_matrix("N", N, (n, m))
    _check_psd("Q", Q)
    _check_psd("R", R, definite=True)
    _check_psd("[[Q, N], [N^T, R]]", np.block([[Q, N], [N.T, R]]))
    _require_pbh(A, B, "right", "actuators: the pair (A, B) is not stabilizable",
                 "is not reachable by the actuator forces", "to be controllable")
    Ri = np.linalg.inv(R)
    At = A - B @ Ri @ N.T
    Qt = Q - N @ Ri @ N.T
    Qt = (Qt + Qt.T) / 2
    w, V = np.linalg.eigh(Qt)
    Ch = (V * np.sqrt(np.clip(w, 0.0, None))).T
    _require_pbh(At, Ch, "left", "weights: the pair (A, Q) is not detectable",
                 "has zero cost, so no stabilizing LQR gain exists",
                 "to be seen by the cost (add a deflection weight?)")
    try:
        K, P, _ = control.lqr(A, B, Q, R, N)
    except Exception as exc:  # scipy/slycot raise various types
        # The Schur reordering of the Hamiltonian fails for badly scaled states (a flexible car
        # body's modal coordinates beside bogie displacements: entries over ~10 decades). Solve
        # the same problem in diagonally balanced coordinates x = T x_s (scipy's matrix_balance,
        # powers of 2, so T is exact) and transform back: K = K_s T^-1, P = T^-T P_s T^-1.
        try:
            K, P = _lqr_balanced(A, B, Q, R, N)
        except Exception:
            raise ControllerError(f"weights: the Riccati equation has no stabilizing solution ({exc})") from None
    return np.asarray(K), np.asarray(P)


def _lqr_balanced(A, B, Q, R, N):
    """:func:`control.lqr` in the coordinates that balance ``A`` (a fallback for ill-scaled states)."""
    _, (scale, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    T, Ti = np.diag(scale), np.diag(1.0 / scale)
    Ks, Ps, _ = control.lqr(Ti @ A @ T, Ti @ B, T.T @ Q @ T, R, T.T @ N)
    K, P = np.asarray(Ks) @ Ti, Ti.T @ np.asarray(Ps) @ Ti
    cl = np.linalg.eigvals(A - B @ K)
    if not np.all(cl.real < 0):
        raise ControllerError("the balanced solution does not stabilize")
    return K, (P + P.T) / 2



_UNSET = object()


def resolve_cost(plant: ActuatedPlant, cost=None, performance=None, weighting=_UNSET):
    """The performance outputs and weighting of a named or explicit cost.

    Parameters
    ----------
    plant : ActuatedPlant
    cost : str, optional
        A key of :data:`railride.active.COSTS`; default
        :data:`railride.active.DEFAULT_COST` unless ``performance`` or
        ``weighting`` is given (then the cost is ``"custom"``).
    performance : dict, optional
        Output -> weight, as :func:`design_problem`.
    weighting : str, control system or None, optional
        As :func:`design_problem` (without ``performance``, the default
        outputs of :func:`default_performance` are weighted).

    Returns
    -------
    name : str
        The cost's name, or ``"custom"``.
    performance : dict or None
    weighting : object

    Raises
    ------
    ControllerError
        For an unknown cost, or a named cost together with ``performance``
        or ``weighting``.
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    explicit = performance is not None or weighting is not _UNSET
    if cost is not None and explicit:
        raise ControllerError(f"cost: {cost!r} names the performance outputs and weighting; expected "
                              f"either cost or performance/weighting, not both")
    if explicit:
        return "custom", performance, ("sperling-vertical" if weighting is _UNSET else weighting)
    name = DEFAULT_COST if cost is None else cost
    perf, wt = cost_performance(plant, name)
    return name, perf, wt


def lqr_design(plant: ActuatedPlant, rho: float = 1.0, performance=None,
               weighting=_UNSET, deflection_weight: float = 0.0, cost: str | None = None,
               feedback: str = "physical") -> ControllerDesign:
    """State-feedback LQR on the plant state (plus weighting-filter states, if any).

    Parameters
    ----------
    plant : ActuatedPlant
    rho, deflection_weight : float
        As :func:`design_problem`.
    performance, weighting : optional
        An explicit cost, as :func:`design_problem` (``weighting`` alone
        weights the default outputs of :func:`default_performance`); not
        together with ``cost``.
    cost : str, optional
        Named cost of :data:`railride.active.COSTS`: ``"body-acceleration"``
        (the default: unweighted ``z_c_ddot`` and ``l_c theta_c_ddot``) or
        ``"sperling-weighted"`` (Sperling-weighted floor accelerations).
    feedback : {"physical", "realization"}
        ``"physical"`` (default): the gain acts on the physical displacements
        and velocities (and the filter states), no track information.
        ``"realization"``: on the displacement-input realization's states,
        whose bogie velocity states contain the wheel displacements
        (:func:`physical_state_shift`); this hidden wheel-displacement
        feedforward is how railride evaluated the LQR before, kept to
        reproduce those numbers.

    Returns
    -------
    ControllerDesign
        ``info`` holds ``riccati`` (P) of the design problem, ``cost`` (its
        name or ``"custom"``) and ``feedback``.

    Raises
    ------
    ControllerError
        For bad weights, an unknown cost or feedback, or an unstabilizable /
        undetectable problem.
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    if feedback not in FEEDBACK_STATES:
        raise ControllerError(f"feedback: expected one of {', '.join(FEEDBACK_STATES)}, got {feedback!r}")
    name, performance, weighting = resolve_cost(plant, cost, performance, weighting)
    prob = design_problem(plant, performance, weighting, rho, deflection_weight)
    Q, R, N = prob.weights
    K, P = lqr_gain(prob.A, prob.B, Q, R, N)
    return ControllerDesign("lqr", plant, _state_feedback_loop(plant, prob, K, "lqr", feedback), K, prob,
                            float(rho), {"riccati": P, "cost": name, "feedback": feedback})




# -------------------------------------------------- full-information LQR
#: Bandwidth of the track-velocity measurement of ``lqr-track``: the
#: velocity is the wheel displacement through ``s / (1 + s / (2 pi f_d))``. [Hz]
TRACK_VELOCITY_BANDWIDTH_HZ = 100.0


#: What each controller measures (JSON ``information``).
INFORMATION = {
    "passive": "none",
    "skyhook": "absolute vertical body velocity above each bogie pivot",
    "lqr": "full plant state and the weighting-filter states (no track information)",
    "h2-lmi": "full plant state and the weighting-filter states (no track information)",
    "lqr-track": ("full plant state, the weighting-filter states and the vertical track "
                  "displacement and velocity under each wheel (measurable-preview assumption: "
                  "e.g. axle-box sensors; the velocity through a first-order differentiator of "
                  "bandwidth velocity_bandwidth_hz); without it the track states must be "
                  "estimated, which is the LQG"),
    "lqg": ("floor accelerations above both bogies and the secondary deflections, with sensor "
            "noise; plant, filter and track states estimated by a Kalman filter"),
}



def lqr_track_design(plant: ActuatedPlant, track_filter: control.StateSpace, rho: float = 1.0,
                     performance=None, weighting="sperling-vertical", deflection_weight: float = 0.0,
                     velocity_bandwidth_hz: float = TRACK_VELOCITY_BANDWIDTH_HZ) -> ControllerDesign:
    """Full-information LQR with the track model (controller ``"lqr-track"``).

    The design model is the frequency-shaped problem of
    :func:`design_problem` plus one copy of the track shaping filter per
    wheel, driven by independent unit white noises (the wheel delays are
    not modelled in the design: each wheel's track state is its own). The
    H2-optimal state feedback of this model, from the Riccati equation,
    acts on the plant and weighting-filter states (that part equals the gain
    of :func:`lqr_design`: the track is an exogenous system) and on the
    track states: the track displacement and velocity under each wheel.

    Assumption: those track states are measured (a measurable-preview,
    full-information assumption; without it they must be estimated: that is
    :func:`lqg_design`). The controller as evaluated takes the wheel
    displacement ``z_wi`` and forms its velocity with the proper
    differentiator ``s / (1 + s / (2 pi f_d))`` (bandwidth
    ``velocity_bandwidth_hz``, a sensor bandwidth), one state per wheel; the
    evaluation (:func:`evaluate_controller`) then uses the exact coherent track with
    the exact wheel delays.

    Parameters
    ----------
    plant : ActuatedPlant
    track_filter : control.StateSpace
        Shaping filter from unit white noise to the track displacement [m]
        with two states, strictly proper of relative degree two (as
        :meth:`railride.track.TrackSpectrum.shaping_filter`, whose
        ``z_track`` output is used).
    rho, performance, weighting, deflection_weight
        As :func:`design_problem`.
    velocity_bandwidth_hz : float
        Bandwidth of the track-velocity differentiator, > 0 and at most
        :data:`MAX_VELOCITY_BANDWIDTH_HZ`. [Hz]

    Returns
    -------
    ControllerDesign
        ``gain`` acts on ``[plant; weighting filter; track states]``;
        ``info`` holds ``track_gain`` (N per m and N per m/s, shape
        ``(n_act, 2 * 4)``: displacement then velocity of each wheel),
        ``velocity_bandwidth_hz``, ``information`` (the assumption),
        ``design_model`` (``A, B, G``: ``x' = A x + B F + G n``) and
        ``riccati``.

    Raises
    ------
    ControllerError
        For a bad filter or bandwidth, bad weights, or an unstabilizable /
        undetectable problem.
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    velocity_bandwidth_hz = real_number("velocity_bandwidth_hz", velocity_bandwidth_hz, "Hz", ControllerError,
                                        minimum=0, strict=True, maximum=MAX_VELOCITY_BANDWIDTH_HZ)
    tf = _siso_track_filter(track_filter)
    At1, Bt1, Ct1 = (np.asarray(m, float) for m in (tf.A, tf.B, tf.C))
    scale = max(np.abs(Ct1 @ At1).max(), 1e-300) * max(np.abs(Bt1).max(), 1e-300)
    if tf.nstates != 2 or abs((Ct1 @ Bt1).item()) > 1e-12 * scale:
        raise ControllerError(f"track_filter: expected two states and relative degree two (track "
                              f"state = displacement and velocity), got {tf.nstates} states")
    T = np.vstack([Ct1, Ct1 @ At1])                # [z; z_dot] = T x_track of one wheel
    prob = design_problem(plant, performance, weighting, rho, deflection_weight)
    Ae, Be, Ge, _ = _with_track_states(prob, tf)
    nd, nw = prob.A.shape[0], len(plant.track_inputs)
    Cze = np.hstack([prob.C_z, np.zeros((prob.C_z.shape[0], Ae.shape[0] - nd))])
    Ke, P = lqr_gain(Ae, Be, Cze.T @ Cze, prob.D_zu.T @ prob.D_zu, Cze.T @ prob.D_zu)
    Kx = Ke[:, :nd]
    Ti = np.linalg.inv(T)
    # F = -Kx x_d - sum_i G_i [z_wi; z_wi_dot]; G_i = Kt_i T^-1.
    G = np.hstack([Ke[:, nd + 2 * i: nd + 2 * i + 2] @ Ti for i in range(nw)])
    G_z, G_v = G[:, 0::2], G[:, 1::2]
    # Differentiator per wheel: eta' = wd (z_w - eta), z_w_dot ~ wd (z_w - eta).
    wd = 2.0 * math.pi * velocity_bandwidth_hz
    outs = evaluation_outputs(plant)
    Ce, Dew, Deu = plant.output_matrices(outs)
    Ce = np.hstack([Ce, np.zeros((len(outs), nd - plant.nstates))])
    D_F = -(G_z + wd * G_v)                         # F = -Kx x_d + D_F w + wd G_v eta
    A, B, Bw = prob.A, prob.B, prob.B_w
    Acl = np.block([[A - B @ Kx, wd * B @ G_v], [np.zeros((nw, nd)), -wd * np.eye(nw)]])
    Bcl = np.vstack([Bw + B @ D_F, wd * np.eye(nw)])
    Ccl = np.hstack([Ce - Deu @ Kx, wd * Deu @ G_v])
    Dcl = Dew + Deu @ D_F
    Bd = None if prob.B_wd is None else np.vstack([prob.B_wd, np.zeros((nw, nw))])
    cl = _closed_loop_system(plant, Acl, Bcl, Ccl, Dcl, "closed_loop_lqr_track", outs, Bd,
                            plant.velocity_matrix(outs))
    info = {"track_gain": G, "velocity_bandwidth_hz": float(velocity_bandwidth_hz),
            "information": INFORMATION["lqr-track"], "riccati": P,
            "design_model": {"A": Ae, "B": Be, "G": Ge}}
    return ControllerDesign("lqr-track", plant, cl, Ke, prob, float(rho), info)



# ------------------------------------------------------------ cost checks
def lqr_cost(problem: DesignProblem, gain) -> float:
    """The LQR's own cost of a static state-feedback gain.

    ``trace(P_K)`` with ``(A - B K)^T P_K + P_K (A - B K) + (C_z - D_zu K)^T
    (C_z - D_zu K) = 0``: the cost summed over unit initial conditions in
    every design state (equivalently, the squared H2 norm with unit white
    noise into every state), by a Lyapunov equation. Every stabilizing gain
    has ``P_K >= P`` (the Riccati solution), so no gain has a lower value
    than the LQR gain.

    Parameters
    ----------
    problem : DesignProblem
    gain : array_like
        ``F = -K x`` on the design state (plant then filter states); a gain
        on the plant state only (e.g. skyhook) is extended by zeros.

    Returns
    -------
    float
        The cost, ``inf`` for a gain that does not stabilize. [-]
    """
    instance_of("problem", problem, DesignProblem, "a DesignProblem (design_problem)")
    K = _as_matrix("gain", gain)
    m, nd = problem.B.shape[1], problem.A.shape[0]
    if K.shape == (m, problem.plant.nstates) and nd != K.shape[1]:
        K = np.hstack([K, np.zeros((m, nd - K.shape[1]))])
    if K.shape != (m, nd):
        raise ControllerError(f"gain: expected shape {(m, nd)} (or {(m, problem.plant.nstates)}), "
                              f"got {K.shape}")
    Acl, Cz = problem.A - problem.B @ K, problem.C_z - problem.D_zu @ K
    if np.max(np.linalg.eigvals(Acl).real) >= 0:
        return math.inf
    PK = scipy.linalg.solve_continuous_lyapunov(Acl.T, -Cz.T @ Cz)
    return float(np.trace(PK))
