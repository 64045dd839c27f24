"""``railride psd``: output PSDs on a random track, several designs or speeds."""

from __future__ import annotations

from ._common import (add_frequency_grid_options, add_response_options, add_track_options, designs_from_args,
                      emit_json, figure_from_args, frequency_grid_from_args, track_and_speeds_from_args,
                      write_figure)

__all__ = ["register", "run"]


def register(sub):
    from ._common import parse_weighting

    p = sub.add_parser(
        "psd", help="one-sided PSD of an output on a random track (weighted and unweighted)",
        description="""One-sided PSD [unit^2/Hz] of an output under a stationary random track, the four
            wheels combined coherently. Several designs (--compare) or speeds (--speeds) go on one
            figure; with --weighting the weighted PSD is solid and the unweighted one dashed. The RMS
            in the legend comes from the integration engine of 'railride ride'.""")
    add_track_options(p)
    p.add_argument("--output", required=True, metavar="O", help="model output, e.g. theta_c_ddot")
    p.add_argument("--weighting", metavar="W", type=parse_weighting,
                   help="frequency weighting, e.g. We ('none': unweighted, default)")
    add_frequency_grid_options(p, "plotted ")
    add_response_options(p, compare=True)
    p.set_defaults(func=run)


def run(args):
    from ..analysis.random_response import output_psd
    from ..comfort.naming import index_label

    figure_from_args(args)
    f = frequency_grid_from_args(args)
    track, speeds = track_and_speeds_from_args(args)
    designs = designs_from_args(args)
    results = []
    # the vehicle as given (no --compare, no weight changed) is labelled by speed alone; any other
    # design keeps its name beside the speed (a single --compare design too)
    as_given = not getattr(args, "compare", None) and designs[0][0] == "weights 1"
    for label, model in designs:
        for v in speeds:
            lab = label if len(speeds) == 1 else f"{v:g} km/h" if as_given else f"{label}, {v:g} km/h"
            results.append(output_psd(model, args.output, track, v, f, weighting=args.weighting, label=lab))
    if args.out:
        import matplotlib.pyplot as plt

        from ..plotting.response_plots import plot_psd

        fig, ax = plt.subplots(figsize=(8, 5))
        plot_psd(results, ax=ax)
        write_figure(fig, args.out)
    peaks = [r.peaks for r in results]
    indices = [r.indices for r in results]
    if args.json:
        emit_json({"output": args.output, "track": track.name, "weighting": args.weighting,
                   "unit": results[0].unit, "frequency_hz": f,
                   "curves": [{"label": r.label, "speed_kmh": r.speed_kmh, "rms": r.rms, **ix,
                               "peaks": [p.to_dict() for p in pk], "psd": r.psd,
                               "psd_unweighted": r.psd_unweighted}
                              for r, ix, pk in zip(results, indices, peaks)],
                   "out": args.out})
        return 0
    w = f", {args.weighting}-weighted" if args.weighting else ""
    print(f"PSD of {args.output}{w} on {track.name} ({f[0]:g}-{f[-1]:g} Hz)")
    for r, ix, pk in zip(results, indices, peaks):
        extra = "".join(f"; {index_label(k)} {v:.4f}" if isinstance(v, float) else f"; {index_label(k)}: {v}"
                        for k, v in ix.items())
        if pk:
            where = ", ".join(f"{p.magnitude:.4g} at {p.frequency_hz:.3g} Hz" for p in pk)
            pks = f"PSD peaks [({r.unit})^2/Hz] {where}"
        else:
            pks = "no interior PSD peak in the grid"
        print(f"  {r.label}: rms {r.rms:.6g} {r.unit}{extra}; {pks}")
    if args.out:
        print(f"figure: {args.out}")
    return 0
