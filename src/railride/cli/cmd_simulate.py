"""``railride simulate``: time response from rest to a wheel input."""

from ._choices import WHEEL_INPUTS
from ._common import (add_json_option, add_vehicle_options, check_figure_path, check_output_path,
                      emit_json, model_from_args, parse_float, parse_seed, parse_weighting)

#: ``--weighting`` not given: no comfort metrics (``none`` means unweighted metrics).
_NOT_REQUESTED = False


def register(sub):
    p = sub.add_parser("simulate", help="time response from rest of every acceleration to a wheel input",
                       description="Simulate the half-vehicle from rest (exact discretization, first-order hold, "
                                   "wheel-velocity input form) and write t [s] and one column per acceleration "
                                   "output to a CSV.")
    p.add_argument("--case", dest="case", choices=["sine", "track"], default="sine",
                   help="excitation: 'sine' on one wheel (default), or 'track': a random profile of --track at "
                        "--speed under all four wheels, faded in over 2 s")
    p.add_argument("--track", default="erri-low", help="track spectrum for --case track (default erri-low)")
    p.add_argument("--speed", dest="speed_kmh", type=parse_float, default=120.0, metavar="KMH",
                   help="speed for --case track [km/h] (default 120)")
    p.add_argument("--seed", type=parse_seed, default=0, help="random seed of the track profile (default 0)")
    p.add_argument("--frequency", dest="frequency_hz", type=parse_float, default=1.0, metavar="HZ",
                   help="sine frequency [Hz] (default 1: the paper's '2 pi' read as rad/s; 6.2832 for the literal reading)")
    p.add_argument("--amplitude", type=parse_float, default=0.01, metavar="M", help="sine amplitude [m] (default 0.01)")
    p.add_argument("--wheel", choices=WHEEL_INPUTS, default="z_w1", help="excited wheel input (default z_w1)")
    p.add_argument("--duration", dest="duration_s", type=parse_float, default=20.0, metavar="S",
                   help="simulated time [s] (default 20)")
    p.add_argument("--fs", dest="fs_hz", type=parse_float, default=1000.0, metavar="HZ",
                   help="sampling rate [Hz] (default 1000; at least 20 times the sine frequency)")
    p.add_argument("--csv", required=True, metavar="OUT.csv", help="output CSV (data, not a figure)")
    p.add_argument("--out", dest="out", metavar="FIG.png",
                   help="also plot the accelerations (png, pdf or svg)")
    p.add_argument("--weighting", metavar="W", type=parse_weighting, default=_NOT_REQUESTED,
                   help="also evaluate every translational car-body and floor acceleration as a record: weighted RMS, VDV, MTVV, "
                        "peak, crest factor, Sperling W_z, ISO 2631-1 checks (e.g. Wb, Wk, sperling-vertical; "
                        "'none': unweighted)")
    p.add_argument("--start", dest="start_s", type=parse_float, default=None, metavar="S",
                   help="with --weighting: evaluate from this time [s] (default: 2 for --case track, the fade-in; "
                        "0 for sine)")
    add_vehicle_options(p)
    add_json_option(p)
    p.set_defaults(func=run)


def _check_comfort_options(args):
    """Refuse a bad --weighting/--start before any work; returns the start time [s] or None."""
    from .._errors import ParameterError, RailrideError

    if args.weighting is _NOT_REQUESTED:
        if args.start_s is not None:
            raise ParameterError("--start: only with --weighting (the comfort metrics it starts)")
        return None
    from ..analysis.time_simulation import TRACK_RAMP_S
    from ..comfort.digital import minimum_sampling_rate

    # the evaluation weights by --weighting and, for Sperling's W_z, by sperling-vertical
    try:
        own = minimum_sampling_rate(args.weighting) if args.weighting is not None else 0.0
    except RailrideError as exc:  # "weighting: unknown name ..." -> the user's flag
        raise ParameterError(f"--{exc}") from None
    sperling = minimum_sampling_rate("sperling-vertical")
    if args.fs_hz < max(own, sperling):
        why = "" if own >= sperling else " (for Sperling's W_z of the record)"
        raise ParameterError(f"--fs {args.fs_hz:g}: --weighting {args.weighting or 'none'} needs at least "
                             f"{max(own, sperling):g} Hz{why}")
    start = args.start_s if args.start_s is not None else (TRACK_RAMP_S if args.case == "track" else 0.0)
    if not 0.0 <= start <= args.duration_s - 1.0:
        raise ParameterError(f"--start {start:g}: expected 0 <= S <= --duration - 1 = {args.duration_s - 1.0:g} s "
                             f"(the metrics need at least 1 s of record)")
    return start


def run(args):
    from ..analysis.time_simulation import (ACCELERATION_OUTPUTS, TRACK_RAMP_S, check_sampling, simulate,
                                            sine_input, time_vector, track_input)
    from ._common import atomic_outputs

    check_output_path(args.csv, "--csv")
    targets = [(args.csv, "--csv")]
    if args.out:
        check_figure_path(args.out, "--out")
        targets.append((args.out, "--out"))
    start_s = _check_comfort_options(args)
    # every output is staged beside its target before the work and committed together at the end
    with atomic_outputs(targets) as tmps:
        model = model_from_args(args)
        t = time_vector(args.duration_s, args.fs_hz)
        if args.case == "sine":
            check_sampling(args.fs_hz, args.frequency_hz)
            z, v = sine_input(t, args.amplitude, args.frequency_hz)
            res = simulate(model, t, {args.wheel: z}, {args.wheel: v}, outputs=ACCELERATION_OUTPUTS)
            title = f"sine {args.amplitude} m at {args.frequency_hz:g} Hz on {args.wheel}"
        else:
            from ..track.spectra import load_track

            wheels = track_input(model.params, load_track(args.track), args.speed_kmh, t, seed=args.seed)
            res = simulate(model, t, wheels, outputs=ACCELERATION_OUTPUTS)
            title = f"track {args.track} at {args.speed_kmh:g} km/h (seed {args.seed})"
        # inside the atomic block: a failing evaluation commits no file
        from ..comfort.naming import axis_weighting

        axis = {o: axis_weighting(args.weighting, o) for o in res.comfort_outputs} if start_s is not None else {}
        comfort = {o: res.evaluate(o, w, start_s) for o, (w, _) in axis.items()}
        notes = [n for _, n in axis.values() if n]
        if args.case == "sine":        # the exact steady state: A |H(f)| from the frequency response
            fr = model.frequency_response([args.frequency_hz], inputs=[args.wheel], outputs=list(res.outputs))
            steady = {o: args.amplitude * abs(complex(fr(o, args.wheel)[0])) for o in res.outputs}
        max_from = start_s if start_s is not None else (TRACK_RAMP_S if args.case == "track" else 0.0)
        res.to_csv(tmps[0])
        if args.out:
            from ..plotting.response_plots import save_figure

            axes = res.plot(names=[o for o in ACCELERATION_OUTPUTS[:9]])
            fig = axes[0].figure
            fig.suptitle(title)
            fig.tight_layout()
            save_figure(fig, tmps[1])
    summary = {"csv": args.csv, "out": args.out, "samples": int(t.size), "duration_s": args.duration_s,
               "fs_hz": args.fs_hz, "case": args.case, "formulation": model.formulation,
               **({"frequency_hz": args.frequency_hz, "amplitude": args.amplitude, "wheel": args.wheel}
                  if args.case == "sine" else
                  {"track": args.track, "speed_kmh": args.speed_kmh, "seed": args.seed}),
               "max_abs_from_s": max_from, "max_abs": {o: res.max_abs(o, max_from) for o in res.outputs}}
    if args.case == "sine":
        summary["steady_state_amplitude"] = steady
    if start_s is not None:
        summary["comfort"] = {"weighting": args.weighting or "none", "start_s": start_s,
                              "outputs": {o: e.to_dict() for o, e in comfort.items()}, "notes": notes}
    if args.json:
        emit_json(summary)
    else:
        print(f"wrote {args.csv} ({t.size} samples, {len(res.outputs)} outputs)" + (f" and {args.out}" if args.out else ""))
        if args.case == "sine":
            print(f"steady-state amplitude A |H(f)| at {args.frequency_hz:g} Hz (from the frequency response; "
                  f"the CSV starts from rest, with its start-up transient):")
            for o in res.outputs:
                print(f"  {o} = {steady[o]:.5g} {res.units[res.outputs.index(o)]}")
        else:
            what = "after the fade-in" if start_s is None else "the evaluation start"
            print(f"max |y| from t = {max_from:g} s ({what}):")
            for o in res.outputs:
                print(f"  max |{o}| = {summary['max_abs'][o]:.5g} {res.units[res.outputs.index(o)]}")
        if comfort:
            print(f"comfort, {args.weighting or 'unweighted'}, from t = {start_s:g} s "
                  f"(weighted RMS and MTVV [m/s^2], VDV [m/s^1.75]):")
            print(f"  {'output':<14} {'weighting':<17} {'rms':>9} {'vdv':>9} {'mtvv':>9} {'peak':>9} {'crest':>6}  "
                  f"comfort")
            for o, e in comfort.items():
                print(f"  {o:<14} {e.weighting:<17} {e.rms:9.4g} {e.vdv:9.4g} {e.mtvv:9.4g} {e.peak:9.4g} "
                      f"{e.crest_factor:6.3g}  {e.comfort}")
            for n in notes:
                print(f"  note: {n}")
            for o, e in comfort.items():
                for w in e.warnings:
                    print(f"  note ({o}): {w}")
    return 0
