"""``railride bode``: transmissibility from a wheel input or the track."""

from __future__ import annotations

from .._errors import TrackError
from ._common import (add_frequency_grid_options, add_response_options, designs_from_args, emit_json,
                      figure_from_args, frequency_grid_from_args, parse_float, write_figure)

__all__ = ["register", "run"]


def register(sub):
    from ._choices import WHEEL_INPUTS
    from ._common import parse_weighting

    p = sub.add_parser(
        "bode", help="magnitude and phase from a wheel input (or the coherent track) to an output",
        description="""Frequency response (exact direct solve) from one wheel input, or from the coherent
            four-wheel track input at --speed (sum_i H_i exp(-j w tau_i)), to an output; several designs
            (--compare) on one figure; the modes are marked at their undamped natural frequencies
            (dotted) and damped frequencies (ticks).""")
    p.add_argument("--wheel", dest="input", default="z_w1", metavar="I",
                   choices=(*WHEEL_INPUTS, "track"),
                   help="excited wheel z_w1..z_w4, x_w1..x_w4, or 'track' (default z_w1)")
    p.add_argument("--output", required=True, metavar="O", help="model output, e.g. theta_c_ddot")
    p.add_argument("--speed", type=parse_float, metavar="KMH", help="speed for --wheel track [km/h]")
    p.add_argument("--weighting", metavar="W", type=parse_weighting,
                   help="multiply a frequency weighting onto the output ('none': unweighted, default)")
    add_frequency_grid_options(p)
    add_response_options(p, compare=True)
    p.set_defaults(func=run)


def run(args):
    from ..analysis.frequency_response import transmissibility

    figure_from_args(args)
    f = frequency_grid_from_args(args)
    if args.input == "track" and args.speed is None:
        raise TrackError("--speed: --wheel track needs a speed > 0 km/h")
    results = [transmissibility(model, args.output, args.input, f,
                                speed_kmh=args.speed if args.input == "track" else None,
                                weighting=args.weighting, label=label)
               for label, model in designs_from_args(args)]
    if args.out:
        from ..plotting.response_plots import plot_bode

        write_figure(plot_bode(results)["figure"], args.out)
    peaks = [[p.to_dict() for p in r.peaks] for r in results]
    if args.json:
        emit_json({"input": args.input, "output": args.output, "speed_kmh": results[0].speed_kmh,
                   "weighting": args.weighting, "unit": results[0].unit, "frequency_hz": f,
                   "peaks": peaks[0],
                   "designs": [{"label": r.label, "magnitude": r.magnitude, "phase_deg": r.phase_deg,
                                "modes": r.modes, "peaks": pk} for r, pk in zip(results, peaks)],
                   "out": args.out})
        return 0
    sp = f" at {args.speed:g} km/h" if args.input == "track" else ""
    print(f"{args.input} -> {args.output}{sp}  [{results[0].unit} / m]")
    for r, pk in zip(results, peaks):
        modes = ", ".join(f"{m['frequency_hz']:.3g} Hz ({m['dominant_dof']}, zeta {m['damping_ratio']:.2f})"
                          for m in r.modes)
        if pk:
            res = "resonance peaks |H| " + ", ".join(f"{p['magnitude']:.4g} at {p['frequency_hz']:.3g} Hz"
                                                      for p in pk)
        else:
            res = f"no interior peak of |H| in {f[0]:g}-{f[-1]:g} Hz"
        print(f"  {r.label}: {res}; modes: {modes}")
    if args.out:
        print(f"figure: {args.out}")
    return 0
