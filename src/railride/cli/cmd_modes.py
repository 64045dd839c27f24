"""``railride modes``: natural frequencies, damping ratios, dominant DOFs."""

from ._common import add_json_option, add_vehicle_options, emit_json, model_from_args


def register(sub):
    p = sub.add_parser("modes", help="modal table: frequency [Hz], damping ratio, dominant DOF",
                       description="""Modes: rigid-body (zero longitudinal weights; frequency 0), then
                           oscillatory ones by frequency |lambda|/(2 pi) [Hz] with damping ratio
                           -Re(lambda)/|lambda|, then overdamped real roots with their time constant
                           -1/lambda [s] (no frequency). Dominant DOF by modal kinetic energy; DOFs that
                           tie (shares within 0.01) are all listed, e.g. 'z_b1 = z_b2'. JSON keys per
                           mode: frequency_hz, damping_ratio, dominant_dof, dominant_dofs, label, kind,
                           time_constant_s, eigenvalue_real, eigenvalue_imag, energy_share.""")
    add_vehicle_options(p)
    add_json_option(p)
    p.set_defaults(func=run)


def run(args):
    model = model_from_args(args)
    ma = model.modes()
    if args.json:
        emit_json(ma.to_dict())
        return 0
    n = len(model.dofs)
    body = model.params.car_body
    nb = body.n_modes if body is not None else 0            # bending modes
    ni = len(model.internal_coordinates)                     # the element networks' internal nodes
    parts = [f"{nb} bending mode{'s' * (nb != 1)}"] * bool(nb) + \
        [f"{ni} internal network coordinate{'s' * (ni != 1)}"] * bool(ni)
    dof = f"{n}-DOF half-vehicle (9 DOFs of car body and bogies + {' + '.join(parts)})" if parts else \
        "9-DOF half-vehicle"
    print(f"Modes of the {dof} (formulation {ma.formulation!r})")
    print(ma.table())
    print(f"largest real part of the nonzero eigenvalues: {ma.max_real_part:.4f} 1/s "
          f"({'stable' if ma.stable else 'marginally stable: undamped modes' if ma.max_real_part == 0 else 'UNSTABLE'})")
    return 0
