"""``railride weighting NAME``: magnitude and phase of a frequency weighting."""

from __future__ import annotations

import math

from .._errors import ParameterError
from ..comfort.weighting_sets import WEIGHTING_PARAMETERS
from ._common import add_json_option, emit_json, parse_float

__all__ = ["register", "handler"]

#: Frequencies the command accepts. [Hz]
FREQ_RANGE_HZ = (1e-9, 1e9)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "weighting",
        help="magnitude and phase of a frequency weighting (ISO 2631-1/8041, EN 12299, Sperling)",
        description="Magnitude and phase of a human-vibration frequency weighting. "
                    f"Names: {', '.join(WEIGHTING_PARAMETERS)}. Default frequencies: the nominal "
                    "one-third-octave bands 0.1-400 Hz.")
    p.add_argument("name", metavar="NAME", help="weighting name")
    p.add_argument("--frequency", metavar="F", nargs="+", type=parse_float, dest="frequency_hz",
                   help="frequencies in Hz (default: one-third-octave bands 0.1-400 Hz)")
    add_json_option(p)
    p.set_defaults(func=handler)


def handler(args) -> int:
    import numpy as np

    from ..comfort.filters import third_octave_frequencies, weighting_parameters, weighting_response

    params = weighting_parameters(args.name)          # WeightingError lists the valid names
    if args.frequency_hz is None:
        f = third_octave_frequencies(0.1, 400.0)
    else:
        f = np.asarray(args.frequency_hz, dtype=float)
        bad = [v for v in f if not (math.isfinite(v) and v > 0)]
        if bad:
            raise ParameterError(f"--frequency: got {float(bad[0]):g}; expected finite frequencies > 0 [Hz]")
        bad = [v for v in f if not (FREQ_RANGE_HZ[0] <= v <= FREQ_RANGE_HZ[1])]
        if bad:
            raise ParameterError(f"--frequency: got {float(bad[0]):g} Hz; expected {FREQ_RANGE_HZ[0]:g} to "
                                 f"{FREQ_RANGE_HZ[1]:g} Hz (beyond, the magnitude underflows double precision)")
    h = weighting_response(params.name, f)
    mag = np.abs(h)
    phase = np.angle(h, deg=True)
    if args.json:
        emit_json({"name": params.name, "frequency_hz": f, "magnitude": mag, "phase_deg": phase})
        return 0
    print(f"weighting {params.name}: {params.description}")
    print(f"{'frequency_hz':>12} {'magnitude':>12} {'dB':>9} {'phase_deg':>10}")
    for fi, mi, pi in zip(f, mag, phase):
        db = 20 * math.log10(mi) if mi > 0 else -math.inf
        print(f"{fi:12.4g} {mi:12.5g} {db:9.3f} {pi:10.2f}")
    return 0
