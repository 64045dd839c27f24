"""The options of the subcommands and their readers, and the output helpers.

One module: every option group more than one command takes (the vehicle,
the frequency grid, the track and speeds, the designs to compare, the
excitation case, the executor, ``--out``/``--json``) with the function that
reads it back from the parsed arguments, the argparse value types, and the
output helpers (JSON with provenance, atomic files, the figure writer, the
progress bar). Commands never import each other.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from typing import TYPE_CHECKING

from .._atomic import atomic_outputs, atomic_path
from .._errors import ParameterError, TrackError
from .._limits import MAX_GRID_CELLS, MAX_POINTS, check_count
from .._progress import Progress
from .._textio import shorten
from ..vehicle.parameters import DEFAULT_PARAMETER_SET, PARAMETER_SETS, WEIGHT_NAMES, VehicleParameters
from ._choices import CASES, FORMULATIONS, WHEEL_INPUTS

if TYPE_CHECKING:  # the numerical stack is imported when a command runs, not for --help
    import numpy as np

    from ..vehicle.model import HalfVehicle

__all__ = [
    "add_vehicle_options", "add_json_option", "vehicle_from_args", "model_from_args",
    "weights_from_args", "parameter_set_from_args", "emit_json", "json_text", "to_jsonable", "Progress", "atomic_output",
    "parse_range", "parse_float", "check_output_path", "check_figure_path", "FIGURE_FORMATS",
    "add_frequency_grid_options", "frequency_grid_from_args", "atomic_outputs", "parse_count", "parse_seed",
    "check_grid_cells", "base_vehicle_from_args", "parse_weighting", "parse_speeds", "provenance",
    "add_track_options", "track_from_args", "add_design_options", "parse_design", "designs_from_args",
    "speeds_from_args", "track_and_speeds_from_args", "add_response_options", "figure_from_args",
    "write_figure", "add_case_options", "case_from_args", "add_executor_options", "executor_from_args",
]


def add_frequency_grid_options(parser, what: str = "") -> None:
    """``--fmin``, ``--fmax``, ``--points``: a log-spaced frequency grid [Hz] (default the library's)."""
    from .._defaults import DEFAULTS

    lo, hi, n = DEFAULTS["frequency_grid_hz"]
    parser.add_argument("--fmin", type=parse_float, default=lo, help=f"lowest {what}frequency [Hz] (default {lo:g})")
    parser.add_argument("--fmax", type=parse_float, default=hi, help=f"highest {what}frequency [Hz] (default {hi:g})")
    parser.add_argument("--points", type=parse_count, default=n, help=f"log-spaced frequencies (default {n})")


def frequency_grid_from_args(args) -> np.ndarray:
    """The grid of :func:`add_frequency_grid_options`, checked. [Hz]"""
    import numpy as np

    if not (np.isfinite(args.fmin) and np.isfinite(args.fmax) and 0 < args.fmin < args.fmax):
        raise ParameterError(f"--fmin, --fmax: expected 0 < fmin < fmax, got {args.fmin:g}, {args.fmax:g}")
    check_count("--points", args.points, MAX_POINTS, "frequencies", minimum=2)
    return np.geomspace(args.fmin, args.fmax, args.points)

#: Figure file formats the commands write.
FIGURE_FORMATS = ("png", "pdf", "svg")


def check_output_path(path, flag: str = "--out") -> Path:
    """Refuse an output path whose directory does not exist (before any work)."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise ParameterError(f"{flag} {str(path)!r}: directory {str(parent)!r} does not exist")
    return path


def check_figure_path(path, flag: str = "--out") -> str:
    """Refuse a figure path with an unknown format or a missing directory; return the format."""
    fmt = Path(path).suffix.lower().lstrip(".")
    if fmt not in FIGURE_FORMATS:
        raise ParameterError(f"{flag} {str(path)!r}: expected a .png, .pdf or .svg file name")
    check_output_path(path, flag)
    return fmt


def write_figure(fig, path, flag: str = "--out") -> None:
    """Write ``fig`` to ``path`` atomically and close it: the commands' one figure writer.

    The format comes from the suffix (:func:`check_figure_path`); the file is
    written by :func:`railride.plotting.response_plots.save_figure`. A failure
    leaves no file at ``path``.
    """
    from ..plotting.response_plots import save_figure

    check_figure_path(path, flag)
    with atomic_output(path, label=flag) as tmp:
        save_figure(fig, tmp)

_WEIGHT_FLAGS = (("primary", "primary"), ("secondary", "secondary"),
                 ("k1x", "k_1x"), ("c1x", "c_1x"), ("k2x", "k_2x"), ("c2x", "c_2x"))


class _ArgumentError(argparse.ArgumentTypeError, ValueError):
    """A bad option value; argparse prints its message as is."""


def parse_float(text: str) -> float:
    """argparse type: any text ``float()`` accepts.

    Only finite numbers: ``"inf"`` and ``"nan"`` are refused here (an
    option that takes an infinite value has its own type, e.g.
    :func:`parse_wavelength`).

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If ``text`` is not a number (argparse turns it into a usage error).
    """
    try:
        value = float(text)
    except ValueError:
        raise _ArgumentError(f"expected a number, got {shorten(text)}") from None
    if not math.isfinite(value):
        raise _ArgumentError(f"expected a finite number, got {shorten(text)}")
    return value


def parse_wavelength(text: str) -> float:
    """argparse type: a wavelength [m], a finite number or ``inf`` (no cut-off); its sign is checked where used."""
    if str(text).strip().lower() in ("inf", "+inf", "infinity", "+infinity"):
        return math.inf
    return parse_float(text)


def parse_weighting(text: str):
    """argparse type: a weighting name, or ``none`` (any case) for unweighted -> None.

    The name itself is checked where it is used (the message lists the
    valid names).
    """
    text = str(text).strip()
    return None if text.lower() == "none" else text


def parse_speeds(text: str) -> str:
    """argparse type: speeds [km/h] as ``LO:HI:N`` or a comma list -> a canonical comma list.

    Every command's ``--speeds`` takes the same grammar; the value is
    returned as a comma list of the speeds (``repr`` of each float, so no
    precision is lost) for the commands that split it.
    """
    try:
        values = parse_range(str(text), "--speeds")
    except ParameterError as exc:
        raise _ArgumentError(str(exc).removeprefix("--speeds: ")) from None
    return ",".join(repr(float(v)) for v in values)


def parse_count(text: str) -> int:
    """argparse type: a whole number (the range is checked where it is used)."""
    try:
        return int(text)
    except ValueError:
        raise _ArgumentError(f"expected a whole number, got {shorten(text)}") from None


def parse_seed(text: str) -> int:
    """argparse type: a random seed, a whole number >= 0."""
    n = parse_count(text)
    if n < 0:
        raise _ArgumentError(f"expected a seed >= 0, got {shorten(text)}")
    return n


def check_grid_cells(label: str, *sizes) -> None:
    """Refuse a grid whose number of cells (product of ``sizes``) exceeds the limit."""
    total = 1
    for n in sizes:
        total *= int(n)
    check_count(label, total, MAX_GRID_CELLS, "grid cells")


def add_vehicle_options(parser, formulation: bool = True, weights: bool = True) -> None:
    """Add ``--vehicle``, ``--formulation``, the bending flags and the weight flags."""
    parser.add_argument("--vehicle", metavar="FILE.toml",
                        help="vehicle parameters (TOML, SI units); default Table 2 of the paper")
    parser.add_argument("--parameter-set", dest="parameter_set", choices=tuple(PARAMETER_SETS), default=None,
                        help="named vehicle parameter set instead of --vehicle: 'table2' (the paper's Table 2 "
                             "as printed, default) or 'cited-source' (Table 2's source as quoted in public "
                             "code: vertical stages swapped, car body 41,750 kg)")
    if formulation:
        parser.add_argument("--formulation", choices=FORMULATIONS, default="lagrange",
                            help="equations: 'lagrange' (energy, default) or 'paper' (Eqs. 2-10 as printed)")
    _add_bending_options(parser)
    parser.add_argument("--network", metavar="GROUP=EXPR", action="append", dest="network", default=None,
                        help="force law of an element group (repeatable): GROUP one of secondary_vertical, "
                             "primary_vertical, secondary_longitudinal, primary_longitudinal; EXPR of spring(X), "
                             "damper(X), inerter(X), parallel(...), series(...), e.g. secondary_vertical="
                             "'parallel(spring(k_2z), damper(c_2z), inerter(2000.0))' (docs/networks.md)")
    if weights:
        g = parser.add_argument_group("longitudinal weights (the paper's Table 5)")
        for flag, name in _WEIGHT_FLAGS:
            g.add_argument(f"--{flag}", dest=f"w_{name}", metavar="W", type=parse_float, default=1.0,
                           help=f"weight on {'k_1x and c_1x' if flag == 'primary' else 'k_2x and c_2x' if flag == 'secondary' else name} (default 1)")


def add_json_option(parser) -> None:
    parser.add_argument("--json", action="store_true",
                        help="print exactly one JSON object on stdout and nothing else")


def weights_from_args(args) -> dict[str, float]:
    return {name: getattr(args, f"w_{name}", 1.0) for _, name in _WEIGHT_FLAGS}


def parameter_set_from_args(args) -> str | None:
    """Name of the parameter set in use: ``--parameter-set``, ``None`` with ``--vehicle``, else the default.

    Raises
    ------
    ParameterError
        If ``--vehicle`` and ``--parameter-set`` are both given.
    """
    path, name = getattr(args, "vehicle", None), getattr(args, "parameter_set", None)
    if path and name:
        raise ParameterError(f"--parameter-set {name!r}: cannot be combined with --vehicle {path!r}; "
                             "expected one of them")
    if path:
        return None
    return name or DEFAULT_PARAMETER_SET


def car_body_flag(args) -> str:
    """The option that gave the vehicle its car body, as the user wrote it (for a refusal)."""
    if getattr(args, "bending", None) is not None:
        return "--bending"
    if getattr(args, "mode_shapes", None) is not None:
        return "--mode-shapes"
    return f"--vehicle {getattr(args, 'vehicle', None)!r} [car_body]"


def vehicle_from_args(args) -> VehicleParameters:
    """The vehicle of ``--vehicle`` or ``--parameter-set`` (default Table 2) with the bending flags and weights."""
    return base_vehicle_from_args(args).scaled(**weights_from_args(args))


def base_vehicle_from_args(args) -> VehicleParameters:
    """The vehicle of ``--vehicle`` or ``--parameter-set`` (default Table 2) with the bending flags, no weights."""
    path = getattr(args, "vehicle", None)
    name = parameter_set_from_args(args)
    import warnings

    with warnings.catch_warnings(record=True) as caught:      # the mode-shape checks, as warning lines
        warnings.simplefilter("always", UserWarning)
        params = _apply_bending_args(VehicleParameters.from_toml(path) if path else
                                     VehicleParameters.from_parameter_set(name), args)
        params = _apply_network_args(params, args)
    for w in caught:
        if issubclass(w.category, UserWarning):
            warning_line(getattr(args, "command", "") or "", w.message)
    return params


def warning_line(command: str, message) -> None:
    """Print ``railride COMMAND: warning: MESSAGE`` on stderr, once per run (the same text is not repeated).

    The console script prints every ``UserWarning`` it does not silence this
    way (:func:`railride.cli.main`); the vehicle's own checks, caught where
    the vehicle is built, too, so that a check met again later (the model
    validates its car body once more) is not printed twice.
    """
    text = f"railride {command}: warning: {message}".replace("  ", " ")
    if text not in _WARNED:
        _WARNED.add(text)
        print(text, file=sys.stderr)


#: Warning lines already printed in this run (provenance builds the vehicle a second time).
_WARNED: set = set()


def forget_warnings() -> None:
    """Start a run's record of printed warning lines afresh (:func:`railride.cli.main` may run several times)."""
    _WARNED.clear()


def _apply_network_args(params: VehicleParameters, args) -> VehicleParameters:
    """The ``--network GROUP=EXPR`` options over the vehicle's own ``[networks]``."""
    from ..vehicle.networks import Networks

    given = getattr(args, "network", None)
    if not given:
        return params
    table = {}
    for item in given:
        group, eq, expr = str(item).partition("=")
        if not eq:
            raise ParameterError(f"--network {item!r}: expected GROUP=EXPR, e.g. "
                                 f"secondary_vertical='parallel(spring(k_2z), damper(c_2z), inerter(2000.0))'")
        if group.strip() in table:
            raise ParameterError(f"--network {item!r}: group {group.strip()} given twice; expected each group once")
        table[group.strip()] = expr.strip()
    base = params.networks if params.networks is not None else Networks()
    return params.replace(networks=base.updated(table))


# ------------------------------------------------------ flexible car body
def _add_bending_options(parser) -> None:
    g = parser.add_argument_group("flexible car body (vertical bending modes; formulation 'lagrange')")
    g.add_argument("--bending", metavar="HZ[,HZ...]",
                   help="bending frequencies of the free car body [Hz], one per mode (uniform beam "
                        "shapes unless --mode-shapes); replaces a vehicle file's [car_body] frequencies")
    g.add_argument("--bending-damping", metavar="Z[,Z...]", dest="bending_damping",
                   help="modal damping ratios [-], one for all modes or one per mode (default 0.02)")
    g.add_argument("--mode-shapes", metavar="FILE.csv", dest="mode_shapes",
                   help="FE mode shapes: xi [m] from the body centre (positive towards bogie 1), then one "
                        "column per mode, unit modal mass [1/sqrt(kg)]")


def _number_list(text, flag):
    from .._limits import MAX_BENDING_MODES
    from .._textio import parse_number

    check_count(flag, str(text).count(",") + 1, MAX_BENDING_MODES, "values")
    try:
        values = [parse_number(v) for v in str(text).split(",")]
    except ValueError:
        raise ParameterError(f"{flag}: expected a number or a comma list of numbers, got {text!r}") from None
    return values


def _apply_bending_args(params: VehicleParameters, args) -> VehicleParameters:
    from ..vehicle.car_body import (DEFAULT_BENDING_DAMPING, CarBody, check_bending_damping,
                                    check_bending_frequencies, read_mode_shapes)

    freq, damp, shapes = (getattr(args, n, None) for n in ("bending", "bending_damping", "mode_shapes"))
    if freq is None and damp is None and shapes is None:
        return params
    body = params.car_body
    if freq is None and body is None:
        flag = "--bending-damping" if damp is not None else "--mode-shapes"
        raise ParameterError(f"{flag}: expected --bending HZ or a vehicle file with a [car_body] table, "
                             f"got no bending modes")
    f = check_bending_frequencies(_number_list(freq, "--bending"), "--bending") if freq is not None \
        else body.bending_frequencies
    if damp is not None:
        z = check_bending_damping(_number_list(damp, "--bending-damping"), len(f), "--bending-damping")
    elif body is not None and len(body.bending_frequencies) == len(f):
        z = body.bending_damping
    else:
        z = DEFAULT_BENDING_DAMPING
    table = read_mode_shapes(shapes, f"--mode-shapes {str(shapes)!r}") if shapes is not None else \
        (body.mode_shapes if body is not None else None)
    if table is not None and table.n_modes != len(f):
        raise ParameterError(f"--bending: {len(f)} frequency(ies) given; expected {table.n_modes}, one per "
                             f"column of {table.source}")
    return params.replace(car_body=CarBody(f, z, body.length if body is not None else None, table))


def model_from_args(args) -> HalfVehicle:
    from ..vehicle.model import HalfVehicle

    return HalfVehicle(vehicle_from_args(args), getattr(args, "formulation", "lagrange"))


def to_jsonable(obj):
    """Convert numpy types, tuples and non-finite floats for strict JSON (:func:`railride._results.plain`)."""
    from .._results import plain   # imports numpy: not at module level, so that --help stays light

    return plain(obj)


def provenance(args=None) -> dict:
    """Where a result comes from: railride's version and, for a vehicle command, the vehicle.

    Parameters
    ----------
    args : argparse.Namespace, optional
        The command's options. Without a vehicle option only the version is given.

    Returns
    -------
    dict
        ``railride_version``; with a vehicle: ``vehicle_source`` (the file path,
        or "Table 2" / the parameter set name), ``parameter_set``, ``weights``
        (the longitudinal weights given on the command line), ``formulation``
        and ``car_body`` (bending frequencies [Hz], damping ratios, mode-shape
        source; None for a rigid body); ``networks`` (group -> expression of the
        groups that are not a spring and a damper in parallel) only when some are.
    """
    from .._version import __version__

    out = {"railride_version": __version__}
    if args is None or not hasattr(args, "vehicle"):
        return out
    path = getattr(args, "vehicle", None)
    try:
        name = parameter_set_from_args(args)
    except ParameterError:
        name = getattr(args, "parameter_set", None)
    if path:
        source = str(path)
    elif name == "table2":
        source = "Table 2"
    else:
        source = f"parameter set {name!r}"
    out["vehicle_source"] = source
    out["parameter_set"] = None if path else name
    out["weights"] = weights_from_args(args) if any(hasattr(args, f"w_{n}") for _, n in _WEIGHT_FLAGS) else None
    out["formulation"] = getattr(args, "formulation", "lagrange")
    out["car_body"] = _car_body_provenance(args)
    try:
        nets = base_vehicle_from_args(args).networks
    except Exception:  # the command itself reports a bad vehicle; provenance never fails
        nets = None
    if nets is not None:
        out["networks"] = nets.changed()    # the groups that are not a spring and a damper in parallel
    return out


def study_provenance(study) -> dict:
    """:func:`provenance` of a study: its own vehicle source, formulation and car body.

    Parameters
    ----------
    study : railride.study.Study
        The study the result belongs to.

    Returns
    -------
    dict
        The keys of :func:`provenance`; ``parameter_set`` is ``"table2"``
        for the paper's vehicle, else None (a file or inline values).
    """
    from .._version import __version__

    return {"railride_version": __version__, "vehicle_source": study.vehicle_source,
            "parameter_set": "table2" if study.vehicle_source == "Table 2" else None, "weights": None,
            "formulation": study.formulation, "car_body": _body_provenance(study.vehicle.car_body)}


def _car_body_provenance(args):
    try:
        body = base_vehicle_from_args(args).car_body
    except Exception:  # the command itself reports a bad vehicle; provenance never fails
        return None
    return _body_provenance(body)


def _body_provenance(body):
    if body is None:
        return None
    shapes = getattr(body, "mode_shapes", None)
    return {"bending_frequencies_hz": [float(f) for f in body.bending_frequencies],
            "bending_damping": [float(z) for z in _as_list(body.bending_damping, len(body.bending_frequencies))],
            "mode_shapes": None if shapes is None else str(getattr(shapes, "source", "file"))}


def _as_list(value, n):
    try:
        return list(value)
    except TypeError:
        return [value] * n


#: The options of the command being run (set by :func:`set_current_args`), for provenance.
_CURRENT_ARGS = None


def set_current_args(args) -> None:
    """Remember the running command's options so :func:`emit_json` can state their provenance."""
    global _CURRENT_ARGS
    _CURRENT_ARGS = args


def current_command() -> str:
    """The running command's name (``""`` outside one)."""
    return getattr(_CURRENT_ARGS, "command", "") or ""


def json_text(obj) -> str:
    """The JSON text of ``obj`` as :func:`emit_json` writes it (strict: no NaN or infinity)."""
    return json.dumps(to_jsonable(obj), allow_nan=False)


def emit_json(obj, encoded=None) -> None:
    """Print one JSON object on stdout, with a ``provenance`` object.

    A dict gets ``provenance`` (:func:`provenance` of the running command's
    options) unless it already has one. ``encoded``: ``{key: (value,
    text)}`` of values encoded elsewhere, ``text`` being
    ``json_text(value)`` (e.g. encoded while Typst compiled a report) or a
    future of it (:func:`json_aside`: a pool worker encoding one of a
    sweep's maps while this process encodes the rest; its result is asked
    for once the rest is encoded). The text is used where ``obj[key]`` is
    still that value, and the output is the same bytes as without it.
    """
    if isinstance(obj, dict) and "provenance" not in obj:
        obj = {**obj, "provenance": provenance(_CURRENT_ARGS)}
    done = {k: t for k, (v, t) in (encoded or {}).items() if isinstance(obj, dict) and obj.get(k) is v}
    if not done:
        sys.stdout.write(json_text(obj) + "\n")
        return
    import secrets

    marks = {k: f"railride-encoded-{k}-{secrets.token_hex(16)}" for k in done}
    body = json_text({**obj, **marks})
    for k, mark in marks.items():               # a JSON object's value is its own text: spliced whole
        text = done[k] if isinstance(done[k], str) else done[k].result()
        body = body.replace(json.dumps(mark), text, 1)
    sys.stdout.write(body + "\n")


def json_aside(executor, obj: dict, keys) -> dict:
    """``encoded`` for :func:`emit_json`: ``obj[key]`` encoded by a pool worker, for each of ``keys``.

    With a :class:`railride._executors.CallerRuns` (``--workers 2`` or
    more), whose pool workers are free once the computation is done, each
    value is sent to the pool and encoded there (:func:`json_text`) while
    this process encodes the rest; otherwise (serial, dask) nothing:
    ``{}``. The keys not in ``obj`` are left out. Call inside the
    ``executor`` block, and emit before it ends.

    The hand-over to the pool is done by threads of this process, which
    need the GIL; :func:`json.dumps` holds it from start to end. So this
    waits a few milliseconds (asleep: the GIL free) before it returns,
    for the value to be sent before this process starts encoding: sent
    later, the worker would only start once this process had finished its
    part. (Measured on a 201 x 201 sweep: 45-54 ms to emit against 83-86
    ms in one process; with no wait, no gain.)

    Parameters
    ----------
    executor : concurrent.futures.Executor or None
        The run's executor.
    obj : dict
        The JSON-ready object that :func:`emit_json` will write.
    keys : iterable of str
        The keys of its large values (e.g. a sweep's maps).

    Returns
    -------
    dict
        ``{key: (obj[key], future of its text)}``.
    """
    from .._executors import CallerRuns

    if not isinstance(executor, CallerRuns):
        return {}
    import time

    out = {k: (obj[k], executor.submit(json_text, obj[k])) for k in keys if k in obj}
    time.sleep(_HAND_OVER_S)
    return out


#: How long :func:`json_aside` leaves the GIL to the pool's hand-over threads. [s]
_HAND_OVER_S = 0.003


def atomic_output(path, suffix: str | None = None, label: str = "file"):
    """Context manager yielding a temporary path, moved to ``path`` on success.

    A failure inside the block leaves no file at ``path`` (nor a partial one).
    """
    return atomic_path(path, label=label, suffix=suffix)


def parse_range(text: str, name: str) -> np.ndarray:
    """Parse ``LO:HI:N`` (inclusive, N points) or a comma list of numbers."""
    import numpy as np

    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
            if n < 1 or not (math.isfinite(lo) and math.isfinite(hi)):
                raise ValueError
            check_count(name, n, MAX_POINTS, "values")
            return np.linspace(lo, hi, n)
        if text.count(",") >= MAX_POINTS:
            check_count(name, text.count(",") + 1, MAX_POINTS, "values")
        values = np.array([float(v) for v in text.split(",")])
        if values.size == 0 or not np.all(np.isfinite(values)):
            raise ValueError
        return values
    except ParameterError:
        raise
    except ValueError:
        raise ParameterError(f"{name}: expected LO:HI:N (e.g. 0:3:101) or a comma list, got {shorten(text)}") from None


# ------------------------------------------- track, designs, case, executor
_ALIASES = {"k1x": "k_1x", "c1x": "c_1x", "k2x": "k_2x", "c2x": "c_2x"}


def add_track_options(p, speeds: bool = True) -> None:
    """Add --track, --speed [--speeds], --max-wavelength and table units."""
    p.add_argument("--track", required=True, metavar="T",
                   help="erri-low, erri-high, fra-1..fra-6, or a CSV table (wavenumber, PSD) whose "
                        "header declares units, e.g. 'wavenumber [rad/m],psd [m^2/(rad/m)]'")
    p.add_argument("--speed", type=parse_float, metavar="KMH", help="vehicle speed [km/h]")
    if speeds:
        p.add_argument("--speeds", metavar="LO:HI:N|KMH,KMH,...", type=parse_speeds,
                       help="several speeds [km/h]: LO:HI:N or a comma list")
    p.add_argument("--max-wavelength", type=parse_wavelength, metavar="M", dest="max_wavelength_m",
                   help="long-wavelength cut-off of the spectrum [m] (FRA default 100 m; inf: none, for ERRI "
                        "and tables); of a CSV table, its band narrowed to it")
    p.add_argument("--wavenumber-unit", choices=("rad/m", "1/m"), help="unit of a CSV table's column 1")
    p.add_argument("--psd-unit", metavar="UNIT", help="unit of a CSV table's column 2, e.g. 'm^2/(rad/m)'")


def track_and_speeds_from_args(args, required: bool = True):
    """The track and the speeds of :func:`add_track_options`: ``(TrackSpectrum, list of float [km/h])``."""
    return track_from_args(args), speeds_from_args(args, required)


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
        from ..track.spectra import MAX_SPEED_KMH

        values = list(parse_range(sp, "--speeds"))
        bad = [v for v in values if not 0.0 < v <= MAX_SPEED_KMH]      # named here, not as --speed
        if bad:
            raise TrackError(f"--speeds: {bad[0]:g} km/h; expected speeds > 0 and <= {MAX_SPEED_KMH:g} km/h")
        return values
    if args.speed is None:
        if required:
            raise TrackError("--speed: expected a speed > 0 km/h (or --speeds LO:HI:N)")
        return []
    return [args.speed]


def add_response_options(p, figure: str = "figure file", compare: bool = False) -> None:
    """Add ``--out FILE``, ``--compare`` (with ``compare``), the vehicle options and ``--json``.

    The options a response command (``bode``, ``psd``, ``ride``) ends with;
    ``figure`` is the help text of ``--out``.
    """
    p.add_argument("--out", metavar="FILE.png|.pdf", help=figure)
    if compare:
        add_design_options(p)
    add_vehicle_options(p)
    add_json_option(p)


def figure_from_args(args) -> str | None:
    """``--out``, refused before any work if its format or directory is wrong; None without it."""
    if args.out:
        check_figure_path(args.out, "--out")
    return args.out


def add_case_options(p, speeds: bool = False) -> None:
    """Add ``--case``, the sine options and the track options."""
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


def case_from_args(args):
    """The excitation of :func:`add_case_options` as case objects, built once here.

    Returns a :class:`~railride.analysis.SineCase`, a
    :class:`~railride.analysis.TrackCase`, or (``--speeds`` given) a list of
    track cases, one per speed.
    """
    from ..analysis.cases import SineCase, TrackCase

    if args.case == "sine":
        return SineCase(args.frequency_hz, args.amplitude, args.wheel)
    if getattr(args, "speeds_kmh", None) is not None:
        try:
            speeds = [float(v) for v in args.speeds_kmh.split(",")]
        except ValueError:
            raise ParameterError(f"speeds_kmh: expected a comma list of speeds in km/h, "
                                 f"got {args.speeds_kmh!r}") from None
        return [TrackCase(args.track, v) for v in speeds]
    return TrackCase(args.track, args.speed_kmh)


def add_executor_options(p, what: str = "the designs"):
    """Add ``--workers N`` and ``--scheduler ADDRESS`` (mutually exclusive) to a parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The parser.
    what : str, optional
        What is distributed, for the help text.

    Returns
    -------
    argparse._MutuallyExclusiveGroup
        The group of the options.
    """
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, default=None, metavar="N",
                   help=f"evaluate {what} in N local processes, this one and N - 1 forked workers, one BLAS "
                        "thread each (1 to the number of CPUs; default: serial)")
    from .._executors import scheduler_address

    g.add_argument("--scheduler", metavar="ADDRESS", type=scheduler_address,
                   help=f"evaluate {what} on a running dask.distributed scheduler, e.g. tcp://HOST:8786")
    return g


def executor_from_args(args):
    """The executor of ``--workers``/``--scheduler`` as a context manager (it yields None: serial).

    The executor itself is built by :func:`railride._executors.executor`.
    """
    from .._executors import executor

    return executor(getattr(args, "workers", None), getattr(args, "scheduler", None))
