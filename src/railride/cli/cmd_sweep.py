"""``railride sweep``: a map of one RMS response over the longitudinal weights and named network constants."""

from __future__ import annotations

from .._errors import ParameterError
from ._common import (Progress, add_case_options, add_executor_options, add_json_option, add_vehicle_options,
                      case_from_args, check_grid_cells, emit_json, executor_from_args, figure_from_args, json_aside,
                      parse_float, parse_range, vehicle_from_args, write_figure)

__all__ = ["register", "run"]


def register(sub):
    from ._common import parse_weighting

    p = sub.add_parser("sweep", help="map an RMS response over primary/secondary weights and named network constants "
                            "(with Sperling W_z or the paper pitch index where Eq. 1 applies)",
                       description="Evaluate one output (optionally frequency weighted) on a grid of primary "
                                   "and secondary longitudinal weights (the paper's Table 5 factors) and of "
                                   "named network constants (--axis) with batched linear algebra; print the "
                                   "optimum, write the map.",
                       epilog="examples: railride sweep --primary 0:3:31 --secondary 0:3:31 (the weights' map); "
                              "railride sweep --axis b_2z:0:10000:21 --network secondary_vertical=\"parallel("
                              "spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))\" --case track --speed 120 "
                              "--output z_front_ddot --weighting sperling-vertical (a line over the inerter, the "
                              "weights 1); add --primary 0:3:16 for a map of primary weight x b_2z (docs/networks.md)")
    p.add_argument("--primary", default=None, metavar="LO:HI:N",
                   help="primary weights, LO:HI:N or a comma list (default 0:3:31; with --axis: 1, the vehicle "
                        "as given)")
    p.add_argument("--secondary", default=None, metavar="LO:HI:N",
                   help="secondary weights, LO:HI:N or a comma list (default 0:3:31; with --axis: 1)")
    p.add_argument("--axis", dest="axes", action="append", default=[], metavar="NAME:LO:HI:N",
                   help="a named network constant swept, e.g. b_2z:0:10000:21 (N values from LO to HI in the "
                        "element's SI unit, N s/m, N/m or kg) or b_2z:0,2000,4000; repeatable, the grid is "
                        "every combination; the name as in --network (inerter(b_2z = 2000.0)) and in "
                        "optimize --variables")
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

    figure_from_args(args)
    sig = getattr(args, "significance_pct", 1.0)
    if not (sig > 0 and sig < float("inf")):
        raise ParameterError(f"--significance: expected a step > 0 %, got {sig!r}")
    params = vehicle_from_args(args)
    axes = _parse_axes(args.axes, params)
    default = "1" if axes else "0:3:31"
    wp = parse_range(args.primary or default, "primary")
    ws = parse_range(args.secondary or default, "secondary")
    sizes = [wp.size, ws.size, *(v.size for v in axes.values())]
    check_grid_cells(" x ".join(("primary", "secondary", *axes)), *sizes)
    if args.out and axes and sum(n > 1 for n in sizes) > 1:
        raise ParameterError(f"--out: a sweep with --axis is drawn along one axis of several values; got "
                             f"{sum(n > 1 for n in sizes)} (sweep one, or leave out --out and use --json)")
    import math

    progress = Progress(math.prod(sizes), "sweep", enabled=not args.json)
    with executor_from_args(args) as ex:
        res = sweep(wp, ws, case=case_from_args(args), output=args.output, weighting=args.weighting,
                    executor=ex, params=params, formulation=args.formulation, progress=progress,
                    constants=axes or None)
        progress.done()
        if args.out:
            _save_plot(res, args.out, getattr(args, "significance_pct", 1.0))
        if args.json:
            d = {**res.to_dict(), "out": args.out}
            # the index map encoded by the pool's worker while this process encodes the RMS map
            emit_json(d, json_aside(ex, d, [res.index_key] if res.index_key else []))
            return 0
    from ..comfort.naming import index_label

    o = res.optimum
    key = res.index_key
    w = f" ({res.weighting}-weighted)" if res.weighting else " (unweighted)"

    def index(ri):
        return f", {index_label(key)} {ri:.4f}" if key else ""

    def n(count, word):
        return f"{count} {word}{'s' * (count != 1)}"

    units = res.constant_units
    if axes:
        grid = " x ".join([f"{wp.size} primary", f"{ws.size} secondary weight{'s' * (ws.size != 1)}",
                           *(f"{v.size} {c} [{units[c]}]" for c, v in axes.items())])
    else:
        grid = f"{wp.size} primary x {n(ws.size, 'secondary weight')}"
    print(f"{res.output}{w}, {res.case['case']} case: {n(res.evaluations, 'design')} ({grid})")
    at = ", ".join(f"{c} {o[c]:.4g}{' ' + units[c] if c in units else ''}" for c in res.axes)
    print(f"  optimum: {at}: RMS {o['rms']:.6g} {res.unit}{index(o['ride_index'])}")
    given = {"primary": 1.0, "secondary": 1.0, **{c: params.networks.constants[c] for c in axes}}
    where = [[k for k, v in enumerate(res.axes[c]) if v == given[c]] for c in res.axes]
    if all(where):
        at = tuple(k[0] for k in where)
        ref = res.rms[at]
        label = "weights 1, 1" + "".join(f", {c} {given[c]:.4g} {units[c]}" for c in axes)
        print(f"  vehicle as given ({label}): RMS {ref:.6g} {res.unit}{index(res.ride_index[at])}")
        if ref > 0:
            print(f"  gain of the optimum against it: {100 * (1 - o['rms'] / ref):.2f} % of the RMS")
    for text in res.warnings:
        print(f"  warning: {text}")
    if args.out:
        print(f"  wrote {args.out}")
    return 0


def _parse_axes(texts, params) -> dict:
    """``--axis NAME:LO:HI:N`` (or ``NAME:v1,v2,...``), repeatable -> {name: values}, checked."""
    import math

    import numpy as np

    known = params.networks.constants if params.networks is not None else {}
    axes = {}
    for text in texts:
        name, sep, rest = text.partition(":")
        name = name.strip()
        if name in ("primary", "secondary"):
            raise ParameterError(f"--axis {name}: the weights have their own options; expected --{name} LO:HI:N")
        if not sep or not name.isidentifier():
            raise ParameterError(f"--axis {text!r}: expected NAME:LO:HI:N, e.g. b_2z:0:10000:21 (a named network "
                                 f"constant and its range in SI units)")
        if name not in known:
            raise ParameterError(f"--axis {name}: not a named constant of the vehicle's networks; expected one of "
                                 f"{', '.join(known) or '(none: name one in --network, e.g. inerter(b_2z = 2000.0))'}")
        if name in axes:
            raise ParameterError(f"--axis {name}: given twice; expected each constant once")
        parts = rest.split(":")
        if len(parts) == 3:
            try:
                lo, hi, count = float(parts[0]), float(parts[1]), int(parts[2])
            except ValueError:
                raise ParameterError(f"--axis {name}: expected LO:HI:N with numbers LO, HI [SI] and an integer "
                                     f"N, got {rest!r}") from None
            if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
                raise ParameterError(f"--axis {name}: expected finite 0 <= LO < HI [SI], got {lo:g}:{hi:g}")
            if count < 2:
                raise ParameterError(f"--axis {name}: expected N >= 2 values from LO to HI, got {count}")
        values = parse_range(rest, f"--axis {name}")
        if not np.all(values >= 0):
            raise ParameterError(f"--axis {name}: expected values >= 0 [SI], got {float(values[values < 0][0]):g}")
        axes[name] = values
    return axes


def _save_plot(res, path, significance_pct=1.0):
    ax = res.plot(significance_pct=significance_pct)      # its own figure, laid out (constrained) by plotting
    write_figure(ax.figure, path)
