"""The design problem of an actuated plant: performance outputs, weighting-filter
states, force scaling, and the controller-design result.
"""

from __future__ import annotations
import math
from dataclasses import dataclass, field
import control
import numpy as np
import scipy.linalg
from .._errors import ControllerError
from .._validate import describe, instance_of, real_array, real_number
from .._lti import tf_realization
from .plants import ActuatedPlant

__all__ = ['FORCE_SCALE_N', 'DEFLECTION_SCALE_M', 'DesignProblem', 'ControllerDesign', 'default_performance', 'design_problem', 'passive_design', 'evaluation_outputs', 'COSTS', 'DEFAULT_COST', 'cost_performance', 'FEEDBACK_STATES', 'physical_state_shift']


#: Reference actuator force of the cost, ``F_ref``. [N]
FORCE_SCALE_N = 1000.0

#: Reference suspension deflection of the cost, ``d_ref``. [m]
DEFLECTION_SCALE_M = 0.01



# --------------------------------------------------------------- utilities
def _as_matrix(name, value, shape=None):
    arr = np.atleast_2d(real_array(name, value, error=ControllerError, finite=False, nonempty=False))
    if arr.ndim != 2 or arr.size == 0:
        raise ControllerError(f"{name}: expected a non-empty real matrix, got shape {arr.shape}")
    if shape is not None and arr.shape != shape:
        raise ControllerError(f"{name}: expected shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ControllerError(f"{name}: expected finite entries, got {describe(arr)}")
    return arr



def _check_psd(name, M, definite=False):
    """Raise ControllerError unless M is symmetric positive (semi-)definite."""
    scale = max(np.abs(M).max(initial=0.0), 1e-300)
    if np.abs(M - M.T).max(initial=0.0) > 1e-10 * scale:
        raise ControllerError(f"{name}: expected a symmetric matrix, got asymmetry "
                              f"{np.abs(M - M.T).max():.3g}")
    ev = np.linalg.eigvalsh((M + M.T) / 2)
    if definite and not ev.min() > 1e-12 * scale:
        raise ControllerError(f"{name}: expected a positive definite matrix, got smallest "
                              f"eigenvalue {ev.min():.3g}")
    if not definite and ev.min() < -1e-10 * scale:
        raise ControllerError(f"{name}: expected a positive semidefinite matrix, got smallest "
                              f"eigenvalue {ev.min():.3g}")



# ---------------------------------------------------------------- problem
def default_performance(plant: ActuatedPlant) -> dict[str, float]:
    """Default performance outputs and weights of a layout.

    Vertical actuators: the floor accelerations at front, centre and rear
    (weight 1 each). Longitudinal actuators act on pitch only: ``theta_c_ddot``
    with weight ``l_c^2`` (the pitch part of the floor acceleration above a
    bogie pivot).

    Parameters
    ----------
    plant : ActuatedPlant
        The plant; its layout decides.

    Returns
    -------
    dict
        Output name -> weight. [1/(unit)^2]
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    if plant.layout == "secondary-vertical":
        return {"z_front_ddot": 1.0, "z_centre_ddot": 1.0, "z_rear_ddot": 1.0}
    return {"theta_c_ddot": plant.model.params.l_c ** 2}



#: Named LQR costs: name -> (description, weighting of the performance outputs).
#:
#: ``"body-acceleration"`` (the default)
#:     Unweighted body accelerations: ``z_c_ddot`` (weight 1) and
#:     ``l_c * theta_c_ddot`` (weight ``l_c^2`` on ``theta_c_ddot``) for
#:     vertical actuators; ``l_c * theta_c_ddot`` alone for longitudinal ones.
#:     No weighting-filter states. With a flexible car body the heave term
#:     is the centre floor ``z_centre_ddot`` (``z_c_ddot`` plus the bending
#:     modes at the centre; the same row as ``z_c_ddot`` for a rigid body),
#:     and ``theta_c_ddot`` stays the rigid pitch (the mass-weighted mean
#:     rotation), so modes with a node at the centre (the antisymmetric
#:     ones) are not penalised by this cost.
#: ``"sperling-weighted"``
#:     :func:`default_performance` through Sperling's vertical weighting
#:     (floor accelerations at front, centre and rear for vertical
#:     actuators; ``l_c * theta_c_ddot`` for longitudinal ones), with the
#:     filter states in the design state.
COSTS = {
    "body-acceleration": ("unweighted body accelerations z_c_ddot and l_c*theta_c_ddot "
                          "(l_c*theta_c_ddot only for longitudinal actuators; with a flexible car body "
                          "the centre floor z_centre_ddot, bending included, instead of z_c_ddot)", None),
    "sperling-weighted": ("floor accelerations (l_c*theta_c_ddot for longitudinal actuators) through "
                          "Sperling's vertical weighting", "sperling-vertical"),
}

#: Cost used when none is named.
DEFAULT_COST = "body-acceleration"

#: What a static state-feedback gain acts on: ``"physical"`` (displacements and
#: velocities of the nine DOFs, and the weighting-filter states) or
#: ``"realization"`` (the displacement-input realization's own states, whose
#: bogie "velocities" ``v = q_dot - M^-1 C_u z_w`` contain the wheel
#: displacements; kept to reproduce earlier results).
FEEDBACK_STATES = ("physical", "realization")


def cost_performance(plant: ActuatedPlant, cost: str = DEFAULT_COST) -> tuple[dict, object]:
    """Performance outputs, weights and weighting of a named cost.

    Parameters
    ----------
    plant : ActuatedPlant
    cost : str
        A key of :data:`COSTS`.

    Returns
    -------
    performance : dict
        Output -> weight. [1/(m/s^2)^2 or 1/(rad/s^2)^2]
    weighting : str or None
        Frequency weighting of the performance outputs.

    Raises
    ------
    ControllerError
        For an unknown cost.
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    if cost not in COSTS:
        raise ControllerError(f"cost: expected one of {', '.join(COSTS)}, got {cost!r}")
    if cost == "sperling-weighted":
        return default_performance(plant), COSTS[cost][1]
    l_c = plant.model.params.l_c
    if plant.layout == "secondary-vertical":
        heave = "z_c_ddot" if plant.model.params.car_body is None else "z_centre_ddot"
        return {heave: 1.0, "theta_c_ddot": l_c ** 2}, None
    return {"theta_c_ddot": l_c ** 2}, None


def physical_state_shift(plant: ActuatedPlant) -> np.ndarray:
    """``S`` with ``x_physical = x + S z_w`` in the plant's state coordinates.

    The plant is the displacement-input realization: its velocity states are
    ``v = q_dot - M^-1 C_u z_w``, equal to the velocity for the body DOFs but
    not for the bogies (the primary dampers). A gain on the physical state
    (measured displacements and velocities, no track information) is
    ``F = -K (x + S z_w)``. ``S`` comes from the plant's own displacement and
    velocity outputs (``y = C x + D_w z_w``): ``S = C^+ D_w``, exact because
    those 2 (9 + N) rows (every DOF, bending modes included) have full
    column rank.

    Parameters
    ----------
    plant : ActuatedPlant

    Returns
    -------
    numpy.ndarray
        ``S``, shape ``(plant.nstates, 4)``. [1/s for velocity states, 0 for
        displacements]
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    dofs = plant.model.dofs
    Cs, Dws, _ = plant.output_matrices(list(dofs) + [f"{d}_dot" for d in dofs])
    return np.linalg.lstsq(Cs, Dws, rcond=None)[0]


def _weighting_ss(weighting):
    if weighting is None:
        return None
    if isinstance(weighting, str):
        from ..comfort.filters import weighting as _weighting

        # The controllable canonical form of the whole polynomial (the form
        # python-control gives a TransferFunction), not the sections in series
        # the random-response engines use: the design's gain is expressed in
        # these filter states, and the LMI solver's agreement with the Riccati
        # gain (1e-4) holds in this scaling (7.5e-4 in the sections' one).
        W = _weighting(weighting)
        sys = control.ss(*tf_realization(W.num[0][0], W.den[0][0], f"weighting {weighting!r}",
                                         ControllerError))
    elif isinstance(weighting, control.LTI):
        sys = control.ss(weighting)
    else:
        raise ControllerError(f"weighting: expected a weighting name, a python-control system or "
                              f"None, got {weighting!r}")
    if sys.ninputs != 1 or sys.noutputs != 1:
        raise ControllerError(f"weighting: expected a SISO filter, got {sys.ninputs} inputs and "
                              f"{sys.noutputs} outputs")
    if sys.nstates and np.max(np.linalg.eigvals(sys.A).real) >= 0:
        raise ControllerError("weighting: expected a stable filter (all poles in Re(s) < 0)")
    return sys



@dataclass
class DesignProblem:
    """The state-feedback design problem ``x' = A x + B_w w + B F``, ``z = C_z x + D_zu F``.

    Attributes
    ----------
    plant : ActuatedPlant
        The plant the problem is built on.
    A, B, B_w : numpy.ndarray
        Design state matrix (plant then weighting-filter states), actuator
        input matrix [per N] and track input matrix [per m].
    C_z, D_zu : numpy.ndarray
        Cost output; ``z^T z`` is the integrand of the cost.
    performance : dict
        Performance outputs and their weights.
    weighting : object
        The weighting (name, system or None).
    rho, deflection_weight : float
        Weights on the forces and on the actuated deflections. [-]
    filter : control.StateSpace or None
        One SISO weighting filter (copied per performance output).
    B_wd : numpy.ndarray or None
        Wheel-velocity input matrix of the design state, ``x' = ... + B_wd
        w_dot`` [per m/s]: the weighting filters driven by outputs with a
        wheel-velocity feedthrough (a plant with ``E_w``); None when the
        plant is in the displacement form.
    """

    plant: ActuatedPlant
    A: np.ndarray
    B: np.ndarray
    B_w: np.ndarray
    C_z: np.ndarray
    D_zu: np.ndarray
    performance: dict
    weighting: object
    rho: float
    deflection_weight: float
    filter: object = None
    B_wd: np.ndarray | None = None

    @property
    def n_filter_states(self) -> int:
        return self.A.shape[0] - self.plant.nstates

    @property
    def weights(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Q, R, N)`` of the cost."""
        return self.C_z.T @ self.C_z, self.D_zu.T @ self.D_zu, self.C_z.T @ self.D_zu

    def filter_blocks(self):
        """``(A_f, B_f, C_f, D_f)`` of the block-diagonal weighting filter."""
        return _filter_blocks(self.filter, len(self.performance))



def _filter_blocks(filt, k):
    """One SISO weighting filter per performance output, block-diagonal."""
    if filt is None:
        return (np.zeros((0, 0)), np.zeros((0, k)), np.zeros((k, 0)), np.eye(k))
    blk = scipy.linalg.block_diag
    return (blk(*[filt.A] * k), blk(*[filt.B] * k), blk(*[filt.C] * k), blk(*[filt.D] * k))



def design_problem(plant: ActuatedPlant, performance=None, weighting="sperling-vertical",
                   rho: float = 1.0, deflection_weight: float = 0.0) -> DesignProblem:
    """Build the frequency-shaped design problem on a plant.

    Parameters
    ----------
    plant : ActuatedPlant
        The actuated plant.
    performance : dict of str to float, optional
        Performance outputs and their weights ``w_i >= 0`` [1/(unit)^2];
        default :func:`default_performance`.
    weighting : str, control system or None
        Frequency weighting of the performance outputs (a name of
        :func:`railride.comfort.filters.weighting`, a SISO system, or None).
    rho : float
        Weight on ``(F / F_ref)^2``, > 0. [-]
    deflection_weight : float
        Weight ``q_d >= 0`` on ``(d / d_ref)^2`` of the actuated elements. [-]

    Returns
    -------
    DesignProblem

    Raises
    ------
    ControllerError
        For a negative or non-finite weight, ``rho <= 0`` or an unknown output.
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    if not isinstance(plant, ActuatedPlant):
        raise ControllerError(f"plant: expected an ActuatedPlant, got {type(plant).__name__}")
    if performance is None:
        performance = default_performance(plant)
    if not isinstance(performance, dict) or not performance:
        raise ControllerError(f"performance: expected a non-empty dict output -> weight, got {performance!r}")
    for o, w in performance.items():
        real_number(f"performance weight of {o!r}", w, "(positive semidefinite cost)", ControllerError, minimum=0)
    rho = real_number("rho", rho, "(positive definite force weight)", ControllerError, minimum=0, strict=True)
    deflection_weight = real_number("deflection_weight", deflection_weight, "", ControllerError, minimum=0)
    names = list(performance)
    Cy, Dyw, Dyu = plant.output_matrices(names)
    filt = _weighting_ss(weighting)
    Af, Bf, Cf, Df = _filter_blocks(filt, len(names))
    n, nf, m = plant.nstates, Af.shape[0], plant.B_u.shape[1]
    sw = np.sqrt(np.array([performance[o] for o in names], dtype=float))[:, None]
    Cz = [sw * np.hstack([Df @ Cy, Cf])]
    Dz = [sw * (Df @ Dyu)]
    if deflection_weight > 0:
        Cd, _, Ddu = plant.output_matrices([f"deflection_{e}" for e in plant.actuators])
        g = math.sqrt(deflection_weight) / DEFLECTION_SCALE_M
        Cz.append(g * np.hstack([Cd, np.zeros((m, nf))]))
        Dz.append(g * Ddu)
    Cz.append(np.zeros((m, n + nf)))
    Dz.append(math.sqrt(rho) / FORCE_SCALE_N * np.eye(m))
    B_wd = None
    if plant.E_w is not None:       # the filters see the outputs' wheel-velocity feedthrough
        B_wd = np.vstack([np.zeros((n, len(plant.track_inputs))), Bf @ plant.velocity_matrix(names)])
    return DesignProblem(plant, A=np.block([[plant.A, np.zeros((n, nf))], [Bf @ Cy, Af]]),
                         B=np.vstack([plant.B_u, Bf @ Dyu]), B_w=np.vstack([plant.B_w, Bf @ Dyw]),
                         C_z=np.vstack(Cz), D_zu=np.vstack(Dz), performance=dict(performance),
                         weighting=weighting, rho=float(rho), deflection_weight=float(deflection_weight),
                         filter=filt, B_wd=B_wd)



# ----------------------------------------------------------------- results
def evaluation_outputs(plant: ActuatedPlant) -> list[str]:
    """Outputs of every closed loop: body ride outputs, deflections, forces.

    Parameters
    ----------
    plant : ActuatedPlant
        Gives the deflection and force outputs.

    Returns
    -------
    list of str
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    ride = ["z_front_ddot", "z_centre_ddot", "z_rear_ddot", "z_c_ddot", "theta_c_ddot",
            "z_c_dot", "theta_c_dot"]
    defl = [o for o in plant.outputs if o.startswith("deflection_")]
    return ride + defl + list(plant.force_outputs)



@dataclass(frozen=True)
class ControllerDesign:
    """A controller and its closed loop on an actuated plant.

    Attributes
    ----------
    controller : str
        ``"passive"``, ``"lqr"``, ``"lqr-track"``, ``"h2-lmi"``, ``"lqg"`` or ``"skyhook"``.
    plant : ActuatedPlant
    closed_loop : control.StateSpace
        Inputs ``z_w1..z_w4`` [m]; outputs :func:`evaluation_outputs`.
    gain : numpy.ndarray or None
        State-feedback gain ``F = -K x`` on the design state (plant, then
        weighting-filter states; for LQG on the estimator state; for
        lqr-track on the design state and the track states). [N per state unit]
    problem : DesignProblem or None
    parameter : float or None
        The tuned parameter: ``rho`` (LQR, LQG, H2-LMI) or ``c_sky`` [N s/m].
    info : dict
        Extra numbers (Riccati / LMI objective, Kalman gain, noise levels).
    """

    controller: str
    plant: ActuatedPlant
    closed_loop: control.StateSpace
    gain: np.ndarray | None = None
    problem: DesignProblem | None = None
    parameter: float | None = None
    info: dict = field(default_factory=dict)

    @property
    def poles(self) -> np.ndarray:
        """Closed-loop poles. [rad/s]"""
        return np.linalg.eigvals(np.asarray(self.closed_loop.A)) if self.closed_loop.nstates else np.zeros(0)

    @property
    def max_real_pole(self) -> float:
        """Largest real part of the closed-loop poles (< 0: stable). [1/s]"""
        p = self.poles
        return float(p.real.max()) if p.size else -math.inf

    def to_dict(self) -> dict:
        """JSON-ready summary: controller, layout, parameter, gain, poles and ``info``.

        The plant and the closed loop are state-space objects and are
        described by their layout, sizes and poles, not serialised.
        """
        from .._results import plain

        return plain({"controller": self.controller, "layout": self.plant.layout,
                      "actuators": list(self.plant.actuators), "parameter": self.parameter,
                      "closed_loop_states": int(self.closed_loop.nstates),
                      "gain": None if self.gain is None else np.asarray(self.gain),
                      "poles": self.poles, "max_real_pole": self.max_real_pole,
                      "info": {k: v for k, v in self.info.items() if isinstance(v, (int, float, str, np.ndarray))}})

    def __str__(self) -> str:
        par = "" if self.parameter is None else f", parameter {self.parameter:.4g}"
        stable = "stable" if self.max_real_pole < 0 else "NOT stable"
        return (f"{self.controller} controller on {self.plant.layout} ({', '.join(self.plant.actuators)}){par}: "
                f"{self.closed_loop.nstates}-state closed loop, {stable} (max Re(pole) {self.max_real_pole:.4g} 1/s)")



def _state_feedback_loop(plant: ActuatedPlant, prob: DesignProblem | None, K: np.ndarray, name: str,
                         feedback: str = "physical"):
    """Closed loop of F = -K [x_p; x_f] with the filter driven by the measured outputs.

    ``feedback="physical"``: x_p is the physical state, ``x + S z_w``
    (:func:`physical_state_shift`); ``"realization"``: the realization's state x.
    """
    outs = evaluation_outputs(plant)
    Ce, Dew, Deu = plant.output_matrices(outs)
    if prob is None:
        A, B, Bw = plant.A, plant.B_u, plant.B_w
    else:
        A, B, Bw = prob.A, prob.B, prob.B_w
    nx = A.shape[0]
    Ce = np.hstack([Ce, np.zeros((len(outs), nx - plant.nstates))])
    Acl = A - B @ K
    Ccl = Ce - Deu @ K
    Bcl, Dcl = Bw, Dew
    if feedback == "physical":
        S = np.vstack([physical_state_shift(plant), np.zeros((nx - plant.nstates, len(plant.track_inputs)))])
        Bcl, Dcl = Bw - B @ K @ S, Dew - Deu @ K @ S
    elif feedback != "realization":
        raise ControllerError(f"feedback: expected one of {', '.join(FEEDBACK_STATES)}, got {feedback!r}")
    # the gain acts on x (and on S w): the wheel velocity reaches the loop only through B_wd and E_w
    Bd = None if prob is None else prob.B_wd
    return _closed_loop_system(plant, Acl, Bcl, Ccl, Dcl, f"closed_loop_{name}", outs, Bd,
                              plant.velocity_matrix(outs))


def _closed_loop_system(plant: ActuatedPlant, A, B, C, D, name: str, outputs, B_d=None, D_d=None):
    """A closed loop on ``plant`` as a named system driven by the track.

    ``x' = A x + B w + B_d w_dot``, ``y = C x + D w + D_d w_dot``. For a
    plant in the displacement form (no :attr:`~ActuatedPlant.E_w`) the
    inputs are the wheel displacements ``z_w1..z_w4`` alone (``B_d``,
    ``D_d`` must then be zero or None); for a plant in the wheel-velocity
    form they are ``z_w1..z_w4`` then ``z_w1_dot..z_w4_dot``, which the
    random-track evaluation drives coherently (a velocity input is the
    derivative of the displacement input of the same wheel).

    Parameters
    ----------
    plant : ActuatedPlant
    A, B, C, D : array_like
        The closed loop's matrices on the wheel displacements. [per m]
    name : str
        System name.
    outputs : sequence of str
        Output names.
    B_d, D_d : array_like, optional
        Wheel-velocity input and feedthrough matrices (default zero). [per m/s]

    Returns
    -------
    control.StateSpace
    """
    A, B, C, D = (np.asarray(x, dtype=float) for x in (A, B, C, D))
    k = len(plant.track_inputs)
    B_d = np.zeros((A.shape[0], k)) if B_d is None else np.asarray(B_d, dtype=float)
    D_d = np.zeros((C.shape[0], k)) if D_d is None else np.asarray(D_d, dtype=float)
    if plant.E_w is None:
        if np.any(B_d != 0) or np.any(D_d != 0):
            raise ControllerError("closed loop: a wheel-velocity input on a plant in the displacement form; "
                                  "expected none")
        return control.ss(A, B, C, D, inputs=list(plant.track_inputs), outputs=list(outputs), name=name)
    return control.ss(A, np.hstack([B, B_d]), C, np.hstack([D, D_d]),
                      inputs=list(plant.track_inputs) + list(plant.velocity_inputs), outputs=list(outputs),
                      name=name)



def passive_design(plant: ActuatedPlant) -> ControllerDesign:
    """The passive vehicle (zero actuator force) in the same form.

    Parameters
    ----------
    plant : ActuatedPlant
        The vehicle with its actuators switched off.

    Returns
    -------
    ControllerDesign
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    K = np.zeros((plant.B_u.shape[1], plant.nstates))
    return ControllerDesign("passive", plant, _state_feedback_loop(plant, None, K, "passive"), K)



# ------------------------------------------------------- track model
def _siso_track_filter(track_filter) -> control.StateSpace:
    """The SISO ``w -> z_track`` part of a shaping filter, checked."""
    if not isinstance(track_filter, control.LTI):
        raise ControllerError(f"track_filter: expected a python-control shaping filter, got "
                              f"{type(track_filter).__name__}")
    tf = control.ss(track_filter)
    if tf.noutputs > 1 and "z_track" in tf.output_labels:       # TrackSpectrum.shaping_filter
        tf = tf[list(tf.output_labels).index("z_track"), :]
    if tf.ninputs != 1 or tf.noutputs != 1 or np.any(np.asarray(tf.D)):
        raise ControllerError("track_filter: expected a strictly proper SISO shaping filter "
                              "(or one with a 'z_track' output)")
    if tf.nstates == 0 or np.max(np.linalg.eigvals(tf.A).real) >= 0:
        raise ControllerError("track_filter: expected a stable shaping filter (all poles in Re(s) < 0)")
    return tf



def _with_track_states(prob: DesignProblem, tf: control.StateSpace):
    """Design model with one copy of the track filter per wheel (independent noises).

    Returns ``(A_e, B_e, G_e, C_t)``: ``x_e' = A_e x_e + B_e F + G_e n`` with
    ``x_e = [design state; track states]``, ``n`` four unit white noises and
    ``w = C_t x_t`` the wheel displacements. [m] A problem with a
    wheel-velocity input (``B_wd``) takes the velocity ``w_dot = C_t A_t
    x_t`` from the filter states, which needs a filter of relative degree
    at least two (``C_t B_t = 0``: no white noise in the velocity).
    """
    nd, nw = prob.A.shape[0], len(prob.plant.track_inputs)
    blk = scipy.linalg.block_diag
    At, Bt, Ct = blk(*[tf.A] * nw), blk(*[tf.B] * nw), blk(*[tf.C] * nw)
    nt = At.shape[0]
    Bx = prob.B_w @ Ct
    if prob.B_wd is not None:
        _require_velocity_filter(tf)
        Bx = Bx + prob.B_wd @ Ct @ At
    Ae = np.block([[prob.A, Bx], [np.zeros((nt, nd)), At]])
    Be = np.vstack([prob.B, np.zeros((nt, prob.B.shape[1]))])
    Ge = np.vstack([np.zeros((nd, nw)), Bt])
    return Ae, Be, Ge, Ct


def _require_velocity_filter(tf: control.StateSpace):
    """Raise unless the track filter's velocity ``C A x`` holds no white noise (``C B = 0``)."""
    A, B, C = (np.asarray(m, float) for m in (tf.A, tf.B, tf.C))
    scale = max(np.abs(C @ A).max(), 1e-300) * max(np.abs(B).max(), 1e-300)
    if abs((C @ B).item()) > 1e-12 * scale:
        raise ControllerError("track_filter: a plant with a wheel-velocity input (an inerter between bogie and "
                              "body) needs the track velocity as a filter state; expected a shaping filter of "
                              "relative degree two (as TrackSpectrum.shaping_filter)")
