"""A study: the user's vehicle, named designs, the case, and what to report.

A study is the unit an engineer thinks in: *this* vehicle, *these* designs
(named, e.g. ``baseline`` and ``soft-primary``), on *this* track at *these*
speeds, evaluated at *these* floor points with *these* weightings, and
optionally an optimization of the longitudinal dampers and active layouts.
The report (:func:`railride.report.study_report.build_study_report`) and
the CLI (``railride report STUDY.toml``) speak in it.

Study file (TOML)::

    title = "45 t coach, ERRI high level, 200 km/h"

    [vehicle]                     # a vehicle file, a named parameter set, or inline values
    file = "coach45.toml"         # relative to the study file
    # parameter_set = "cited-source"   # instead of file: a name of PARAMETER_SETS
    # m_c = 45000.0               # inline values override the file / Table 2

    [[design]]
    name = "baseline"             # weights default to 1 (the vehicle as given)

    [[design]]
    name = "soft-primary"
    weights = { primary = 0.5 }   # primary, secondary, k_1x, c_1x, k_2x, c_2x
    overrides = { k_1z = 4.0e5 }  # any vehicle parameter [SI]

    [[design]]
    name = "inerter"              # element networks (docs/networks.md), over the vehicle's own
    networks = { secondary_vertical = "parallel(spring(k_2z), damper(c_2z), inerter(2000.0))" }

    [case]
    tracks = ["erri-high"]        # names, or CSV tables relative to the study file
    speeds_kmh = [200.0]
    points = ["z_front_ddot", "z_centre_ddot", "z_rear_ddot"]
    weightings = ["sperling-vertical", "Wb"]
    speed_range_kmh = [40.0, 300.0]   # the ride-over-speed figure

    [optimization]                # optional; starts from the first design
    variables = "stage"
    objective = "floor-sperling"
    bounds = { primary = [0.5, 3.0], secondary = [0.0, 3.0] }   # default primary 0.3:3 (wheelset guidance)
    constraints = { bogie-pitch = 0.5 }
    # speeds_kmh = [200.0]        # default: every speed of the case (the worst over them)

    [active]                      # optional
    layouts = ["secondary-vertical"]
    controllers = ["skyhook", "lqr"]
    force_budget_n = 3000.0

    [report]                      # optional
    reproduce_paper = false       # default: only for the paper's own vehicle
    significance_pct = 1.0        # smaller differences are called insignificant
"""

from __future__ import annotations

import difflib
import math
import numbers
import tomllib
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._errors import ArgumentTypeError, ParameterError, RailrideError
from .._limits import MAX_SPEEDS, check_count
from .._textio import read_text
from .._validate import describe, instance_of, path_like
from ..vehicle.parameters import PARAMETER_INFO, WEIGHT_NAMES, VehicleParameters

__all__ = ["Design", "Case", "OptimizationSpec", "ActiveSpec", "Study", "load_study", "study_from_dict",
           "DEFAULT_POINTS", "DEFAULT_WEIGHTINGS"]

#: Floor points evaluated when a study names none (above the front pivot, centre, above the rear pivot).
DEFAULT_POINTS = ("z_front_ddot", "z_centre_ddot", "z_rear_ddot")

#: Weightings of the floor points when a study names none.
DEFAULT_WEIGHTINGS = ("sperling-vertical",)

_STUDY_KEYS = {"title", "vehicle", "design", "case", "optimization", "active", "report"}

#: Largest study file accepted. [bytes]
MAX_STUDY_FILE_BYTES = 1 << 20
#: Longest study title. [characters]
MAX_TITLE_CHARS = 500


def _shown(value) -> str:
    """``describe`` of a value, numpy scalars and 0-d arrays shown as plain numbers."""
    if isinstance(value, np.generic) or (isinstance(value, np.ndarray) and value.ndim == 0):
        value = value.item()
    return describe(value)


def _suggest(name, allowed) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``allowed``, or nothing."""
    name, allowed = str(name), [str(a) for a in allowed]
    lower = {a.lower(): a for a in allowed}
    close = [lower[name.lower()]] if name.lower() in lower else \
        [a for a in allowed if name and a.lower().startswith(name.lower())][:1] or \
        [lower[c] for c in difflib.get_close_matches(name.lower(), list(lower), n=1, cutoff=0.6)]
    return f" (did you mean {close[0]!r}?)" if close else ""


@contextmanager
def _in(source: str):
    """Prefix the messages of railride errors raised inside with ``source`` (the study file)."""
    try:
        yield
    except RailrideError as exc:
        msg = str(exc)
        if not source or msg.startswith(source):
            raise
        raise type(exc)(f"{source}: {msg}") from None


def _printable(name: str, text: str) -> None:
    """Refuse control characters (a line break in a name would break every table and message)."""
    bad = next((c for c in text if ord(c) < 32 or 127 <= ord(c) < 160), None)
    if bad is not None:
        raise ParameterError(f"{name}: contains the control character {bad!r}; expected one line of text")


def _names(value, name: str, allowed=None, what: str = "name", allow_empty: bool = False) -> tuple:
    """A tuple of distinct strings (a single string is a list of one), each among ``allowed`` if given."""
    if isinstance(value, str):
        value = (value,)
    if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
        raise ParameterError(f"{name}: expected a list of {what}s, got {type(value).__name__} {_shown(value)}")
    if not value and not allow_empty:
        raise ParameterError(f"{name}: expected at least one {what}, got an empty list")
    for v in value:
        if allowed is not None and v not in allowed:
            raise ParameterError(f"{name}: unknown {what} {v!r}{_suggest(v, allowed)}; expected one of "
                                 f"{', '.join(allowed)}")
    return tuple(dict.fromkeys(value))


def _float(value, name: str, lo=None, lo_open=False) -> float:
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{name}: expected a number, got {_shown(value)}")
    try:
        v = float(value)
    except OverflowError:
        raise ParameterError(f"{name}: expected a finite number, got an integer of {len(str(value))} digits") \
            from None
    if not math.isfinite(v):
        raise ParameterError(f"{name}: expected a finite number, got {v!r}")
    if lo is not None and (v <= lo if lo_open else v < lo):
        raise ParameterError(f"{name}: expected a number {'>' if lo_open else '>='} {lo:g}, got {v:g}")
    return v


def _table(value, name: str) -> dict:
    if not isinstance(value, dict):
        raise ParameterError(f"{name}: expected a table, got {type(value).__name__} {_shown(value)}")
    return value


def _unknown(data: dict, allowed, name: str) -> None:
    extra = [k for k in data if k not in allowed]
    if extra:
        raise ParameterError(f"{name}: unknown key {extra[0]!r}{_suggest(extra[0], allowed)}; expected keys "
                             f"among {', '.join(sorted(allowed))}")


def _numbers(value, name: str, lo=None, lo_open=False) -> dict:
    """``{key: float}`` of a table of numbers (the keys are checked by the caller)."""
    if not isinstance(value, dict):
        raise ParameterError(f"{name}: expected a table (dict) of numbers, got {type(value).__name__} "
                             f"{_shown(value)}")
    return {k: _float(v, f"{name}.{k}", lo=lo, lo_open=lo_open) for k, v in value.items()}


@dataclass(frozen=True)
class Design:
    """One named design: weights on the longitudinal elements and parameter overrides.

    Parameters
    ----------
    name : str
        The design's name, used in every table, legend and JSON key.
    weights : dict of str to float
        Multipliers of the longitudinal elements (``primary``, ``secondary``,
        ``k_1x``, ``c_1x``, ``k_2x``, ``c_2x``); absent ones are 1. [-]
    overrides : dict of str to float
        Vehicle parameters replaced before the weights apply. [SI]
    networks : dict of str to str
        Element group -> network expression (see
        :mod:`railride.vehicle.networks`), over the vehicle's own networks.
    """

    name: str
    weights: dict = field(default_factory=dict)
    overrides: dict = field(default_factory=dict)
    networks: dict = field(default_factory=dict)

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise ParameterError(f"design name: expected a non-empty text, got {_shown(self.name)}")
        if len(self.name) > MAX_TITLE_CHARS:
            raise ParameterError(f"design name: {len(self.name)} characters; at most {MAX_TITLE_CHARS} are accepted")
        _printable("design name", self.name)
        weights = _numbers(self.weights, f"design {self.name!r} weights", lo=0.0)
        for k in weights:
            if k not in WEIGHT_NAMES:
                raise ParameterError(f"design {self.name!r} weights: unknown weight {k!r}{_suggest(k, WEIGHT_NAMES)}; "
                                     f"expected one of {', '.join(WEIGHT_NAMES)}")
        overrides = _numbers(self.overrides, f"design {self.name!r} overrides")
        for k in overrides:
            if k not in PARAMETER_INFO:
                raise ParameterError(f"design {self.name!r} overrides: unknown parameter {k!r}"
                                     f"{_suggest(k, PARAMETER_INFO)}; expected one of {', '.join(PARAMETER_INFO)}")
        object.__setattr__(self, "weights", weights)
        object.__setattr__(self, "overrides", overrides)
        if not isinstance(self.networks, dict):
            raise ParameterError(f"design {self.name!r} networks: expected a table of group = expression, "
                                 f"got {_shown(self.networks)}")
        if self.networks:
            from ..vehicle.networks import Networks

            try:
                Networks(dict(self.networks))
            except ParameterError as exc:
                raise ParameterError(f"design {self.name!r} networks: {exc}") from None

    def parameters(self, base: VehicleParameters) -> VehicleParameters:
        """The design's vehicle: ``base`` with the overrides, then the weights.

        Parameters
        ----------
        base : VehicleParameters
            The study's vehicle.

        Returns
        -------
        VehicleParameters
        """
        p = base.replace(**self.overrides) if self.overrides else base
        if self.networks:
            from ..vehicle.networks import Networks

            p = p.replace(networks=(p.networks or Networks()).updated(dict(self.networks)))
        return p.scaled(**self.weights) if self.weights else p

    def describe(self) -> str:
        """One line: what differs from the study's vehicle."""
        parts = [f"{k} x{v:g}" for k, v in self.weights.items() if v != 1]
        parts += [f"{k} = {v:.6g} {PARAMETER_INFO[k][1]}" for k, v in self.overrides.items()]
        parts += [f"{g} = {e}" for g, e in self.networks.items()]
        return ", ".join(parts) if parts else "the vehicle as given"

    def to_dict(self) -> dict:
        """JSON-ready ``{"name", "weights", "overrides"}`` (and ``"networks"`` when the design has some)."""
        out = {"name": self.name, "weights": dict(self.weights), "overrides": dict(self.overrides)}
        if self.networks:
            out["networks"] = dict(self.networks)
        return out


@dataclass(frozen=True)
class Case:
    """Where and how the designs are evaluated.

    Parameters
    ----------
    tracks : tuple of str
        Track spectrum names (e.g. ``"erri-high"``) or CSV table paths.
    speeds_kmh : tuple of float
        Speeds of the comfort tables, each > 0. [km/h]
    points : tuple of str
        Floor outputs (e.g. ``"z_front_ddot"``).
    weightings : tuple of str
        Weightings applied to every floor point (e.g. ``"sperling-vertical"``, ``"Wb"``).
    speed_range_kmh : tuple of float
        (lowest, highest) speed of the ride-over-speed figure. [km/h]
    pitch : bool
        Also evaluate the body pitch acceleration (unweighted: the paper
        pitch index; We-weighted).
    """

    tracks: tuple = ("erri-low",)
    speeds_kmh: tuple = (120.0,)
    points: tuple = DEFAULT_POINTS
    weightings: tuple = DEFAULT_WEIGHTINGS
    speed_range_kmh: tuple = (40.0, 300.0)
    pitch: bool = True

    @property
    def spectra(self) -> dict:
        """The track spectra, each resolved once (:func:`railride.track.load_track`), by track as given."""
        if "_spectra" not in self.__dict__:
            from ..track.spectra import load_track

            object.__setattr__(self, "_spectra", {t: load_track(t) for t in self.tracks})
        return self.__dict__["_spectra"]

    def __post_init__(self):
        from ..comfort.filters import weighting_names
        from ..track.spectra import MAX_SPEED_KMH, TRACK_SPECTRA

        tracks = _names(self.tracks, "case tracks", what="track")
        for t in tracks:
            if t not in TRACK_SPECTRA and not t.lower().endswith(".csv"):
                raise ParameterError(f"case tracks: unknown track {t!r}{_suggest(t, TRACK_SPECTRA)}; expected one "
                                     f"of {', '.join(TRACK_SPECTRA)} or a CSV table (a path ending in .csv)")
        speeds = self.speeds_kmh
        speeds = (speeds,) if isinstance(speeds, numbers.Real) or (isinstance(speeds, np.ndarray)
                                                                    and speeds.ndim == 0) else speeds
        if isinstance(speeds, (str, bytes, dict, set)) or not hasattr(speeds, "__len__"):
            raise ParameterError(f"case speeds_kmh: expected a list of speeds [km/h], got "
                                 f"{type(speeds).__name__} {_shown(speeds)}")
        check_count("case speeds_kmh", len(speeds), MAX_SPEEDS, "speeds")
        speeds = tuple(dict.fromkeys(_float(v, "case speeds_kmh", lo=0.0, lo_open=True) for v in speeds))
        for v in speeds:
            if not 0 < v <= MAX_SPEED_KMH:
                raise ParameterError(f"case speeds_kmh: expected speeds in (0, {MAX_SPEED_KMH:g}] km/h, got {v:g}")
        rng = self.speed_range_kmh
        if isinstance(rng, (str, bytes, dict, set)) or not hasattr(rng, "__len__") or len(rng) != 2:
            raise ParameterError(f"case speed_range_kmh: expected [low, high] in km/h, got {_shown(rng)}")
        lo, hi = (_float(v, "case speed_range_kmh") for v in rng)
        if not 0 < lo < hi <= MAX_SPEED_KMH:
            raise ParameterError(f"case speed_range_kmh: expected 0 < low < high <= {MAX_SPEED_KMH:g} km/h, "
                                 f"got [{lo:g}, {hi:g}]")
        points = _names(self.points, "case points", what="output")
        names = weighting_names()
        weightings = _names(self.weightings, "case weightings", ("none", *names), what="weighting")
        if not isinstance(self.pitch, (bool, np.bool_)):
            raise ParameterError(f"case pitch: expected true or false, got {_shown(self.pitch)}")
        for attr, value in (("tracks", tracks), ("speeds_kmh", speeds), ("points", points),
                            ("weightings", weightings), ("speed_range_kmh", (lo, hi)), ("pitch", bool(self.pitch))):
            object.__setattr__(self, attr, value)

    def signals(self) -> list[tuple[str, str | None]]:
        """Every (output, weighting) pair evaluated, floor points first."""
        out = [(p, None if w == "none" else w) for p in self.points for w in self.weightings]
        if self.pitch:
            out += [("theta_c_ddot", None), ("theta_c_ddot", "We")]
        return list(dict.fromkeys(out))

    def to_dict(self) -> dict:
        """JSON-ready description of the case."""
        return {"tracks": list(self.tracks), "speeds_kmh": list(self.speeds_kmh), "points": list(self.points),
                "weightings": list(self.weightings), "speed_range_kmh": list(self.speed_range_kmh),
                "pitch": self.pitch}


@dataclass(frozen=True)
class OptimizationSpec:
    """An optimization of the longitudinal damper weights (see :class:`railride.DamperProblem`).

    Parameters
    ----------
    variables : str
        ``"stage"`` or ``"coefficients"`` weights, and/or named network
        constants ``NAME:LO:HI`` (:func:`railride.design.damper_problem.parse_variables`).
    objective : {"pitch", "pitch-We", "floor-sperling"}
        Measure to minimize.
    bounds : tuple, optional
        ``(lo, hi)`` per weight variable (the constants' ranges are in
        ``variables``); default
        :func:`railride.design.damper_problem.default_bounds` (the weight on
        k_1x at least 0.3: the wheelsets stay guided). [-]
    constraints : dict of str to float
        Upper limits on other measures (e.g. ``{"bogie-pitch": 0.5}``).
    track : str
        Track of the optimization (default the case's first).
    speeds_kmh : tuple of float
        Speeds of the optimization: each measure is the worst over them
        (default every speed of the case). [km/h]

    Notes
    -----
    The optimization starts from the study's reference design (its first):
    the weights multiply that design's longitudinal coefficients, and "as
    given" is that design.
    """

    variables: str = "stage"
    objective: str = "floor-sperling"
    bounds: tuple | None = None
    constraints: dict = field(default_factory=dict)
    track: str = "erri-low"
    speeds_kmh: tuple = (120.0,)

    def __post_init__(self):
        from ..design.damper_problem import OBJECTIVES, VARIABLES, default_bounds, parse_bounds, parse_constraints
        from ..track.spectra import MAX_SPEED_KMH

        from ..design.damper_problem import parse_variables

        if not isinstance(self.variables, str) or ":" not in self.variables:   # else named network constants
            _names(self.variables, "optimization variables", tuple(VARIABLES), what="variable set")
        _names(self.objective, "optimization objective", OBJECTIVES, what="objective")
        if not isinstance(self.variables, str) or not isinstance(self.objective, str):
            raise ParameterError("optimization variables, objective: expected one name each")
        weight_set = parse_variables(self.variables)[0]
        speeds = self.speeds_kmh
        if isinstance(speeds, numbers.Real) or (isinstance(speeds, np.ndarray) and speeds.ndim == 0):
            speeds = (speeds,)
        if isinstance(speeds, (str, bytes, dict, set)) or not hasattr(speeds, "__len__"):
            raise ParameterError(f"optimization speeds_kmh: expected a list of speeds [km/h], got {_shown(speeds)}")
        check_count("optimization speeds_kmh", len(speeds), MAX_SPEEDS, "speeds")
        speeds = tuple(dict.fromkeys(_float(v, "optimization speeds_kmh", lo=0.0, lo_open=True) for v in speeds))
        for v in speeds:
            if v > MAX_SPEED_KMH:
                raise ParameterError(f"optimization speeds_kmh: expected speeds <= {MAX_SPEED_KMH:g} km/h, got {v:g}")
        object.__setattr__(self, "speeds_kmh", speeds)
        if weight_set is None:                     # constants only: their ranges are in the variables
            bounds = ()
        else:
            bounds = parse_bounds(default_bounds(weight_set) if self.bounds is None else self.bounds, weight_set)
        object.__setattr__(self, "bounds", tuple(tuple(float(x) for x in b) for b in bounds))
        object.__setattr__(self, "constraints", parse_constraints(self.constraints))
        _names(self.track, "optimization track", what="track")
        if not isinstance(self.track, str):
            raise ParameterError(f"optimization track: expected one track name, got {_shown(self.track)}")

    def to_dict(self) -> dict:
        """JSON-ready description."""
        return {"variables": self.variables, "objective": self.objective,
                "bounds": [list(b) for b in self.bounds], "constraints": dict(self.constraints),
                "track": self.track, "speeds_kmh": list(self.speeds_kmh)}


@dataclass(frozen=True)
class ActiveSpec:
    """Active suspension layouts and controllers to compare with the passive designs.

    Parameters
    ----------
    layouts : tuple of str
        Actuator layouts (see :data:`railride.ACTUATOR_LAYOUTS`).
    controllers : tuple of str
        Controllers (see :data:`railride.CONTROLLERS`).
    force_budget_n : float
        Largest actuator force RMS allowed, > 0. [N]
    """

    layouts: tuple = ("secondary-vertical",)
    controllers: tuple = ("skyhook", "lqr", "lqr-track", "lqg")
    force_budget_n: float = 3000.0

    def __post_init__(self):
        from ..active.names import ACTUATOR_LAYOUTS, CONTROLLERS

        object.__setattr__(self, "layouts", _names(self.layouts, "active layouts", tuple(ACTUATOR_LAYOUTS),
                                                   what="layout"))
        object.__setattr__(self, "controllers", _names(self.controllers, "active controllers",
                                                       tuple(c for c in CONTROLLERS if c != "passive"),
                                                       what="controller"))
        object.__setattr__(self, "force_budget_n", _float(self.force_budget_n, "active force_budget_n", lo=0.0,
                                                          lo_open=True))

    def to_dict(self) -> dict:
        """JSON-ready description."""
        return {"layouts": list(self.layouts), "controllers": list(self.controllers),
                "force_budget_n": self.force_budget_n}


@dataclass(frozen=True)
class Study:
    """A vehicle, named designs, a case, and optional optimization and active layouts.

    Parameters
    ----------
    title : str
        The study's title (title page, JSON).
    vehicle : VehicleParameters
        The study's vehicle.
    vehicle_source : str
        Where the vehicle comes from: a file path, ``"Table 2"`` or
        ``"inline"`` (provenance in the report and JSON).
    designs : tuple of Design
        At least one; the first is the reference the others are compared with.
    case : Case
        Tracks, speeds, floor points, weightings.
    optimization : OptimizationSpec, optional
    active : ActiveSpec, optional
    reproduce_paper : bool, optional
        Include the paper's reproduction (default: only when the vehicle is
        the paper's Table 2).
    significance_pct : float
        Differences between designs below this are called insignificant. [%]
    formulation : {"lagrange", "paper"}
        Model formulation.
    """

    title: str
    vehicle: VehicleParameters
    vehicle_source: str
    designs: tuple
    case: Case = field(default_factory=Case)
    optimization: OptimizationSpec | None = None
    active: ActiveSpec | None = None
    reproduce_paper: bool | None = None
    significance_pct: float = 1.0
    formulation: str = "lagrange"

    def __post_init__(self):
        from ..vehicle.model import FORMULATIONS

        instance_of("title", self.title, str, "a title (a string)")
        if len(self.title) > MAX_TITLE_CHARS:
            raise ParameterError(f"title: {len(self.title)} characters; at most {MAX_TITLE_CHARS} are accepted")
        _printable("title", self.title)
        instance_of("vehicle", self.vehicle, VehicleParameters)
        instance_of("vehicle_source", self.vehicle_source, str, "a string")
        if isinstance(self.designs, (str, bytes)) or not isinstance(self.designs, (list, tuple)):
            raise ArgumentTypeError(f"designs: expected a list of Design, got {type(self.designs).__name__} "
                                    f"{describe(self.designs)}")
        for i, d in enumerate(self.designs):
            instance_of(f"designs[{i}]", d, Design)
        instance_of("case", self.case, Case)
        if self.optimization is not None:
            instance_of("optimization", self.optimization, OptimizationSpec, "an OptimizationSpec or None")
        if self.active is not None:
            instance_of("active", self.active, ActiveSpec, "an ActiveSpec or None")
        if self.reproduce_paper is not None and not isinstance(self.reproduce_paper, (bool, np.bool_)):
            raise ParameterError(f"reproduce_paper: expected true, false or None, got {_shown(self.reproduce_paper)}")
        if self.reproduce_paper and self.vehicle.car_body is not None:
            raise ParameterError("report reproduce_paper: the printed Eqs. (2)-(10) of the paper's reproduction "
                                 "have no car-body bending; expected false (or no key) for a vehicle with a "
                                 "car body")
        if self.formulation not in FORMULATIONS:
            raise ParameterError(f"formulation: expected one of {', '.join(FORMULATIONS)}, got "
                                 f"{_shown(self.formulation)}")
        if not self.designs:
            raise ParameterError("design: expected at least one [[design]] table")
        from ..vehicle.model import HalfVehicle

        model = HalfVehicle(self.vehicle, self.formulation)
        for point in self.case.points:
            if not model.has_output(point):
                if point.startswith("floor@"):
                    model.output_unit(point)   # the model's message: off the body, with its ends
                raise ParameterError(f"case points: unknown output {point!r}{_suggest(point, model.outputs)}; "
                                     f"expected an output of the vehicle (e.g. {', '.join(DEFAULT_POINTS)}) "
                                     f"or floor@XI (XI in m from the body centre)")

        names = [d.name for d in self.designs]
        dup = [n for n in names if names.count(n) > 1]
        if dup:
            raise ParameterError(f"design name: {dup[0]!r} is used twice; design names must be unique")
        object.__setattr__(self, "significance_pct", _float(self.significance_pct, "report significance_pct", lo=0.0))
        object.__setattr__(self, "designs", tuple(self.designs))

    @property
    def is_paper_vehicle(self) -> bool:
        """True if the vehicle is the paper's Table 2 exactly."""
        return self.vehicle == VehicleParameters()

    @property
    def includes_reproduction(self) -> bool:
        """Whether the report reproduces the paper's Tables 4 and 5."""
        return self.is_paper_vehicle if self.reproduce_paper is None else bool(self.reproduce_paper)

    def design_parameters(self) -> dict:
        """``{design name: VehicleParameters}`` in study order."""
        return {d.name: d.parameters(self.vehicle) for d in self.designs}

    @classmethod
    def quick(cls, params: VehicleParameters | None = None, vehicle_source: str = "Table 2",
              title: str | None = None) -> "Study":
        """The study of a quick report: a vehicle with and without its longitudinal elements.

        Parameters
        ----------
        params : VehicleParameters, optional
            The vehicle (default Table 2).
        vehicle_source : str
            Provenance text (a file path or ``"Table 2"``).
        title : str, optional
            Title (default from the vehicle source).

        Returns
        -------
        Study
            Designs ``"as given"`` (weights 1) and ``"no longitudinal"``
            (weights 0), ERRI low level at 120 km/h, the three floor points
            Sperling-weighted, body pitch, the optimization of the
            stage weights for the front floor, and the secondary vertical
            active layouts.
        """
        params = params or VehicleParameters()
        designs = (Design("as given"), Design("no longitudinal", {"primary": 0.0, "secondary": 0.0}))
        return cls(title or f"Ride comfort of the vehicle from {vehicle_source}", params, vehicle_source, designs,
                   Case(), OptimizationSpec(track=Case().tracks[0], speeds_kmh=Case().speeds_kmh), ActiveSpec(
                       layouts=("secondary-vertical", "secondary-longitudinal", "primary-longitudinal"),
                       controllers=("skyhook", "lqr", "lqr-track", "lqg")))

    def to_dict(self) -> dict:
        """JSON-ready description (provenance of every study result)."""
        return {"title": self.title, "vehicle_source": self.vehicle_source, "vehicle": self.vehicle.to_dict(),
                "vehicle_name": self.vehicle.name, "vehicle_description": self.vehicle.description,
                "defaulted": sorted(self.vehicle.defaulted),
                "designs": [d.to_dict() for d in self.designs], "case": self.case.to_dict(),
                "optimization": None if self.optimization is None else self.optimization.to_dict(),
                "active": None if self.active is None else self.active.to_dict(),
                "reproduce_paper": self.includes_reproduction, "significance_pct": self.significance_pct,
                "formulation": self.formulation}


def _vehicle(data, base_dir: Path, source: str) -> tuple[VehicleParameters, str]:
    if data is None:
        return VehicleParameters(), "Table 2"
    from ..vehicle.parameters import PARAMETER_SETS

    data = dict(_table(data, f"{source} [vehicle]"))
    file = data.pop("file", None)
    pset = data.pop("parameter_set", None)
    if file is not None and pset is not None:
        raise ParameterError(f"{source} [vehicle]: both file and parameter_set given; expected one of them")
    if file is not None:
        if not isinstance(file, str) or not file or "\0" in file:
            raise ParameterError(f"{source} [vehicle] file: expected a path, got {_shown(file)}")
        path = Path(file) if Path(file).is_absolute() else base_dir / file
        base = VehicleParameters.from_toml(path)
        where = str(path)
    elif pset is not None:
        if not isinstance(pset, str) or pset not in PARAMETER_SETS:
            raise ParameterError(f"{source} [vehicle] parameter_set: unknown parameter set {_shown(pset)}"
                                 f"{_suggest(pset, PARAMETER_SETS)}; expected one of {', '.join(PARAMETER_SETS)}")
        base = VehicleParameters.from_parameter_set(pset)
        where = f"parameter set {pset!r}"
    else:
        base, where = VehicleParameters(), "Table 2"
    if data:
        unknown = [k for k in data if k not in PARAMETER_INFO and k not in ("name", "description")]
        if unknown:
            raise ParameterError(f"{source} [vehicle]: unknown key {unknown[0]!r}"
                                 f"{_suggest(unknown[0], ('file', 'parameter_set', 'name', 'description', *PARAMETER_INFO))}"
                                 f"; expected file, parameter_set, name, description or parameters among "
                                 f"{', '.join(PARAMETER_INFO)}")
        texts = {k: data.pop(k) for k in ("name", "description") if k in data}
        for k, v in texts.items():
            if not isinstance(v, str):
                raise ParameterError(f"{source} [vehicle] {k}: expected a text, got {_shown(v)}")
        base = base.replace(**texts) if texts else base
    if data:
        for k, v in data.items():
            _float(v, f"{source} [vehicle] {k}")
        with _in(f"{source} [vehicle]"):
            base = base.replace(**data)
        where = (f"{where} with inline values ({', '.join(data)})" if file or pset
                 else "inline values (others Table 2)")
    return base, where


def _track(name, base_dir: Path):
    """A track name as given, or a CSV table path relative to the study file's folder."""
    if isinstance(name, str) and name.lower().endswith(".csv") and not Path(name).is_absolute():
        return str(base_dir / name)
    return name


def _bounds(value, variables: str, source: str) -> tuple:
    from ..design.damper_problem import VARIABLES, default_bounds, parse_bounds, parse_variables

    if variables not in VARIABLES:                  # a weight set and/or named network constants NAME:LO:HI
        if not isinstance(variables, str) or ":" not in variables:
            raise ParameterError(f"{source} [optimization] variables: expected one of {', '.join(VARIABLES)} "
                                 f"and/or NAME:LO:HI (a named network constant), got {_shown(variables)}"
                                 f"{_suggest(variables, VARIABLES) if isinstance(variables, str) else ''}")
        try:
            variables = parse_variables(variables)[0]
        except RailrideError as exc:
            raise ParameterError(f"{source} [optimization] variables: {exc}") from None
        if variables is None:                       # constants only: their ranges are in the variables
            return ()
    if value is None:
        value = default_bounds(variables)
    if isinstance(value, dict):
        from ..design.damper_problem import default_bounds

        names = VARIABLES[variables]
        unknown = [k for k in value if k not in names]
        if unknown:
            raise ParameterError(f"{source} [optimization] bounds: unknown variable {unknown[0]!r}"
                                 f"{_suggest(unknown[0], names)}; expected {', '.join(names)}")
        value = [value.get(n, list(d)) for n, d in zip(names, default_bounds(variables))]
    with _in(f"{source} [optimization]"):
        return tuple(tuple(float(x) for x in b) for b in parse_bounds(value, variables))


def study_from_dict(data: dict, base_dir: Path | str = ".", source: str = "study") -> Study:
    """Build a :class:`Study` from parsed TOML.

    Parameters
    ----------
    data : dict
        The study file's content.
    base_dir : path
        Directory that relative paths in the study are relative to.
    source : str
        Name used in error messages (e.g. the file name).

    Returns
    -------
    Study
    """
    if not isinstance(base_dir, (str, Path)):
        raise ArgumentTypeError(f"base_dir: expected a folder path (str or pathlib.Path), got "
                                f"{type(base_dir).__name__} {_shown(base_dir)}")
    instance_of("source", source, str, "a string")
    base_dir = Path(base_dir)
    data = _table(data, source)
    _unknown(data, _STUDY_KEYS, source)
    title = data.get("title", "railride study")
    if not isinstance(title, str) or not title.strip():
        raise ParameterError(f"{source} title: expected a non-empty text, got {_shown(title)}")
    vehicle, vsource = _vehicle(data.get("vehicle"), base_dir, source)
    raw = data.get("design", [{"name": "as given"}])
    if not isinstance(raw, list):
        raise ParameterError(f"{source} design: expected [[design]] tables, got {_shown(raw)}")
    designs = []
    for i, d in enumerate(raw):
        d = _table(d, f"{source} [[design]] {i + 1}")
        _unknown(d, {"name", "weights", "overrides", "networks"}, f"{source} [[design]] {i + 1}")
        with _in(source):
            designs.append(Design(d.get("name", ""), _table(d.get("weights", {}), f"{source} design weights"),
                                  _table(d.get("overrides", {}), f"{source} design overrides"),
                                  dict(_table(d.get("networks", {}), f"{source} design networks"))))
    c = _table(data.get("case", {}), f"{source} [case]")
    _unknown(c, {"tracks", "speeds_kmh", "points", "weightings", "speed_range_kmh", "pitch"}, f"{source} [case]")
    tracks = c.get("tracks", ["erri-low"])
    tracks = [_track(t, base_dir) for t in tracks] if isinstance(tracks, list) else _track(tracks, base_dir)
    with _in(source):
        case = Case(tracks, c.get("speeds_kmh", [120.0]), c.get("points", list(DEFAULT_POINTS)),
                    c.get("weightings", list(DEFAULT_WEIGHTINGS)), c.get("speed_range_kmh", [40.0, 300.0]),
                    c.get("pitch", True))
    opt = None
    if "optimization" in data:
        o = _table(data["optimization"], f"{source} [optimization]")
        _unknown(o, {"variables", "objective", "bounds", "constraints", "track", "speeds_kmh"},
                 f"{source} [optimization]")
        variables = o.get("variables", "stage")
        from ..design.damper_problem import OBJECTIVES, parse_constraints

        objective = o.get("objective", "floor-sperling")
        if objective not in OBJECTIVES:
            raise ParameterError(f"{source} [optimization] objective: expected one of {', '.join(OBJECTIVES)}, "
                                 f"got {_shown(objective)}{_suggest(objective, OBJECTIVES)}")
        ospeeds = o.get("speeds_kmh", list(case.speeds_kmh))
        ospeeds = [ospeeds] if isinstance(ospeeds, (int, float)) and not isinstance(ospeeds, bool) else ospeeds
        if not isinstance(ospeeds, list) or not ospeeds:
            raise ParameterError(f"{source} [optimization] speeds_kmh: expected a list of speeds [km/h], "
                                 f"got {_shown(ospeeds)}")
        with _in(f"{source} [optimization]"):
            opt = OptimizationSpec(variables, objective, _bounds(o.get("bounds"), variables, source),
                                   parse_constraints(_table(o.get("constraints", {}), f"{source} constraints")),
                                   _track(o.get("track", case.tracks[0]), base_dir),
                                   tuple(_float(v, f"{source} [optimization] speeds_kmh", lo=0.0, lo_open=True)
                                         for v in ospeeds))
    act = None
    if "active" in data:
        a = _table(data["active"], f"{source} [active]")
        _unknown(a, {"layouts", "controllers", "force_budget_n"}, f"{source} [active]")
        from ..active.names import ACTUATOR_LAYOUTS, CONTROLLERS

        layouts = _names(a.get("layouts", ["secondary-vertical"]), f"{source} [active] layouts",
                         tuple(ACTUATOR_LAYOUTS), what="layout")
        ctrls = _names(a.get("controllers", ["skyhook", "lqr"]), f"{source} [active] controllers",
                       tuple(c for c in CONTROLLERS if c != "passive"), what="controller")
        act = ActiveSpec(layouts, ctrls, _float(a.get("force_budget_n", 3000.0), f"{source} [active] force_budget_n",
                                                lo=0.0, lo_open=True))
    r = _table(data.get("report", {}), f"{source} [report]")
    _unknown(r, {"reproduce_paper", "significance_pct", "formulation"}, f"{source} [report]")
    rep = r.get("reproduce_paper")
    if rep is not None and not isinstance(rep, bool):
        raise ParameterError(f"{source} [report] reproduce_paper: expected true or false, got {_shown(rep)}")
    formulation = r.get("formulation", "lagrange")
    if formulation not in ("lagrange", "paper"):
        raise ParameterError(f"{source} [report] formulation: expected 'lagrange' or 'paper', got "
                             f"{_shown(formulation)}{_suggest(formulation, ('lagrange', 'paper'))}")
    with _in(source):
        return Study(title, vehicle, vsource, tuple(designs), case, opt, act, rep,
                     _float(r.get("significance_pct", 1.0), f"{source} [report] significance_pct", lo=0.0),
                     formulation)


def load_study(path) -> Study:
    """Load a study file (TOML).

    Parameters
    ----------
    path : str or Path
        The study file; relative paths inside it are relative to its folder.

    Returns
    -------
    Study

    Raises
    ------
    ParameterError
        For an unreadable file, one that is not a regular file (a FIFO, a
        device), larger than :data:`MAX_STUDY_FILE_BYTES`, not UTF-8 or
        UTF-16 (with a byte-order mark) text, invalid TOML, or any invalid
        entry (the message names the file and the key, and suggests the
        closest valid key).
    """
    path = Path(path_like("path", path))
    label = f"study file {str(path)!r}"
    text = read_text(path, label, ParameterError, MAX_STUDY_FILE_BYTES)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{label}: not valid TOML ({exc})") from None
    except RecursionError:
        raise ParameterError(f"{label}: not valid TOML (arrays or tables nested too deeply)") from None
    return study_from_dict(data, path.parent, label)


