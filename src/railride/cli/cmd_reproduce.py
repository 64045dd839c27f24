"""``railride reproduce``: Tables 4 and 5 of the paper, model beside paper."""

from ._choices import WHEEL_INPUTS
from ._common import (Progress, add_json_option, add_vehicle_options, car_body_flag, emit_json, parse_float,
                      parameter_set_from_args, vehicle_from_args)


#: Why ``reproduce`` takes no element networks, and where they go instead.
_SPRING_DAMPER_ONLY = "'railride reproduce' reproduces the paper's spring-damper vehicle"
_NETWORKS_ELSEWHERE = "bode, ride, psd, simulate take networks"


def register(sub):
    p = sub.add_parser("reproduce", help="reproduce Tables 4 and 5 and the figure values of the paper",
                       description="The paper's sine experiment (0.01 m on z_w1): Table 4, Table 5 and the "
                                   "amplitudes quoted for Figures 5-12, each beside the paper's value.")
    add_vehicle_options(p, weights=False)
    p.add_argument("--frequency", dest="frequency_hz", type=parse_float, default=1.0, metavar="HZ",
                   help="sine frequency [Hz] (default 1; 6.2832 for the literal '2 pi Hz')")
    p.add_argument("--amplitude", type=parse_float, default=0.01, metavar="M", help="sine amplitude [m]")
    p.add_argument("--wheel", choices=WHEEL_INPUTS, default="z_w1")
    p.add_argument("--duration", dest="duration_s", type=parse_float, default=20.0, metavar="S",
                   help="simulated time for the from-rest maxima [s]")
    p.add_argument("--fs", dest="fs_hz", type=parse_float, default=500.0, metavar="HZ")
    p.add_argument("--out", dest="figures", metavar="DIR",
                   help="also write the time-history figures to directory DIR")
    add_json_option(p)
    p.set_defaults(func=run)


def run(args):
    import contextlib
    import os
    import shutil
    import tempfile
    from pathlib import Path

    from ..paper.reproduction import reproduce

    name = parameter_set_from_args(args)
    if getattr(args, "network", None):      # the paper's experiment is of its springs and dampers
        from .._errors import ParameterError

        raise ParameterError(f"--network: {_SPRING_DAMPER_ONLY}; expected no --network ({_NETWORKS_ELSEWHERE})")
    vehicle = vehicle_from_args(args)          # with --bending / --mode-shapes, also on a parameter set
    if vehicle.car_body is not None:            # name what the user gave
        from .._errors import ParameterError
        from ..paper.equation_audit import RIGID_ONLY

        raise ParameterError(f"{car_body_flag(args)}: {RIGID_ONLY}; expected a rigid vehicle")
    if vehicle.networks is not None and not vehicle.networks.is_default:    # a vehicle file's [networks]
        from .._errors import ParameterError

        raise ParameterError(f"--vehicle {getattr(args, 'vehicle', None)!r} [networks]: {_SPRING_DAMPER_ONLY}; "
                             f"expected a vehicle without element networks ({_NETWORKS_ELSEWHERE})")
    params = vehicle if name is None else None

    from ._common import atomic_outputs

    targets, created = [], False
    if args.figures:
        from ..analysis.time_simulation import ACCELERATION_OUTPUTS

        directory = Path(args.figures)
        if directory.exists() and not directory.is_dir():
            from .._errors import ParameterError

            raise ParameterError(f"--out {args.figures!r}: not a directory")
        if not directory.exists():
            directory.mkdir(parents=True)
            created = True
        names = [f"sine_{o}.png" for o in ACCELERATION_OUTPUTS[:9]] + ["sine_ride_index.png"]
        targets = [(directory / n, "--out") for n in names]
    ok = False
    try:
        # the figures are staged beside their targets before the work and committed together
        with atomic_outputs(targets) as tmps:
            prog = Progress(13, "reproduce", enabled=not args.json)
            r = reproduce(params, args.formulation, args.frequency_hz, args.amplitude, args.wheel,
                          args.duration_s, args.fs_hz, progress=prog, parameter_set=name)
            prog.done()
            if targets:
                from ..plotting.reproduction_plots import write_reproduction_figures

                stage = tempfile.mkdtemp(dir=directory, prefix=".reproduce.")
                try:
                    written = {Path(p).name: Path(p) for p in write_reproduction_figures(r, stage)}
                    for (target, _), tmp in zip(targets, tmps):
                        os.replace(written[target.name], tmp)
                finally:
                    shutil.rmtree(stage, ignore_errors=True)
        ok = True
    finally:
        if created and not ok:
            with contextlib.suppress(OSError):
                directory.rmdir()
    paths = [str(t) for t, _ in targets]
    if args.json:
        d = r.to_dict()
        if paths:
            d["figures_written"] = paths
        emit_json(d)
    else:
        print(r.text())
        for p in paths:
            print(f"wrote {p}")
    return 0
