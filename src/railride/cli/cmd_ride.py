"""``railride ride``: RMS of an output on a random track, and the comfort index that applies."""

from __future__ import annotations

from .._errors import ParameterError
from ._choices import RIDE_METHODS
from ._common import (Progress, add_response_options, add_track_options, emit_json, figure_from_args,
                      model_from_args, track_and_speeds_from_args, write_figure)

__all__ = ["register", "run"]

def register(sub):
    from ._common import parse_weighting

    p = sub.add_parser(
        "ride", help="RMS and comfort index of an output on a random track",
        description="RMS of a (weighted) output under a stationary random track, the four wheels "
                    "combined coherently with their delays, and the comfort index that applies: "
                    "Sperling W_z (Eq. 1, 4.42*rms^0.3) for a Sperling-weighted floor acceleration, the paper "
                    "pitch index (Eq. 1 on the unweighted body pitch), the ISO 2631-1 comfort band for a "
                    "Wb/Wk/Wd-weighted RMS, else the RMS alone. Methods: 'frequency' (integral of the output PSD, any track), "
                    "'covariance' (exact Lyapunov + matrix exponentials, rational tracks: ERRI), "
                    "'pade' (delays by Pade approximants; its error against the exact method is "
                    "reported). --speeds gives a table (and a plot with --out).")
    add_track_options(p)
    p.add_argument("--output", required=True, metavar="O", help="model output, e.g. theta_c_ddot, z_front_ddot")
    p.add_argument("--weighting", metavar="W", type=parse_weighting,
                   help="frequency weighting of the output, e.g. We, Wb, sperling-vertical ('none': unweighted, default)")
    p.add_argument("--method", choices=RIDE_METHODS, default="frequency", help="computation (default frequency)")
    p.add_argument("--pade-order", type=int, default=6, metavar="N", help="Pade order for --method pade (default 6)")
    p.add_argument("--bands", action="store_true",
                   help="also give the share of the mean square in frequency bands around the modes (body "
                        "bounce and pitch, bogie modes, bending modes, the rest; by the frequency method, one "
                        "speed only); --json adds "
                        "'bands', a list of {label, f_low_hz, f_high_hz, share} whose shares sum to 1")
    add_response_options(p, "speed-sweep plot (with --speeds)")
    p.set_defaults(func=run)


def run(args):
    from ..analysis.random_response import ride_metric, speed_sweep
    from ..comfort.naming import index_label

    figure_from_args(args)
    model = model_from_args(args)
    track, speeds = track_and_speeds_from_args(args)
    kw = {"weighting": args.weighting, "method": args.method}
    if args.method == "pade":
        kw["pade_order"] = args.pade_order
    if args.bands and args.speeds is not None:
        raise ParameterError("--bands: expected one speed (--speed), got --speeds")
    if args.speeds is None:
        if args.out:
            raise ParameterError("--out: a plot needs --speeds LO:HI:N")
        r = ride_metric(model, args.output, track, speeds[0], **kw)
        bands = None
        if args.bands:
            from ..analysis.bands import band_shares

            bands = band_shares(model, args.output, track, speeds[0], weighting=args.weighting)
        if args.json:
            d = r.to_dict()
            if bands is not None:
                d["bands"] = [b.to_dict() for b in bands.bands]
            emit_json(d)
            return 0
        w = f", {r.weighting}-weighted" if r.weighting else ""
        print(f"{r.output}{w} on {r.track} at {r.speed_kmh:g} km/h ({r.method}):")
        print(f"  rms = {r.rms:.6g} {r.unit}")
        for key, val in r.indices.items():
            if key == "iso2631_comfort":
                print(f"  {index_label(key)}: {val}  (Annex C, on the weighted rms)")
            else:
                print(f"  {index_label(key)} = {val:.4f}  (4.42 rms^0.3)")
        if r.pade_relative_error is not None:
            print(f"  Pade order {args.pade_order}: relative error {r.pade_relative_error:+.3e} "
                  f"against the exact covariance method")
        if bands is not None:
            print("  share of the mean square by frequency band:")
            print("\n".join("    " + line for line in bands.table().splitlines()))
        return 0
    prog = Progress(len(speeds), "ride", enabled=not args.json)
    sweep = speed_sweep(model, args.output, track, speeds, progress=prog, **{k: v for k, v in kw.items()})
    prog.done()
    if args.out:
        import matplotlib.pyplot as plt

        from ..plotting.response_plots import plot_speed_sweep

        if sweep.index_key is not None:     # Eq. (1) is an index for this signal: a second panel
            fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6.5))
            plot_speed_sweep([sweep], ax=a1, quantity="rms")
            plot_speed_sweep([sweep], ax=a2, quantity="ride_index")
        else:
            fig, a1 = plt.subplots(figsize=(8, 4.5))
            plot_speed_sweep([sweep], ax=a1, quantity="rms")
        write_figure(fig, args.out)
    if args.json:
        d = sweep.to_dict()
        if args.out:
            d["out"] = str(args.out)
        emit_json(d)
        return 0
    w = f", {sweep.weighting}-weighted" if sweep.weighting else ""
    print(f"{sweep.output}{w} on {sweep.track} ({sweep.method})")
    d = sweep.to_dict()
    key = sweep.index_key
    # a column of the Pade approximation's relative error against the exact covariance method, if any
    pade = sweep.pade_relative_error
    ph = f"  {'Pade ' + str(args.pade_order) + ' error':>14}" if pade is not None else ""
    pe = [f"  {e:+14.3e}" for e in pade] if pade is not None else [""] * len(sweep.rms)
    if key is not None:
        head = index_label(key)
        print(f"{'speed [km/h]':>12}  {'rms [' + sweep.unit + ']':>24}  {head:>{max(10, len(head))}}{ph}")
        for s, r, ri, e in zip(sweep.speed_kmh, sweep.rms, sweep.ride_index, pe):
            print(f"{s:12.1f}  {r:24.6g}  {ri:{max(10, len(head))}.4f}{e}")
    elif "iso2631_comfort" in d:
        print(f"{'speed [km/h]':>12}  {'rms [' + sweep.unit + ']':>24}{ph}  {index_label('iso2631_comfort')}")
        for s, r, band, e in zip(sweep.speed_kmh, sweep.rms, d["iso2631_comfort"], pe):
            print(f"{s:12.1f}  {r:24.6g}{e}  {band}")
    else:
        print(f"{'speed [km/h]':>12}  {'rms [' + sweep.unit + ']':>24}{ph}")
        for s, r, e in zip(sweep.speed_kmh, sweep.rms, pe):
            print(f"{s:12.1f}  {r:24.6g}{e}")
    if args.out:
        print(f"plot: {args.out}")
    return 0
