"""``railride model``: the M, C, K and input matrices."""

from ._common import add_json_option, add_vehicle_options, emit_json, model_from_args


def register(sub):
    p = sub.add_parser("model", help="print the mass, damping, stiffness and input matrices",
                       description="Print M, C, K (9x9) and the input matrices K_u, C_u (9x8) of "
                                   "M q'' + C q' + K q = K_u u + C_u u', SI units.")
    add_vehicle_options(p)
    p.add_argument("--out", dest="save", metavar="FILE.toml",
                   help="also write the vehicle (weights applied) as a TOML file")
    add_json_option(p)
    p.set_defaults(func=run)


def run(args):
    from ._common import atomic_outputs

    with atomic_outputs([(args.save, "--out")] if args.save else []) as tmps:
        m = model_from_args(args)
        if args.save:
            tmps[0].write_text(m.params.to_toml(), encoding="utf-8")
    data = {"formulation": m.formulation, "dofs": list(m.dofs), "inputs": list(m.inputs),
            "M": m.M, "C": m.C, "K": m.K, "K_u": m.K_u, "C_u": m.C_u,
            "parameters": m.params.to_dict()}
    if args.json:
        emit_json(data)
        return 0
    import numpy as np

    with np.printoptions(precision=4, suppress=False, linewidth=160):
        print(f"formulation: {m.formulation}")
        print("dofs:  " + ", ".join(m.dofs))
        print("inputs: " + ", ".join(m.inputs))
        for key in ("M", "C", "K", "K_u", "C_u"):
            print(f"\n{key} =\n{data[key]}")
    return 0
