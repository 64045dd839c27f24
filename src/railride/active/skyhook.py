"""Skyhook damping: a force proportional to the absolute body velocity.
"""

from __future__ import annotations
import math
import numpy as np
from .._errors import ControllerError
from .._validate import instance_of, is_finite
from .plants import ActuatedPlant
from .problem import ControllerDesign, _state_feedback_loop

__all__ = ['skyhook_design']



# --------------------------------------------------------------- skyhook
def skyhook_design(plant: ActuatedPlant, c_sky: float) -> ControllerDesign:
    """Skyhook damping: each actuator force is ``-c_sky`` times the body's
    absolute vertical velocity at its attachment (the bogie pivot).

    Only for ``secondary-vertical`` actuators: the body point above a pivot
    moves by ``z_c +/- l_c theta_c``, so ``F_front = -c_sky (z_c_dot + l_c
    theta_c_dot)`` and ``F_rear = -c_sky (z_c_dot - l_c theta_c_dot)`` (an
    upward force on the body for positive F). Longitudinal actuators have no
    vertical "sky" to hook to (the absolute longitudinal velocity is the
    running speed), so they are refused.

    Parameters
    ----------
    plant : ActuatedPlant
    c_sky : float
        Skyhook damping per actuator, >= 0. [N s/m]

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
    if not (isinstance(c_sky, (int, float)) and is_finite(c_sky) and c_sky >= 0):
        raise ControllerError(f"c_sky: expected a finite number >= 0 [N s/m], got {c_sky!r}")
    lc = plant.model.params.l_c
    Cv, Dvw, Dvu = plant.output_matrices(["z_c_dot", "theta_c_dot"])
    if np.any(Dvw) or np.any(Dvu):  # pragma: no cover - body velocities are states in the model
        raise ControllerError("skyhook: body velocities have a feedthrough; expected none")
    K = c_sky * np.vstack([Cv[0] + lc * Cv[1], Cv[0] - lc * Cv[1]])
    return ControllerDesign("skyhook", plant, _state_feedback_loop(plant, None, K, "skyhook"), K,
                            None, float(c_sky))
