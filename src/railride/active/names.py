"""The names of the actuator layouts and of the controllers, without python-control.

A study file names its active layouts and controllers; :mod:`railride.study.spec`
checks them against these tables, so that loading a study imports no
python-control (about 1.5 s; the processes that design the controllers
import it).
"""

from __future__ import annotations

__all__ = ["ACTUATOR_LAYOUTS", "CONTROLLERS"]

#: Actuator layouts: name -> suspension elements that carry an actuator.
ACTUATOR_LAYOUTS: dict[str, tuple[str, ...]] = {
    "secondary-vertical": ("z2_front", "z2_rear"),
    "secondary-longitudinal": ("x2_front", "x2_rear"),
    "primary-longitudinal": ("x1_w1", "x1_w2", "x1_w3", "x1_w4"),
}

#: Controllers the command line offers.
CONTROLLERS = ("lqr", "lqr-track", "lqg", "skyhook", "h2-lmi")
