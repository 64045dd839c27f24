"""``railride sweep``: a map of one RMS response over primary and secondary weights."""

from __future__ import annotations

from .._errors import ParameterError
from .._executors import add_executor_arguments
from .._executors import executor_from_args as _executor_from_args
from ._choices import CASES, WHEEL_INPUTS
from ._common import (Progress, add_json_option, add_vehicle_options, atomic_output, emit_json,
                      parse_float, parse_range, check_grid_cells, vehicle_from_args)

__all__ = ["register", "run", "add_case_options", "add_executor_options", "executor_from_args",
           "plot_format"]


def add_case_options(p, speeds: bool = False) -> None:
    """Add ``--case``, the sine options and the track options."""
    from ._common import parse_speeds

    p.add_argument("--case", choices=CASES, default="sine",
                   help="excitation: 'sine' (steady state, the paper's experiment; default) or "
                        "'track' (coherent four-wheel random input, exact wheelbase delays)")
    g = p.add_argument_group("sine case")
    g.add_argument("--frequency", dest="frequency_hz", type=parse_float, default=1.0, metavar="HZ",
                   help="sine frequency [Hz] (default 1)")
    g.add_argument("--amplitude", type=parse_float, default=0.01, metavar="M",
                   help="sine amplitude [m] (default 0.01)")
    g.add_argument("--wheel", dest="wheel", choices=WHEEL_INPUTS, default="z_w1",
                   help="excited wheel input (default z_w1)")
    g = p.add_argument_group("track case")
    g.add_argument("--track", default="erri-low", help="track spectrum name (default erri-low)")
    g.add_argument("--speed", dest="speed_kmh", type=parse_float, default=120.0, metavar="KMH",
                   help="speed [km/h] (default 120)")
    if speeds:
        g.add_argument("--speeds", dest="speeds_kmh", metavar="LO:HI:N|KMH,KMH,...", type=parse_speeds,
                       help="several speeds [km/h], LO:HI:N or a comma list; each measure is the worst "
                            "over them (overrides --speed)")


def add_executor_options(p) -> None:
    """Add ``--workers N``, ``--scheduler ADDRESS`` and the deprecated ``--dask ADDRESS``."""
    g = add_executor_arguments(p)
    g.add_argument("--dask", dest="scheduler", metavar="ADDRESS", help="deprecated spelling of --scheduler")


def executor_from_args(args):
    """The executor of ``--workers``/``--scheduler`` as a context manager (None: serial).

    ``--dask ADDRESS`` is the deprecated spelling of ``--scheduler ADDRESS``.
    """
    return _executor_from_args(args)


def register(sub):
    from ._common import parse_weighting

    p = sub.add_parser("sweep", help="map an RMS response over primary/secondary weights (with Sperling W_z or the paper pitch "
                            "index where Eq. 1 applies)",
                       description="Evaluate one output (optionally frequency weighted) on a grid of primary "
                                   "and secondary longitudinal weights (the paper's Table 5 factors) with "
                                   "batched linear algebra; print the optimum, write the map.")
    p.add_argument("--primary", default="0:3:31", metavar="LO:HI:N",
                   help="primary weights, LO:HI:N or a comma list (default 0:3:31)")
    p.add_argument("--secondary", default="0:3:31", metavar="LO:HI:N",
                   help="secondary weights, LO:HI:N or a comma list (default 0:3:31)")
    p.add_argument("--output", default="theta_c_ddot", help="model output (default theta_c_ddot)")
    p.add_argument("--weighting", default=None, type=parse_weighting,
                   help="frequency weighting of the output, e.g. We ('none': unweighted, default)")
    add_case_options(p)
    p.add_argument("--out", metavar="MAP.png", help="write the map of the RMS response (png, pdf or svg)")
    add_executor_options(p)
    add_vehicle_options(p, weights=False)
    add_json_option(p)
    p.add_argument("--significance", type=parse_float, default=1.0, metavar="PCT", dest="significance_pct",
                   help="contour step of the map, in %% above its minimum (default 1); a map within one "
                        "step is drawn in one colour")
    p.set_defaults(func=run)


def run(args):
    from ..design.sweeps import sweep

    if args.out:
        plot_format(args.out)
    sig = getattr(args, "significance_pct", 1.0)
    if not (sig > 0 and sig < float("inf")):
        raise ParameterError(f"--significance: expected a step > 0 %, got {sig!r}")
    params = vehicle_from_args(args)
    wp = parse_range(args.primary, "primary")
    ws = parse_range(args.secondary, "secondary")
    check_grid_cells("primary x secondary", wp.size, ws.size)
    progress = Progress(wp.size * ws.size, "sweep", enabled=not args.json)
    with executor_from_args(args) as ex:
        res = sweep(wp, ws, case=args.case, output=args.output, weighting=args.weighting,
                    frequency_hz=args.frequency_hz, amplitude=args.amplitude, wheel=args.wheel,
                    track=args.track, speed_kmh=args.speed_kmh, executor=ex, params=params,
                    formulation=args.formulation, progress=progress)
    progress.done()
    if args.out:
        _save_plot(res, args.out, getattr(args, "significance_pct", 1.0))
    if args.json:
        emit_json({**res.to_dict(), "out": args.out})
        return 0
    from ..comfort.naming import index_label

    o = res.optimum
    key = res.index_key
    w = f" ({res.weighting}-weighted)" if res.weighting else ""

    def index(ri):
        return f", {index_label(key)} {ri:.4f}" if key else ""

    print(f"{res.output}{w}, {res.case['case']} case: {res.evaluations} designs "
          f"({wp.size} primary x {ws.size} secondary weights)")
    print(f"  optimum: primary {o['primary']:.4g}, secondary {o['secondary']:.4g}: "
          f"RMS {o['rms']:.6g} {res.unit}{index(o['ride_index'])}")
    i = [k for k, v in enumerate(wp) if v == 1.0]
    j = [k for k, v in enumerate(ws) if v == 1.0]
    if i and j:
        ref = res.rms[i[0], j[0]]
        print(f"  vehicle as given (weights 1, 1): RMS {ref:.6g} {res.unit}{index(res.ride_index[i[0], j[0]])}")
        if ref > 0:
            print(f"  gain of the optimum against it: {100 * (1 - o['rms'] / ref):.2f} % of the RMS")
    if args.out:
        print(f"  wrote {args.out}")
    return 0


def plot_format(path) -> str:
    """The figure format of a file name (png, pdf or svg), else a ParameterError."""
    fmt = str(path).rsplit(".", 1)[-1].lower() if "." in str(path) else ""
    if fmt not in ("png", "pdf", "svg"):
        raise ParameterError(f"out {str(path)!r}: expected a .png, .pdf or .svg file name")
    return fmt


def _save_plot(res, path, significance_pct=1.0):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fmt = plot_format(path)
    with atomic_output(path) as tmp:
        ax = res.plot(significance_pct=significance_pct)
        ax.figure.tight_layout()
        ax.figure.savefig(tmp, format=fmt, dpi=120)
        plt.close(ax.figure)
