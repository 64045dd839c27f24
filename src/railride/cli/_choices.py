"""The option choices the subcommands register, without importing the library.

``railride --help`` and ``railride COMMAND --help`` build every parser; the
library modules that define these names import python-control, scipy,
matplotlib or cvxpy. The commands register their options from the copies
here and import the library only when they run. ``tests/cli/test_cli_help.py``
checks that each copy equals the library's definition.
"""

from __future__ import annotations

__all__ = [
    "FORMULATIONS", "WHEEL_INPUTS", "CASES", "RIDE_METHODS", "MEASURE_UNITS", "OBJECTIVES",
    "VARIABLES", "CONTROLLERS", "ACTUATOR_LAYOUTS", "TRACK_VELOCITY_BANDWIDTH_HZ",
    "COSTS", "FEEDBACK_STATES",
]

#: :data:`railride.vehicle.model.FORMULATIONS`
FORMULATIONS = ("lagrange", "paper")

#: :data:`railride.vehicle.suspension.WHEEL_INPUTS`
WHEEL_INPUTS = ("z_w1", "z_w2", "z_w3", "z_w4", "x_w1", "x_w2", "x_w3", "x_w4")

#: :data:`railride.analysis.cases.CASES`
CASES = ("sine", "track")

#: :data:`railride.analysis.random_response.RIDE_METHODS`
RIDE_METHODS = ("frequency", "covariance", "pade")

#: name -> unit of each :data:`railride.design.damper_problem.MEASURES`, in its order.
MEASURE_UNITS = {
    "pitch": "rad/s^2", "pitch-We": "rad/s^2", "floor-sperling": "m/s^2", "body-bounce": "m/s^2",
    "bogie-pitch": "rad/s^2", "bogie-bounce": "m/s^2", "deflection-x2": "m", "deflection-x1": "m",
    "damper-force": "N", "damper-force-x1": "N", "damper-force-x2": "N",
}

#: :data:`railride.design.damper_problem.OBJECTIVES`
OBJECTIVES = ("pitch", "pitch-We", "floor-sperling")

#: The keys of :data:`railride.design.damper_problem.VARIABLES`.
VARIABLES = ("stage", "coefficients")

#: :data:`railride.active.names.CONTROLLERS`
CONTROLLERS = ("lqr", "lqr-track", "lqg", "skyhook", "h2-lmi")

#: The keys of :data:`railride.active.names.ACTUATOR_LAYOUTS`.
ACTUATOR_LAYOUTS = ("secondary-vertical", "secondary-longitudinal", "primary-longitudinal")

#: :data:`railride.active.lqr.TRACK_VELOCITY_BANDWIDTH_HZ` [Hz]
TRACK_VELOCITY_BANDWIDTH_HZ = 100.0

#: The keys of :data:`railride.active.problem.COSTS`.
COSTS = ("body-acceleration", "sperling-weighted")

#: :data:`railride.active.problem.FEEDBACK_STATES`
FEEDBACK_STATES = ("physical", "realization")
