"""``railride ride``: RMS of an output on a random track, and the comfort index that applies.

Also holds the track and design options shared with ``railride psd`` and
``railride bode``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._errors import ParameterError, TrackError
from ..vehicle.parameters import WEIGHT_NAMES
from ._common import (Progress, add_json_option, add_vehicle_options, atomic_output, base_vehicle_from_args, check_figure_path,
                      emit_json, model_from_args, parse_float, parse_range, weights_from_args)
from ._choices import RIDE_METHODS

if TYPE_CHECKING:  # the numerical stack is imported when a command runs, not for --help
    from ..vehicle.model import HalfVehicle

__all__ = ["register", "run", "add_track_options", "track_from_args", "designs_from_args",
           "parse_design", "speeds_from_args"]

_ALIASES = {"k1x": "k_1x", "c1x": "c_1x", "k2x": "k_2x", "c2x": "c_2x"}


def add_track_options(p, speeds: bool = True) -> None:
    """Add --track, --speed [--speeds], --max-wavelength and table units."""
    from ._common import parse_speeds

    p.add_argument("--track", required=True, metavar="T",
                   help="erri-low, erri-high, fra-1..fra-6, or a CSV table (wavenumber, PSD) whose "
                        "header declares units, e.g. 'wavenumber [rad/m],psd [m^2/(rad/m)]'")
    p.add_argument("--speed", type=parse_float, metavar="KMH", help="vehicle speed [km/h]")
    if speeds:
        p.add_argument("--speeds", metavar="LO:HI:N|KMH,KMH,...", type=parse_speeds,
                       help="several speeds [km/h]: LO:HI:N or a comma list")
    p.add_argument("--max-wavelength", type=parse_float, metavar="M", dest="max_wavelength_m",
                   help="long-wavelength cut-off of the spectrum [m] (FRA default 100 m)")
    p.add_argument("--wavenumber-unit", choices=("rad/m", "1/m"), help="unit of a CSV table's column 1")
    p.add_argument("--psd-unit", metavar="UNIT", help="unit of a CSV table's column 2, e.g. 'm^2/(rad/m)'")


def add_design_options(p) -> None:
    """Add --compare (several designs on one figure)."""
    p.add_argument("--compare", nargs="+", metavar="SPEC",
                   help="designs to compare, each 'primary=0,secondary=0' style (weights over the "
                        "vehicle and the weight flags); keys: " + ", ".join(WEIGHT_NAMES))


def track_from_args(args):
    from ..track.spectra import load_track

    return load_track(args.track, max_wavelength_m=getattr(args, "max_wavelength_m", None),
                      wavenumber_unit=getattr(args, "wavenumber_unit", None),
                      psd_unit=getattr(args, "psd_unit", None))


def parse_design(text: str) -> dict[str, float]:
    """Parse ``"primary=0,secondary=1.5"`` into weights for ``scaled()``."""
    out = {}
    for part in (s.strip() for s in str(text).split(",")):
        if not part:
            continue
        key, sep, val = part.partition("=")
        key = _ALIASES.get(key.strip(), key.strip())
        if not sep or key not in WEIGHT_NAMES:
            raise ParameterError(f"--compare {text!r}: expected key=value pairs with keys in "
                                 f"{', '.join(WEIGHT_NAMES)}, got {part!r}")
        try:
            out[key] = float(val)
        except ValueError:
            raise ParameterError(f"--compare {text!r}: {key} expected a number, got {val!r}") from None
    if not out:
        raise ParameterError(f"--compare {text!r}: expected at least one key=value pair")
    return out


def designs_from_args(args) -> list[tuple[str, HalfVehicle]]:
    """(label, model) per design: the flags' design, or each --compare spec."""
    from ..vehicle.model import HalfVehicle

    base = base_vehicle_from_args(args)
    flags = weights_from_args(args)
    specs = getattr(args, "compare", None)
    if not specs:
        changed = {k: v for k, v in flags.items() if v != 1.0}
        label = ",".join(f"{k}={v:g}" for k, v in changed.items()) or "weights 1"
        return [(label, HalfVehicle(base.scaled(**flags), args.formulation))]
    out = []
    for spec in specs:
        w = dict(flags)
        w.update(parse_design(spec))
        out.append((spec, HalfVehicle(base.scaled(**w), args.formulation)))
    return out


def speeds_from_args(args, required: bool = True):
    """The list of speeds of --speed / --speeds (exactly one of them)."""
    sp = getattr(args, "speeds", None)
    if args.speed is not None and sp is not None:
        raise ParameterError("--speed, --speeds: expected one of them, got both")
    if sp is not None:
        return list(parse_range(sp, "--speeds"))
    if args.speed is None:
        if required:
            raise TrackError("--speed: expected a speed > 0 km/h (or --speeds LO:HI:N)")
        return []
    return [args.speed]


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
    p.add_argument("--out", metavar="FILE.png|.pdf", help="speed-sweep plot (with --speeds)")
    add_vehicle_options(p)
    add_json_option(p)
    p.set_defaults(func=run)


def run(args):
    from ..analysis.random_response import ride_metric, speed_sweep
    from ..comfort.naming import index_label

    if args.out:
        check_figure_path(args.out, "--out")
    model = model_from_args(args)
    track = track_from_args(args)
    speeds = speeds_from_args(args)
    kw = {"weighting": args.weighting, "method": args.method}
    if args.method == "pade":
        kw["pade_order"] = args.pade_order
    if args.speeds is None:
        if args.out:
            raise ParameterError("--out: a plot needs --speeds LO:HI:N")
        r = ride_metric(model, args.output, track, speeds[0], **kw)
        if args.json:
            emit_json(r.to_dict())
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
        return 0
    prog = Progress(len(speeds), "ride", enabled=not args.json)
    sweep = speed_sweep(model, args.output, track, speeds, progress=prog, **{k: v for k, v in kw.items()})
    prog.done()
    if args.out:
        from ..plotting.response_plots import plot_speed_sweep, save_figure
        import matplotlib.pyplot as plt

        with atomic_output(args.out) as tmp:
            if sweep.index_key is not None:     # Eq. (1) is an index for this signal: a second panel
                fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6.5))
                plot_speed_sweep([sweep], ax=a1, quantity="rms")
                plot_speed_sweep([sweep], ax=a2, quantity="ride_index")
            else:
                fig, a1 = plt.subplots(figsize=(8, 4.5))
                plot_speed_sweep([sweep], ax=a1, quantity="rms")
            save_figure(fig, tmp)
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
    if key is not None:
        head = index_label(key)
        print(f"{'speed [km/h]':>12}  {'rms [' + sweep.unit + ']':>24}  {head:>{max(10, len(head))}}")
        for s, r, ri in zip(sweep.speed_kmh, sweep.rms, sweep.ride_index):
            print(f"{s:12.1f}  {r:24.6g}  {ri:{max(10, len(head))}.4f}")
    elif "iso2631_comfort" in d:
        print(f"{'speed [km/h]':>12}  {'rms [' + sweep.unit + ']':>24}  {index_label('iso2631_comfort')}")
        for s, r, band in zip(sweep.speed_kmh, sweep.rms, d["iso2631_comfort"]):
            print(f"{s:12.1f}  {r:24.6g}  {band}")
    else:
        print(f"{'speed [km/h]':>12}  {'rms [' + sweep.unit + ']':>24}")
        for s, r in zip(sweep.speed_kmh, sweep.rms):
            print(f"{s:12.1f}  {r:24.6g}")
    if args.out:
        print(f"plot: {args.out}")
    return 0
