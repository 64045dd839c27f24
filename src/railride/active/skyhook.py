"""Skyhook damping: a force proportional to the absolute body velocity.
"""

from __future__ import annotations
import numpy as np
from .._errors import ControllerError
from .._validate import instance_of, real_number
from .plants import ActuatedPlant
from .problem import ControllerDesign, _state_feedback_loop

__all__ = ['skyhook_design']



# --------------------------------------------------------------- skyhook
def skyhook_design(plant: ActuatedPlant, c_sky: float) -> ControllerDesign:
    """Skyhook damping: each actuator force is ``-c_sky`` times the body's
    absolute vertical velocity at its attachment (the bogie pivot).

    Only for ``secondary-vertical`` actuators: the body point above a pivot
    moves by ``z_c +/- l_c theta_c`` (plus ``sum phi_n(+/-l_c) q_n`` with a
    flexible car body), so ``F_front = -c_sky (z_c_dot + l_c theta_c_dot +
    sum phi_n(l_c) q_n_dot)`` and ``F_rear = -c_sky (z_c_dot - l_c
    theta_c_dot + sum phi_n(-l_c) q_n_dot)`` (an upward force on the body for
    positive F). The combination is read from the actuated element's
    deflection vector, the coupling the model is assembled from. Longitudinal actuators have no
    vertical "sky" to hook to (the absolute longitudinal velocity is the
    running speed), so they are refused.

    Parameters
    ----------
    plant : ActuatedPlant
    c_sky : float
        Skyhook damping per actuator, >= 0. [N s/m]

    Returns
    -------
    ControllerDesign
        Controller ``"skyhook"``: the gain on the plant state, no design problem,
        ``parameter`` = ``c_sky``. [N s/m]

    Raises
    ------
    ControllerError
        For another layout or a bad ``c_sky``.
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    if plant.layout != "secondary-vertical":
        raise ControllerError(
            f"controller 'skyhook': defined for the 'secondary-vertical' layout only (vertical "
            f"body velocity at the pivots); got layout {plant.layout!r}")
    c_sky = real_number("c_sky", c_sky, "[N s/m]", ControllerError, minimum=0)
    K = c_sky * np.vstack([_pivot_velocity_row(plant, e) for e in plant.actuators])
    return ControllerDesign("skyhook", plant, _state_feedback_loop(plant, None, K, "skyhook"), K,
                            None, float(c_sky))


def _pivot_velocity_row(plant: ActuatedPlant, element: str) -> np.ndarray:
    """Row ``r`` with the body's absolute vertical velocity at ``element``'s pivot ``= r x``.

    The element's deflection is ``d = a . q`` with ``a`` = (bogie part) minus
    (body pivot displacement): the body part of ``-a`` is the pivot's
    displacement on the body's DOFs (``z_c +/- l_c theta_c + sum
    phi_n(+/-l_c) q_n``), so its velocity is that combination of the body's
    DOF velocities, which are plant outputs without feedthrough.

    With an inerter between bogie and body the body velocity states are
    ``q_dot - M^-1 C_u w`` (``M`` couples bogie and body), so the body
    velocity is ``Cv x + Dvw w`` with ``Dvw`` not zero: the row is ``Cv``
    on the physical state ``x + S w`` of the closed loop
    (:func:`~railride.active.problem.physical_state_shift`, exact: ``Cv S
    = Dvw``), which is the body velocity itself.
    """
    model = plant.model
    a = {e.name: e for e in model.elements}[element].a
    body = [i for i, d in enumerate(model.dofs) if d.endswith("_c") or d.startswith("bending_")]
    terms = [(model.dofs[i], -a[i]) for i in body if a[i] != 0.0]
    names = [f"{d}_dot" for d, _ in terms]
    Cv, Dvw, Dvu = plant.output_matrices(names)
    # body velocities are states (plus S w, see above): no force or wheel-velocity feedthrough
    if (np.any(Dvw) and plant.E_w is None) or np.any(Dvu) or np.any(plant.velocity_matrix(names)):  # pragma: no cover
        raise ControllerError("skyhook: body velocities have a feedthrough; expected none")
    row = 0.0
    for (_, coef), cv in zip(terms, Cv):
        row = row + coef * cv
    return row
