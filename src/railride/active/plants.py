"""Actuated half-vehicle plants: the track plus actuator force inputs.

An actuator sits in parallel with a suspension element and acts on the same
deflection ``d = a . q + b . u`` (see :mod:`railride.suspension`). Its force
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
from .._validate import real_array
from ..vehicle.model import FLOOR_POINTS, HalfVehicle
from ..vehicle.suspension import DOFS, TRACK_INPUTS

__all__ = [
    "ACTUATOR_LAYOUTS",
    "ActuatedPlant",
    "actuated_plant",
    "force_input_name",
    "remove_unreachable_marginal_modes",
]

#: Actuator layouts: name -> suspension elements that carry an actuator.
ACTUATOR_LAYOUTS: dict[str, tuple[str, ...]] = {
    "secondary-vertical": ("z2_front", "z2_rear"),
    "secondary-longitudinal": ("x2_front", "x2_rear"),
    "primary-longitudinal": ("x1_w1", "x1_w2", "x1_w3", "x1_w4"),
}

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
    return f"F_{element}"


def _acceleration_coefficients(model: HalfVehicle, output: str) -> np.ndarray:
    """Coefficients of ``q_ddot`` in a proper model output (zero for most)."""
    ca = np.zeros(len(DOFS))
    if output.endswith("_ddot"):
        base = output[: -len("_ddot")]
        if base in DOFS:
            ca[DOFS.index(base)] = 1.0
        elif output in FLOOR_POINTS:
            ca[0], ca[2] = 1.0, FLOOR_POINTS[output] * model.params.l_c
        else:  # pragma: no cover - guards against new acceleration outputs in model.py
            raise ControllerError(
                f"output {output!r}: an acceleration the actuated plant does not know how to "
                f"form; expected a DOF acceleration or one of {', '.join(FLOOR_POINTS)}")
    return ca


@dataclass
class ActuatedPlant:
    """State-space plant with track and actuator-force inputs.

    ``x' = A x + B_w w + B_u F``, ``y = C x + D_w w + D_u F``, with ``w`` the
    vertical wheel displacements :data:`TRACK_INPUTS` [m] and ``F`` the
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

    def output_matrices(self, outputs) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Rows ``(C, D_w, D_u)`` of the named outputs.

        Parameters
        ----------
        outputs : str or sequence of str
            Output names (:attr:`outputs`).

        Returns
        -------
        C, D_w, D_u : numpy.ndarray
            [output unit per state, per m, per N]

        Raises
        ------
        ModelError
            For a name that is not an output of the plant.
        """
        if isinstance(outputs, str):
            outputs = [outputs]
        idx = []
        for o in outputs:
            if o not in self.outputs:
                raise ModelError(
                    f"output {o!r}: not an output of the actuated plant (bogie accelerations "
                    f"are improper from wheel displacements); expected one of {', '.join(self.outputs)}")
            idx.append(self.outputs.index(o))
        return self.C[idx], self.D_w[idx], self.D_u[idx]

    def statespace(self, outputs=None) -> control.StateSpace:
        """The plant as a named python-control system.

        Inputs ``z_w1..z_w4`` [m] then the force inputs [N].

        Parameters
        ----------
        outputs : sequence of str, optional
            Output names (default all of :attr:`outputs`).

        Returns
        -------
        control.StateSpace
        """
        outputs = list(self.outputs if outputs is None else outputs)
        C, Dw, Du = self.output_matrices(outputs)
        return control.ss(self.A, np.hstack([self.B_w, self.B_u]), C, np.hstack([Dw, Du]),
                          states=list(self.states), inputs=list(TRACK_INPUTS) + list(self.force_inputs),
                          outputs=outputs, name=f"plant_{self.layout}")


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
    if layout not in ACTUATOR_LAYOUTS:
        raise ControllerError(
            f"actuators: unknown layout {layout!r}; expected one of {', '.join(ACTUATOR_LAYOUTS)}")
    actuators = ACTUATOR_LAYOUTS[layout]
    by_name = {e.name: e for e in model.elements}
    A_F = np.column_stack([by_name[e].a for e in actuators])          # (9, n_act)
    passive = model.statespace(inputs=list(TRACK_INPUTS), input_form="displacement")
    A, B_w = np.asarray(passive.A), np.asarray(passive.B)
    C_p, D_p = np.asarray(passive.C), np.asarray(passive.D)
    names = list(passive.output_labels)
    n = len(DOFS)
    Minv_AF = np.linalg.solve(model.M, -A_F)                           # q_ddot per unit force
    B_u = np.vstack([np.zeros((n, len(actuators))), Minv_AF])
    Ca = np.array([_acceleration_coefficients(model, o) for o in names])
    D_u = Ca @ Minv_AF
    na = len(actuators)
    outputs = names + [f"actuator_force_{e}" for e in actuators]
    C = np.vstack([C_p, np.zeros((na, A.shape[0]))])
    D_w = np.vstack([D_p, np.zeros((na, len(TRACK_INPUTS)))])
    D_u = np.vstack([D_u, np.eye(na)])
    states = tuple(passive.state_labels)

    # Drop rigid-body modes that no input can excite (exact for every output).
    A, B, C, removed, reduced = remove_unreachable_marginal_modes(A, np.hstack([B_w, B_u]), C)
    B_w, B_u = B[:, :len(TRACK_INPUTS)], B[:, len(TRACK_INPUTS):]
    if reduced:
        states = tuple(f"mode_{i}" for i in range(A.shape[0]))
    return ActuatedPlant(model, layout, actuators, A, B_w, B_u, tuple(outputs), C, D_w, D_u,
                         states, removed)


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
    tol = 1e-9 * max(1.0, np.linalg.norm(A, 1))
    m, L, R = marginal_split(A, tol)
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
