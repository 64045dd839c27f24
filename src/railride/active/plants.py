"""Actuated half-vehicle plants: the track plus actuator force inputs.

An actuator sits in parallel with a suspension element and acts on the same
deflection ``d = a . q + b . u`` (see :mod:`railride.vehicle.suspension`). Its force
``F`` [N] is counted like the element's own force ``k d + c d_dot``
(positive in extension, i.e. a positive ``F`` pulls the two ends together),
so it enters the equations of motion as the generalized force ``-a F``::

    M q_ddot + C q_dot + K q = K_u u + C_u u_dot - A_F F,   A_F = [a_1 ... a_n]

This is exact and consistent with Lagrange's equations (the virtual work of
``F`` on ``d`` is ``-F a . dq``). The disturbance part is the model's
displacement input form with the vertical wheel inputs ``z_w1..z_w4`` (see
:meth:`railride.vehicle.model.HalfVehicle.statespace`), so bogie accelerations are
not outputs of the plant (they are improper from wheel displacements); body
accelerations, displacements, velocities and deflections are.

Wheel-velocity input form (element networks with an inerter between bogie
and body, e.g. ``parallel(spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))``):
the inerter adds ``b g g^T`` to ``M``, coupling the bogie and body rows, so
``q_ddot = M^-1 (... + C_u u_dot)`` carries the wheel velocity (through the
primary dampers) into the body accelerations. They are then improper from
the wheel displacements and proper from the wheel velocities: the plant is

    x' = A x + B_w w + B_u F,   y = C x + D_w w + E_w w_dot + D_u F

(:attr:`ActuatedPlant.E_w`; the states are the model's descriptor
realization, in which ``w_dot`` enters no state equation), equivalently the
wheel-velocity input form with the wheel displacements as integrator states
(:meth:`ActuatedPlant.statespace` with ``input_form="velocity"``), in which
every output, bogie accelerations included, is proper. The controllers act
on ``x`` (the integrators are not controllable, they are the track), and the
closed loops keep the velocity inputs ``z_w1_dot..z_w4_dot`` beside the
displacements; the random-track evaluation drives both coherently. An
inerter across the wheel terminal of a primary element (the wheel
*acceleration* in the bogie equation) is refused by the vehicle model
itself (:class:`~railride.vehicle.model.HalfVehicle`), so no plant needs a
wheel-acceleration input.

Flexible car body: ``q`` holds the bending coordinates ``bending_1..N`` after
the nine rigid DOFs, and ``a`` the elements' bending columns (``-phi_n(+/-l_c)``
for the secondary vertical elements, ``h_2c phi_n'(+/-l_c)`` for the secondary
longitudinal links): the very vectors the passive model is assembled from, so
an actuator at a pivot drives the bending modes exactly as the suspension
element beside it does. The direct terms of the acceleration outputs come
from the model's own output rows (a floor point includes the bending modes).

Layouts (:data:`ACTUATOR_LAYOUTS`)
    ``secondary-vertical``: a force pair between each bogie and the body at
    its pivot (deflections ``z2_front``, ``z2_rear``).
    ``secondary-longitudinal``: at the longitudinal link points
    (``x2_front``, ``x2_rear``), a pitch moment on the body through ``h_2c``
    and on the bogies through ``h_2b``.
    ``primary-longitudinal``: at the axle boxes (``x1_w1..x1_w4``).

Modes that cannot matter are removed on purpose: with zero longitudinal
weights the longitudinal DOFs become rigid-body modes (zero eigenvalues);
the ones that neither the track nor the actuators can excite are dropped
exactly (see :class:`ActuatedPlant`), so that every controller design and
every evaluation works on the structurally coupled subsystem.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import control
import numpy as np
import scipy.linalg

from .._errors import ControllerError, ModelError
from .._lti import marginal_split, reachable_basis
from .._validate import describe, real_array, text
from .names import ACTUATOR_LAYOUTS
from ..vehicle.model import HalfVehicle, signal_name

__all__ = [
    "ActuatedPlant",
    "actuated_plant",
    "force_input_name",
    "remove_unreachable_marginal_modes",
]


#: Disturbance inputs of every actuated plant: vertical wheel displacements. [m]


def force_input_name(element: str) -> str:
    """Name of the actuator force signal on ``element``, e.g. ``"F_z2_front"``.

    Parameters
    ----------
    element : str
        Suspension element name, e.g. ``"z2_front"``.

    Returns
    -------
    str
    """
    return f"F_{text('element', element, ControllerError, 'an element name')}"


@dataclass
class ActuatedPlant:
    """State-space plant with track and actuator-force inputs.

    ``x' = A x + B_w w + B_u F``, ``y = C x + D_w w + D_u F``, with ``w`` the
    vertical wheel displacements (the model's ``track_inputs``) [m] and ``F`` the
    actuator forces [N] (counted like the element force, see the module
    docstring).

    Attributes
    ----------
    model : HalfVehicle
        The passive vehicle.
    layout : str
        Key of :data:`ACTUATOR_LAYOUTS`.
    actuators : tuple of str
        Suspension elements carrying an actuator.
    A, B_w, B_u : numpy.ndarray
        State matrix and input matrices (track [m], forces [N]).
    outputs : tuple of str
        Names of the rows of :attr:`C`: every model output that is proper
        from the wheel displacements, and ``actuator_force_<element>`` [N].
    C, D_w, D_u : numpy.ndarray
        Output matrices.
    states : tuple of str
        State names (physical ``q`` and ``v_q``, or ``mode_<i>`` after a
        reduction).
    removed_modes : numpy.ndarray
        Eigenvalues of the rigid-body (marginal) modes dropped because
        neither the track nor the actuators can excite them. [rad/s]
    state_basis : numpy.ndarray or None
        ``x_r = state_basis @ x``: the displacement realization's state
        (``q``, ``v_q`` of :meth:`HalfVehicle.statespace`) from the plant's,
        shape (2 (9 + N), nstates); None means the identity. Used to form
        further model outputs (``floor@XI``) on the same states.
    E_w : numpy.ndarray or None
        Wheel-velocity feedthrough of the outputs, ``y = ... + E_w w_dot``,
        rows of :attr:`C` [output unit per m/s]; None (the displacement
        form: every output proper from the wheel displacements) unless the
        model has an inerter between bogie and body (see the module
        docstring).
    """

    model: HalfVehicle
    layout: str
    actuators: tuple
    A: np.ndarray
    B_w: np.ndarray
    B_u: np.ndarray
    outputs: tuple
    C: np.ndarray
    D_w: np.ndarray
    D_u: np.ndarray
    states: tuple
    removed_modes: np.ndarray = field(default_factory=lambda: np.zeros(0))
    state_basis: np.ndarray | None = None
    E_w: np.ndarray | None = None

    @property
    def track_inputs(self) -> tuple[str, ...]:
        """The model's track inputs (the vertical wheel displacements), leading wheel first. [m]"""
        return self.model.track_inputs

    @property
    def force_inputs(self) -> tuple[str, ...]:
        """Names of the actuator force inputs, e.g. ``F_z2_front``. [N]"""
        return tuple(force_input_name(e) for e in self.actuators)

    @property
    def force_outputs(self) -> tuple[str, ...]:
        """Names of the actuator force outputs, ``actuator_force_<element>``. [N]"""
        return tuple(f"actuator_force_{e}" for e in self.actuators)

    @property
    def nstates(self) -> int:
        return self.A.shape[0]

    @property
    def velocity_inputs(self) -> tuple[str, ...]:
        """The wheel-velocity inputs ``z_w1_dot..z_w4_dot`` of a plant in the velocity form, else
        empty. [m/s]"""
        return tuple(f"{u}_dot" for u in self.track_inputs) if self.E_w is not None else ()

    def output_matrices(self, outputs) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Rows ``(C, D_w, D_u)`` of the named outputs.

        Parameters
        ----------
        outputs : str or sequence of str
            Output names (:attr:`outputs`), or any other output of the
            model that is proper from the wheel displacements, such as
            ``floor@XI`` (formed on the plant's states).

        Returns
        -------
        C, D_w, D_u : numpy.ndarray
            [output unit per state, per m, per N]

        Raises
        ------
        ModelError
            For a name that is not an output of the plant.
        """
        return self._rows(outputs)[:3]

    def velocity_matrix(self, outputs) -> np.ndarray:
        """Rows ``E_w`` of the named outputs: their coefficients of the wheel velocities.

        Zero for a plant in the displacement form (:attr:`E_w` None).

        Parameters
        ----------
        outputs : str or sequence of str
            As :meth:`output_matrices`.

        Returns
        -------
        numpy.ndarray
            Shape (len(outputs), 4). [output unit per m/s]
        """
        return self._rows(outputs)[3]

    def _rows(self, outputs):
        """``(C, D_w, D_u, E_w)`` of the named outputs."""
        if isinstance(outputs, str):
            outputs = [outputs]
        outputs = list(outputs)
        extra = [o for o in outputs if o not in self.outputs]
        rows = {}
        if extra:
            rows = dict(zip(extra, zip(*self._extra_rows(extra))))
        nw = self.B_w.shape[1]
        E_all = np.zeros((len(self.outputs), nw)) if self.E_w is None else self.E_w
        C, Dw, Du, E = [], [], [], []
        for o in outputs:
            if o in rows:
                c, dw, du, e = rows[o]
            else:
                i = self.outputs.index(o)
                c, dw, du, e = self.C[i], self.D_w[i], self.D_u[i], E_all[i]
            C.append(c)
            Dw.append(dw)
            Du.append(du)
            E.append(e)
        n, nu = self.nstates, self.B_u.shape[1]
        return (np.array(C).reshape(len(outputs), n), np.array(Dw).reshape(len(outputs), nw),
                np.array(Du).reshape(len(outputs), nu), np.array(E).reshape(len(outputs), nw))

    def _extra_rows(self, names):
        """Rows of model outputs that are not in :attr:`outputs` (e.g. ``floor@3``)."""
        bad = [o for o in names if not (isinstance(o, str) and self.model.has_output(o))]
        velocity = self.E_w is not None
        if not bad:
            try:
                C, Dw, Du, E = _model_output_rows(self.model, self.actuators, names, velocity)
            except ModelError:                     # improper from the wheel displacements
                bad = [o for o in names if not self.model.is_proper(o, list(self.track_inputs))]
                if not bad:  # pragma: no cover - every other model error was checked above
                    raise
        if bad:
            raise ModelError(
                f"output {bad[0]!r}: not an output of the actuated plant (bogie accelerations "
                f"are improper from wheel displacements); expected one of {', '.join(self.outputs)}, "
                f"or floor@XI (XI in m from the body centre, positive towards bogie 1)")
        if self.state_basis is not None:
            C = C @ self.state_basis
        return C, Dw, Du, E

    def statespace(self, outputs=None, input_form: str | None = None) -> control.StateSpace:
        """The plant as a named python-control system.

        Parameters
        ----------
        outputs : sequence of str, optional
            Output names (default all of :attr:`outputs`).
        input_form : {"displacement", "velocity"}, optional
            ``"displacement"``: inputs ``z_w1..z_w4`` [m] then the force
            inputs [N]; refused for outputs with a wheel-velocity
            feedthrough (:attr:`E_w`). ``"velocity"``: inputs
            ``z_w1_dot..z_w4_dot`` [m/s] then the forces, with the wheel
            displacements appended as integrator states (every output
            proper). Default: ``"velocity"`` for a plant with :attr:`E_w`,
            else ``"displacement"``.

        Returns
        -------
        control.StateSpace

        Raises
        ------
        ModelError
            For an unknown form, or an output improper from the wheel
            displacements in the displacement form.
        """
        outputs = list(self.outputs if outputs is None else outputs)
        if input_form is None:
            input_form = "displacement" if self.E_w is None else "velocity"
        C, Dw, Du, E = self._rows(outputs)
        names = dict(states=list(self.states), outputs=[signal_name(o) for o in outputs], name=f"plant_{self.layout}")
        if input_form == "displacement":
            bad = [o for o, row in zip(outputs, E) if np.any(row != 0.0)]
            if bad:
                raise ModelError(f"output {bad[0]!r}: improper from the wheel displacements (a wheel-velocity "
                                 f"feedthrough through an inerter between bogie and body); expected "
                                 f"input_form='velocity'")
            return control.ss(self.A, np.hstack([self.B_w, self.B_u]), C, np.hstack([Dw, Du]),
                              inputs=list(self.track_inputs) + list(self.force_inputs), **names)
        if input_form != "velocity":
            raise ModelError(f"input_form: expected 'displacement' or 'velocity', got {input_form!r}")
        n, k, m = self.nstates, self.B_w.shape[1], self.B_u.shape[1]
        A = np.block([[self.A, self.B_w], [np.zeros((k, n + k))]])
        B = np.block([[np.zeros((n, k)), self.B_u], [np.eye(k), np.zeros((k, m))]])
        names["states"] = names["states"] + list(self.track_inputs)
        return control.ss(A, B, np.hstack([C, Dw]), np.hstack([E, Du]),
                          inputs=[f"{u}_dot" for u in self.track_inputs] + list(self.force_inputs), **names)


def actuated_plant(model: HalfVehicle | None = None, layout: str = "secondary-vertical") -> ActuatedPlant:
    """Build the actuated plant of one actuator layout.

    Parameters
    ----------
    model : HalfVehicle, optional
        The passive vehicle (default Table 2, Lagrange formulation).
    layout : str
        ``"secondary-vertical"``, ``"secondary-longitudinal"`` or
        ``"primary-longitudinal"`` (:data:`ACTUATOR_LAYOUTS`).

    Returns
    -------
    ActuatedPlant

    Raises
    ------
    ControllerError
        For an unknown layout.

    Examples
    --------
    >>> p = actuated_plant(HalfVehicle(), "secondary-vertical")
    >>> p.force_inputs
    ('F_z2_front', 'F_z2_rear')
    >>> p.nstates
    18
    """
    if model is None:
        model = HalfVehicle()
    if not isinstance(model, HalfVehicle):
        raise ControllerError(f"model: expected a HalfVehicle, got {type(model).__name__}")
    if not isinstance(layout, str) or layout not in ACTUATOR_LAYOUTS:
        raise ControllerError(
            f"actuators: unknown layout {describe(layout)}; expected one of {', '.join(ACTUATOR_LAYOUTS)}")
    actuators = ACTUATOR_LAYOUTS[layout]
    velocity = False
    if model.params.networks is not None:
        # An inerter between the bogie and the body (e.g. in parallel with the secondary spring)
        # couples their rows of M: q_ddot = M^-1 (... + C_u u_dot) then carries the wheel velocity
        # (through the primary dampers) into the body, so its accelerations are improper from the
        # wheel displacements: the plant takes the wheel velocities too (module docstring). An
        # inerter behind a spring keeps them proper, and the plant in the displacement form.
        body = [o for o in ("z_c_ddot", "theta_c_ddot") if model.has_output(o)]
        velocity = bool(np.any(model.improper_term(body, list(model.track_inputs)) != 0))
    track = list(model.track_inputs)
    if velocity:
        full = model.statespace(inputs=track, input_form="velocity")   # every output; states + wheel integrators
        nx = full.nstates - len(track)
        A, B_w = np.asarray(full.A)[:nx, :nx], np.asarray(full.A)[:nx, nx:]
        names = list(full.output_labels)
        states = tuple(full.state_labels)[:nx]
    else:
        passive = model.statespace(inputs=track, input_form="displacement")
        A, B_w = np.asarray(passive.A), np.asarray(passive.B)
        names = list(passive.output_labels)
        states = tuple(passive.state_labels)
    C_p, D_p, D_pu, E_p = _model_output_rows(model, actuators, names, velocity)
    # states [q, v] (and, with element networks, [q_I, v_I, r_J]: massive coordinates, then massless
    # internal nodes, on which no actuator acts): the force enters the velocity states of the massive ones
    massive = _massive(model)
    nI = len(massive)
    na, nx = len(actuators), A.shape[0]
    B_u = np.zeros((nx, na))
    B_u[nI:2 * nI] = _force_accelerations(model, actuators)[massive]
    outputs = names + [f"actuator_force_{e}" for e in actuators]
    C = np.vstack([C_p, np.zeros((na, nx))])
    D_w = np.vstack([D_p, np.zeros((na, len(model.track_inputs)))])
    D_u = np.vstack([D_pu, np.eye(na)])
    E_w = np.vstack([E_p, np.zeros((na, len(model.track_inputs)))]) if velocity else None

    # Drop rigid-body modes that no input can excite (exact for every output). With the identity as
    # the output matrix the reduction returns the basis x = R xi of the kept coordinates (C R is
    # then the reduced C, and further outputs can be formed later).
    A, B, basis, removed, reduced = remove_unreachable_marginal_modes(A, np.hstack([B_w, B_u]), np.eye(nx))
    if reduced:
        C = C @ basis
    B_w, B_u = B[:, :len(model.track_inputs)], B[:, len(model.track_inputs):]
    if reduced:
        states = tuple(f"mode_{i}" for i in range(A.shape[0]))
    return ActuatedPlant(model, layout, actuators, A, B_w, B_u, tuple(outputs), C, D_w, D_u,
                         states, removed, basis if reduced else None, E_w)


def _force_accelerations(model: HalfVehicle, actuators) -> np.ndarray:
    """``q_ddot`` per unit actuator force, ``-M^-1 A_F``, shape (9 + N, n_act). [1/kg ...]

    ``A_F`` holds the actuated elements' deflection vectors, the coupling the
    passive model is assembled from: with a flexible car body they carry the
    bending columns (``-phi_n(+/-l_c)`` for the vertical elements,
    ``h_2c phi_n'(+/-l_c)`` for the secondary longitudinal links), so the
    actuator forces drive the bending modes through the same vectors.
    """
    by_name = {e.name: e for e in model.elements}
    A_F = np.column_stack([by_name[e].a for e in actuators])
    n = len(model.dofs)
    if A_F.shape[0] == n:
        return np.linalg.solve(model.M, -A_F)
    # element networks: internal coordinates appended (no actuator acts on them); massless rows stay zero
    A_F = np.vstack([A_F, np.zeros((n - A_F.shape[0], A_F.shape[1]))])
    I = _massive(model)
    out = np.zeros((n, A_F.shape[1]))
    out[I] = np.linalg.solve(model.M[np.ix_(I, I)], -A_F[I])
    return out


def _massive(model) -> np.ndarray:
    """Indices of the coordinates with inertance (all of them without element networks)."""
    return np.flatnonzero(np.any(np.asarray(model.M) != 0, axis=1))


def _model_output_rows(model: HalfVehicle, actuators, names, velocity=False):
    """``(C, D_w, D_u, E_w)`` of model outputs in the displacement realization's coordinates.

    ``D_u`` is the force's direct part: the output's coefficients of
    ``q_ddot`` (the model's own output rows, so a floor point includes the
    bending modes) times :func:`_force_accelerations`. ``velocity``: from
    the model's wheel-velocity form (network models: the same states, with
    the wheel displacements appended as integrators), so that ``E_w``, the
    wheel-velocity feedthrough, may be non-zero; otherwise ``E_w`` is zero
    and an improper output raises.
    """
    track = list(model.track_inputs)
    Ca = model.output_matrices(list(names), track)[2]
    D_u = Ca @ _force_accelerations(model, actuators)
    if velocity:
        sys = model.statespace(inputs=track, outputs=list(names), input_form="velocity")
        nx = sys.nstates - len(track)
        C = np.asarray(sys.C)
        return C[:, :nx], C[:, nx:], D_u, np.asarray(sys.D)
    sys = model.statespace(inputs=track, outputs=list(names), input_form="displacement")
    return np.asarray(sys.C), np.asarray(sys.D), D_u, np.zeros((len(names), len(track)))


def remove_unreachable_marginal_modes(A, B, C):
    """Remove the marginal modes (Re s >= 0) that no input can reach.

    Exact for the input-output map from a zero initial state: the removed
    coordinates stay zero. The stable modes are kept whatever their
    reachability (they do no harm to any design or evaluation).

    Parameters
    ----------
    A, B, C : numpy.ndarray
        State-space matrices (D is unchanged by the reduction).

    Returns
    -------
    A, B, C : numpy.ndarray
        Reduced matrices (the inputs when nothing was removed).
    removed : numpy.ndarray
        Eigenvalues of the removed modes. [rad/s]
    reduced : bool
        Whether the coordinates changed (then the states are modal).
    """
    A, B, C = (np.atleast_2d(real_array(n, M, error=ControllerError)) for n, M in (("A", A), ("B", B), ("C", C)))
    n = A.shape[0]
    if A.ndim != 2 or A.shape != (n, n) or B.ndim != 2 or B.shape[0] != n or C.ndim != 2 or C.shape[1] != n:
        raise ControllerError(f"A, B, C: got shapes {A.shape}, {B.shape}, {C.shape}; expected (n, n), (n, m) "
                              f"and (p, n)")
    m, L, R = marginal_split(A)                 # the classifier's tolerance (_lti.marginal_modes)
    if m == 0:
        return A, B, C, np.zeros(0), False
    Am = L @ A @ R
    V = reachable_basis(Am, L @ B)
    if V.shape[1] == m:
        return A, B, C, np.zeros(0), False
    W = scipy.linalg.null_space(V.T)                        # unreachable marginal directions
    removed = np.real_if_close(np.linalg.eigvals(W.T @ Am @ W), tol=1e6)
    Ls, Rs = _stable_coordinates(L, R)
    L_new = np.vstack([V.T @ L, Ls])                          # xi = L_new x
    R_new = np.hstack([R @ V, Rs])                            # x = R_new xi (reachable part)
    return L_new @ A @ R_new, L_new @ B, C @ R_new, removed, True


def _stable_coordinates(L, R):
    """Coordinates ``(Ls, Rs)`` of the stable invariant subspace ker(L)."""
    n = R.shape[0]
    P = np.eye(n) - R @ L                 # spectral projector on the stable part
    U, _, _ = np.linalg.svd(P)
    Rs = U[:, : n - L.shape[0]]           # orthonormal basis of range(P)
    return Rs.T @ P, Rs
