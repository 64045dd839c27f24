"""``railride lqr``: active suspension (LQR, lqr-track, LQG, H2-LMI, skyhook) against passive.

The JSON holds the passive and active metrics, their change, the
information the controller uses (``information``), the cost of the design
(``cost``: ``body-acceleration`` by default for lqr and h2-lmi,
``sperling-weighted`` for lqr-track and lqg), what the state feedback acts on
(``feedback``) and ``goal``: whether the
front floor's Sperling-weighted acceleration RMS is at least
:data:`railride.active.GOAL_REDUCTION_PERCENT` lower than passive within the force budget
(the active-suspension comfort goal, stated for secondary vertical actuators, ERRI low,
120 km/h, 3 kN; evaluated for whatever case is run). The comparison with passive is the
library's :class:`railride.active.evaluation.ActiveComparison`. A flexible car body
(``--bending``, ``[car_body]``, ``--mode-shapes``) is taken: the plants carry its bending modes.
"""

from __future__ import annotations

import math

from .._errors import ControllerError
from ._choices import ACTUATOR_LAYOUTS, CONTROLLERS, COSTS, FEEDBACK_STATES, TRACK_VELOCITY_BANDWIDTH_HZ
from ._common import add_json_option, add_vehicle_options, emit_json, model_from_args, parse_float

__all__ = ["register", "handler", "run"]

def register(subparsers) -> None:
    p = subparsers.add_parser(
        "lqr", help="active suspension: design a controller and compare it with passive",
        description="Design an active suspension controller within a force budget and evaluate "
                    "it and the passive vehicle under the coherent random track input.")
    p.add_argument("--actuators", required=True, choices=list(ACTUATOR_LAYOUTS),
                   help="actuator layout")
    p.add_argument("--track", default="erri-low", help="track spectrum name (default erri-low)")
    p.add_argument("--speed", dest="speed_kmh", type=parse_float, default=120.0, metavar="KMH",
                   help="speed [km/h] (default 120)")
    p.add_argument("--max-force-rms", dest="max_force_rms", type=parse_float, default=3000.0,
                   metavar="N", help="force RMS budget per actuator [N] (default 3000)")
    p.add_argument("--controller", choices=CONTROLLERS, default="lqr", help="controller (default lqr)")
    p.add_argument("--deflection-weight", dest="deflection_weight", type=parse_float, default=0.0,
                   metavar="Q", help="weight on (deflection / 0.01 m)^2 of the actuated elements "
                                     "(LQR, lqr-track, LQG, H2-LMI; default 0)")
    p.add_argument("--velocity-bandwidth", dest="velocity_bandwidth_hz", type=parse_float, default=None,
                   metavar="HZ", help="bandwidth of the track-velocity measurement of lqr-track [Hz] "
                                      f"(default {TRACK_VELOCITY_BANDWIDTH_HZ:g})")
    p.add_argument("--cost", choices=tuple(COSTS), default=None,
                   help="LQR / H2-LMI cost: 'body-acceleration' (default: unweighted z_c_ddot and "
                        "l_c*theta_c_ddot; the centre floor z_centre_ddot instead of z_c_ddot with a flexible "
                        "car body) or 'sperling-weighted' (Sperling-weighted floor accelerations); "
                        "lqr-track and lqg use 'sperling-weighted'")
    p.add_argument("--feedback", choices=FEEDBACK_STATES, default=None,
                   help="lqr only: gain on the 'physical' state (default) or on the displacement-input "
                        "'realization' state, whose bogie velocity states contain the wheel displacements "
                        "(how railride evaluated the LQR before; for comparison)")
    add_vehicle_options(p)
    add_json_option(p)
    p.set_defaults(func=handler)


def run(args) -> dict:
    """Design, evaluate and return the JSON-ready result."""
    return _compute(args)[0]


def _compute(args):
    """``(result, comparison)``: the JSON-ready result and the library's ActiveComparison."""
    from ..active.evaluation import compare_with_passive
    from ..active.lqr import INFORMATION
    from ..active.plants import actuated_plant
    from ..active.tuning import design_controller

    if not (math.isfinite(args.speed_kmh) and args.speed_kmh > 0):
        raise ControllerError(f"speed: expected a speed > 0 km/h, got {args.speed_kmh!r}")
    plant = actuated_plant(model_from_args(args), args.actuators)
    options = {}
    if args.controller != "skyhook":
        options["deflection_weight"] = args.deflection_weight
    elif args.deflection_weight:
        raise ControllerError("deflection-weight: not used by the skyhook controller; expected 0")
    if args.velocity_bandwidth_hz is not None:
        if args.controller != "lqr-track":
            raise ControllerError(f"velocity-bandwidth: used by the lqr-track controller only, got "
                                  f"controller {args.controller!r}")
        options["velocity_bandwidth_hz"] = args.velocity_bandwidth_hz
    if args.feedback is not None:
        if args.controller != "lqr":
            raise ControllerError(f"feedback: used by the lqr controller only, got controller {args.controller!r}")
        options["feedback"] = args.feedback
    design = design_controller(plant, args.controller, args.track, args.speed_kmh,
                               args.max_force_rms, cost=args.cost, **options)
    comparison = compare_with_passive(design, args.track, args.speed_kmh)
    compared = comparison.to_dict()
    result = {
        "controller": design.controller,
        "actuators": plant.layout,
        "track": args.track,
        "speed_kmh": args.speed_kmh,
        "max_force_rms_n": args.max_force_rms,
        "parameter": design.parameter,
        "parameter_name": "c_sky_n_s_per_m" if design.controller == "skyhook" else "rho",
        "passive": compared["passive"],
        "active": compared["active"],
        "change_percent": compared["change_percent"],
        "actuator_force_rms_n": compared["actuator_force_rms_n"],
        "closed_loop_max_real_pole": comparison.active.max_real_pole,
        "removed_modes": len(plant.removed_modes),
        "information": INFORMATION[design.controller],
        "cost": design.info.get("cost"),
        "feedback": design.info.get("feedback", "physical" if design.controller == "skyhook" else None),
        "goal": comparison.goal(args.max_force_rms),
    }
    if design.controller == "lqr-track":
        result["velocity_bandwidth_hz"] = design.info["velocity_bandwidth_hz"]
    if design.controller == "h2-lmi":
        result["lmi"] = {k: design.info[k] for k in ("lmi_objective", "lqr_objective", "gain_difference")}
    return result, comparison


def handler(args) -> int:
    result, comparison = _compute(args)
    if args.json:
        emit_json(result)
        return 0
    print(f"{result['controller']} with {result['actuators']} actuators, track {result['track']}, "
          f"{result['speed_kmh']:g} km/h, budget {result['max_force_rms_n']:g} N RMS "
          f"({result['parameter_name']} = {result['parameter']:.4g})")
    if result["cost"]:
        print(f"cost: {result['cost']}" + (f", feedback on the {result['feedback']} state" if result["feedback"] else ""))
    print("\n".join(comparison.table_lines()))
    forces = ", ".join(f"{f:.0f}" for f in result["actuator_force_rms_n"])
    print(f"actuator force RMS [N]: {forces}")
    print(f"closed-loop max real pole [1/s]: {result['closed_loop_max_real_pole']:.4g}")
    print(f"information: {result['information']}")
    g = result["goal"]
    print(f"goal (front floor Sperling RMS {g['required_change_percent']:g} % or better within "
          f"{g['max_force_rms_n']:g} N): {'met' if g['met'] else 'NOT met'} "
          f"({g['change_percent']:.1f} %)")
    return 0
