"""``railride audit``: the printed equations against the energy formulation."""

from ._common import add_json_option, add_vehicle_options, car_body_flag, emit_json, vehicle_from_args


def register(sub):
    p = sub.add_parser("audit", help="audit Eqs. (2)-(10) as printed and the paper's inconsistencies",
                       description="Each difference between the printed equations and the energy "
                                   "formulation, its effect on symmetry, eigenvalues and stability, and "
                                   "the paper's internal inconsistencies that matter for reproduction.")
    add_vehicle_options(p, formulation=False)
    add_json_option(p)
    p.set_defaults(func=run)


def run(args):
    from ..paper.equation_audit import audit

    from .._errors import ParameterError
    from ..paper.equation_audit import RIGID_ONLY

    params = vehicle_from_args(args)
    if params.car_body is not None:        # name what the user gave, not a formulation they never set
        raise ParameterError(f"{car_body_flag(args)}: {RIGID_ONLY}; expected a rigid vehicle")
    a = audit(params)
    if args.json:
        emit_json(a.to_dict())
    else:
        print(a.text())
    return 0
