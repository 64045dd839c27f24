"""The damper design problem: measures, bounds, constraints and their batched evaluation.

The design variables are the paper's "weights" (Table 5) on the Table 2
longitudinal coefficients: either the two stage weights (``primary`` on
k_1x and c_1x, ``secondary`` on k_2x and c_2x) or the four coefficient
weights (``k_1x, c_1x, k_2x, c_2x`` independently).

Every objective and constraint is a *measure*: the worst (largest) RMS of a
group of outputs, optionally frequency weighted, under the excitation case
(and, for several track speeds, the worst over the speeds). See
:data:`MEASURES` for the names and units. :class:`DamperProblem` evaluates
many designs at once with :class:`~railride.analysis.batched.evaluator.ResponseEvaluator`;
the search over them is :mod:`railride.design.optimization`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial

import numpy as np

from .._errors import OptimizationError, ParameterError
from .._results import plain
from .._validate import describe, real_array, real_number, to_float
from ..vehicle.parameters import VehicleParameters
from ..comfort.indices import ride_index
from ..analysis.batched.affine import COEFFICIENTS, AffineHalfVehicle, coefficient_weights, stage_coefficients
from ..analysis.batched.evaluator import ResponseEvaluator
from ..analysis.cases import SineCase, TrackCase

__all__ = [
    "Measure", "MEASURES", "OBJECTIVES", "VARIABLES", "DamperProblem", "Evaluation", "parse_bounds",
    "parse_constraints", "MIN_PRIMARY_WEIGHT", "MAX_WEIGHT", "default_bounds",
]


@dataclass(frozen=True)
class Measure:
    """A named response measure: the worst RMS of a group of outputs.

    Attributes
    ----------
    name : str
        Name used by the library, the CLI (``--objective``, ``--max``) and JSON.
    outputs : tuple of str
        Model outputs; the measure is the largest of their RMS values.
    weighting : str or None
        Frequency weighting applied to each output (None: unweighted).
    unit : str
        Unit of the RMS value.
    description : str
        What it is.
    """

    name: str
    outputs: tuple
    weighting: str | None
    unit: str
    description: str

    @property
    def signals(self):
        return [(o, self.weighting) for o in self.outputs]


_X1 = tuple(f"x1_w{i}" for i in range(1, 5))
_X2 = ("x2_front", "x2_rear")

#: Every measure usable as an objective, a constraint or a Pareto axis.
MEASURES: dict[str, Measure] = {m.name: m for m in (
    Measure("pitch", ("theta_c_ddot",), None, "rad/s^2",
            "RMS of the body pitch acceleration (the paper's Eq. 1 input)"),
    Measure("pitch-We", ("theta_c_ddot",), "We", "rad/s^2",
            "RMS of the We-weighted body pitch acceleration (ISO 2631-1 rotational weighting)"),
    Measure("floor-sperling", ("z_front_ddot", "z_centre_ddot", "z_rear_ddot"), "sperling-vertical",
            "m/s^2", "worst RMS of the Sperling-weighted floor accelerations (front, centre, rear)"),
    Measure("body-bounce", ("z_c_ddot",), None, "m/s^2", "RMS of the body bounce acceleration"),
    Measure("bogie-pitch", ("theta_b1_ddot", "theta_b2_ddot"), None, "rad/s^2",
            "worst RMS of the two bogie pitch accelerations"),
    Measure("bogie-bounce", ("z_b1_ddot", "z_b2_ddot"), None, "m/s^2",
            "worst RMS of the two bogie bounce accelerations"),
    Measure("deflection-x2", tuple(f"deflection_{e}" for e in _X2), None, "m",
            "worst RMS deflection of the secondary longitudinal elements (front, rear)"),
    Measure("deflection-x1", tuple(f"deflection_{e}" for e in _X1), None, "m",
            "worst RMS deflection of the primary longitudinal elements (wheels 1-4)"),
    Measure("damper-force", tuple(f"damper_force_{e}" for e in _X1 + _X2), None, "N",
            "worst RMS force of the longitudinal dampers (primary wheels 1-4, secondary front/rear)"),
    Measure("damper-force-x1", tuple(f"damper_force_{e}" for e in _X1), None, "N",
            "worst RMS force of the primary longitudinal dampers"),
    Measure("damper-force-x2", tuple(f"damper_force_{e}" for e in _X2), None, "N",
            "worst RMS force of the secondary longitudinal dampers"),
)}

#: Measures that may be the objective (ride comfort of the body).
OBJECTIVES = ("pitch", "pitch-We", "floor-sperling")

#: Design-variable sets and their names.
VARIABLES = {"stage": ("primary", "secondary"), "coefficients": COEFFICIENTS}

#: Default lower bound of the weight on the primary longitudinal stiffness k_1x (the ``primary``
#: stage weight, or the ``k_1x`` coefficient weight). Wheelset guidance needs a primary longitudinal
#: stiffness; how much is a question of the lateral (hunting, curving) dynamics this vertical-plane
#: model does not have, so no value follows from it. The default keeps at least 30 % of the vehicle's
#: own k_1x, a design near the vehicle as designed, and so no k_1x = 0 "optimum"; wider bounds
#: (e.g. ``bounds=(0, 3)``) or an absolute ``min_stiffness={"k_1x": ...}`` are the user's choice. [-]
MIN_PRIMARY_WEIGHT = 0.3

#: Default upper bound of every weight. [-]
MAX_WEIGHT = 3.0


def default_bounds(variables: str = "stage") -> tuple:
    """The default search box: ``(MIN_PRIMARY_WEIGHT, MAX_WEIGHT)`` on k_1x, ``(0, MAX_WEIGHT)`` elsewhere.

    Parameters
    ----------
    variables : {"stage", "coefficients"}

    Returns
    -------
    tuple of (float, float)
        One ``(lo, hi)`` per variable, in the order of :data:`VARIABLES`. [-]

    Examples
    --------
    >>> default_bounds("stage")
    ((0.3, 3.0), (0.0, 3.0))
    """
    names = _variable_names(variables)
    return tuple((MIN_PRIMARY_WEIGHT, MAX_WEIGHT) if n in ("primary", "k_1x") else (0.0, MAX_WEIGHT)
                 for n in names)


#: A design is feasible if every constraint value <= limit * (1 + this).
_FEASIBILITY_RTOL = 1e-9

#: Penalty offset that ranks every infeasible design behind every feasible one.
_PENALTY = 1e3


def _measure(name, role):
    try:
        return MEASURES[name]
    except (KeyError, TypeError):
        allowed = OBJECTIVES if role == "objective" else tuple(MEASURES)
        raise OptimizationError(f"{role} {name!r}: unknown; expected one of {', '.join(allowed)}") from None


def parse_bounds(bounds, variables: str = "stage") -> np.ndarray:
    """Validate bounds: one ``(lo, hi)`` for all variables or one per variable.

    Parameters
    ----------
    bounds : tuple or sequence of tuple or str
        ``(lo, hi)``, ``[(lo, hi), ...]`` or the CLI text ``"LO:HI"`` /
        ``"LO:HI,LO:HI,..."``. Weights, ``0 <= lo < hi``. [-]
    variables : {"stage", "coefficients"}

    Returns
    -------
    numpy.ndarray
        Shape (n_variables, 2).
    """
    names = _variable_names(variables)
    if isinstance(bounds, str):
        try:
            parsed = []
            for part in bounds.split(","):
                lo, hi = part.split(":")
                parsed.append((float(lo), float(hi)))
        except ValueError:
            raise OptimizationError(
                f"bounds: expected LO:HI or one LO:HI per variable, comma-separated, got {bounds!r}") from None
        bounds = parsed
    flat = bounds if isinstance(bounds, (list, tuple)) else ()
    flat = [x for v in flat for x in (v if isinstance(v, (list, tuple)) else (v,))]
    if any(isinstance(v, (bool, np.bool_)) for v in flat):
        raise OptimizationError(f"bounds: expected numbers (weights), got a boolean in {describe(bounds)}")
    b = real_array("bounds", bounds, error=OptimizationError, finite=False, nonempty=False)
    if b.shape == (2,):
        b = np.tile(b, (len(names), 1))
    if b.shape == (1, 2):
        b = np.tile(b[0], (len(names), 1))
    if b.shape != (len(names), 2):
        raise OptimizationError(
            f"bounds: expected one LO:HI or {len(names)} ({', '.join(names)}), got shape {b.shape}")
    for n, (lo, hi) in zip(names, b):
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise OptimizationError(f"bounds {n}: expected finite LO:HI, got {lo:g}:{hi:g}")
        if lo < 0:
            raise OptimizationError(f"bounds {n}: expected weights >= 0, got LO = {lo:g}")
        if not hi > lo:
            raise OptimizationError(
                f"bounds {n}: expected LO < HI (a non-empty range), got {lo:g}:{hi:g}")
    return b


def _limit_refused(name, limit) -> OptimizationError:
    return OptimizationError(f"constraint {name!r}: expected a number as limit, got {limit!r}")


def parse_constraints(constraints) -> dict[str, float]:
    """Validate constraints: ``{measure: limit}`` or ``["name=limit", ...]``.

    Limits are upper bounds on RMS values in the measure's unit, > 0.

    Parameters
    ----------
    constraints : dict, sequence of str or None
        ``{measure: limit}`` or ``"name=limit"`` strings (None: none).
        [measure unit]

    Returns
    -------
    dict
        Measure name -> limit. [measure unit]

    Raises
    ------
    OptimizationError
        For an unknown measure, a malformed string or a limit <= 0.
    """
    if constraints is None:
        return {}
    if isinstance(constraints, dict):
        items = list(constraints.items())
    elif isinstance(constraints, str) or not hasattr(constraints, "__iter__"):
        raise OptimizationError(f"constraints: expected a dict NAME -> LIMIT or a list of 'NAME=LIMIT', got "
                                f"{type(constraints).__name__} {describe(constraints)}")
    else:
        items = []
        for text in constraints:
            name, sep, value = str(text).partition("=")
            if not sep:
                raise OptimizationError(f"constraint {text!r}: expected NAME=LIMIT, e.g. bogie-pitch=0.5")
            try:
                items.append((name.strip(), float(value)))
            except ValueError:
                raise _limit_refused(name.strip(), value) from None
    out = {}
    for name, limit in items:
        m = _measure(name, "constraint")
        if isinstance(limit, (bool, np.bool_)):
            raise _limit_refused(name, limit)
        limit = to_float(limit, partial(_limit_refused, name, limit))
        if not (math.isfinite(limit) and limit > 0):
            raise OptimizationError(
                f"constraint {name!r}: expected a finite limit > 0 {m.unit}, got {limit!r}")
        out[name] = limit
    return out


def parse_variables(variables):
    """Split a variables text into its weight set and its named network constants.

    ``"stage"`` or ``"coefficients"`` (the weights), ``"NAME:LO:HI"`` (a
    named network constant, e.g. ``b_2z:0:10000``, its range in SI units),
    or a comma list of one weight set and constants
    (``"stage,b_2z:0:10000"``). Without a weight set the longitudinal
    coefficients stay at the vehicle's values (weights 1) and only the
    constants vary.

    Parameters
    ----------
    variables : str
        The text.

    Returns
    -------
    weights : str or None
        A key of :data:`VARIABLES`, or None.
    constants : dict
        Constant name -> ``(lo, hi)``, ``0 <= lo < hi``, finite. [N/m, N s/m or kg]

    Raises
    ------
    OptimizationError
        For an unknown weight set, two weight sets, a malformed or repeated constant.
    """
    if not isinstance(variables, str) or not variables.strip():
        raise OptimizationError(f"variables: expected 'stage', 'coefficients' or NAME:LO:HI (a named network "
                                f"constant), got {variables!r}")
    weights, constants = None, {}
    for part in variables.split(","):
        part = part.strip()
        if ":" not in part:
            _variable_names(part)
            if weights is not None:
                raise OptimizationError(f"variables {variables!r}: two weight sets ({weights}, {part}); "
                                        f"expected at most one of {', '.join(VARIABLES)}")
            weights = part
            continue
        name, *rng = part.split(":")
        try:
            lo, hi = (float(x) for x in rng)
        except ValueError:
            raise OptimizationError(f"variables {part!r}: expected NAME:LO:HI with numbers LO, HI in SI units, "
                                    f"e.g. b_2z:0:10000") from None
        if not name.isidentifier() or name in constants:
            raise OptimizationError(f"variables {part!r}: expected a constant name used once, got {name!r}")
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
            raise OptimizationError(f"variables {name}: expected finite 0 <= LO < HI, got {lo:g}:{hi:g}")
        constants[name] = (lo, hi)
    return weights, constants


def _variable_names(variables):
    try:
        return VARIABLES[variables]
    except (KeyError, TypeError):
        raise OptimizationError(
            f"variables {variables!r}: unknown; expected one of {', '.join(VARIABLES)}") from None


@dataclass(frozen=True)
class Evaluation:
    """Measures of many designs.

    Attributes
    ----------
    x : numpy.ndarray
        Designs as weights, shape (N, n_variables). [-]
    values : dict of str -> numpy.ndarray
        Measure name -> worst RMS, shape (N,). [measure unit]
    ride_index : numpy.ndarray
        Eq. (1) on the objective measure, shape (N,). [-]
    violation : numpy.ndarray
        Sum over constraints of ``max(0, value/limit - 1)``, shape (N,). [-]
    """

    x: np.ndarray
    values: dict
    ride_index: np.ndarray
    violation: np.ndarray

    @property
    def feasible(self) -> np.ndarray:
        return self.violation <= _FEASIBILITY_RTOL

    def to_dict(self) -> dict:
        """Plain data (JSON-ready): the designs, every measure, Eq. (1), violation and feasibility."""
        return plain({"x": self.x, "values": self.values, "ride_index": self.ride_index,
                      "violation": self.violation, "feasible": self.feasible})

    def __str__(self) -> str:
        n = len(self.violation)
        ok = int(np.count_nonzero(self.feasible))
        ri = np.where(self.feasible, self.ride_index, np.nan)
        best = f"; lowest feasible Eq. (1) {np.nanmin(ri):.4g}" if ok else ""
        return f"Evaluation of {n} design(s), {ok} feasible, measures {', '.join(self.values)}{best}"


def _case_list(case) -> list:
    """The cases of a :class:`DamperProblem`: one SineCase, or TrackCases of one track."""
    if case is None:
        return [SineCase()]
    if isinstance(case, (SineCase, TrackCase)):
        return [case]
    if isinstance(case, (list, tuple)) and case and all(isinstance(c, TrackCase) for c in case):
        from .._limits import MAX_SPEEDS, check_count

        check_count("case", len(case), MAX_SPEEDS, "track cases (speeds)")
        if len({c.track_name for c in case}) > 1:
            raise ParameterError(f"case: expected track cases of one track (several speeds), got tracks "
                                 f"{', '.join(sorted({c.track_name for c in case}))}")
        return list(case)
    raise ParameterError(f"case: expected a SineCase, a TrackCase or a non-empty list of TrackCase, "
                         f"got {describe(case)}")


class DamperProblem:
    """The damper design problem: variables, bounds, case, objective, constraints.

    Parameters
    ----------
    objective : {"pitch", "pitch-We", "floor-sperling"}
        Measure whose ride index (Eq. 1) is minimized.
    variables : str
        ``"stage"`` (primary, secondary weights), ``"coefficients"`` (the four
        coefficient weights), and/or named network constants ``NAME:LO:HI``
        with their ranges in SI units (:func:`parse_variables`), e.g.
        ``"stage,b_2z:0:10000"``; the constants follow the weights in a
        design's variables.
    bounds : see :func:`parse_bounds`, optional
        Box on the weights (not the constants); default
        :func:`default_bounds` (the weight on k_1x at least
        :data:`MIN_PRIMARY_WEIGHT`: the wheelsets stay guided). [-]
    constraints : dict or sequence of str, optional
        Upper limits on other measures (see :func:`parse_constraints`).
    case : SineCase, TrackCase or sequence of TrackCase, optional
        The excitation, whole: the paper's steady-state sine
        (:class:`~railride.analysis.SineCase`, the default ``SineCase()``),
        or the coherent track input (:class:`~railride.analysis.TrackCase`);
        with several track cases (one track, several speeds) each measure
        is the worst over them.
    params : VehicleParameters, optional
        Base vehicle (default Table 2); weights multiply its coefficients.
    formulation : {"lagrange", "paper"}
    extra_measures : sequence of str
        Further measures to evaluate (e.g. Pareto axes).
    min_stiffness : dict, optional
        Lower limits on the longitudinal stiffnesses, ``{"k_1x": N/m,
        "k_2x": N/m}`` (either key). Each raises the lower bound of the
        weight that multiplies the stiffness to ``limit / base stiffness``
        (e.g. a primary longitudinal stiffness that keeps the wheelsets
        guided). [N/m]

    Attributes
    ----------
    bounds : numpy.ndarray
        The search box after ``min_stiffness``, shape (n_var, 2). [-]
    min_stiffness : dict
        The validated ``min_stiffness``. [N/m]
    raised_bounds : dict
        Variable name -> stiffness whose minimum set its lower bound.
    """

    def __init__(self, objective="pitch", variables="stage", bounds=None, constraints=None,
                 case=None, params: VehicleParameters | None = None, formulation="lagrange",
                 extra_measures=(), min_stiffness=None):
        if objective not in OBJECTIVES:
            raise OptimizationError(f"objective {objective!r}: unknown; expected one of {', '.join(OBJECTIVES)}")
        self.objective = MEASURES[objective]
        self.variables = variables
        self.weight_set, constants = parse_variables(variables)
        weight_names = VARIABLES[self.weight_set] if self.weight_set else ()
        self.names = tuple(weight_names) + tuple(constants)
        weights = (parse_bounds(default_bounds(self.weight_set) if bounds is None else bounds, self.weight_set)
                   if self.weight_set else np.zeros((0, 2)))
        self.bounds = np.vstack([weights, np.array(list(constants.values()), dtype=float).reshape(-1, 2)])
        self.constraints = parse_constraints(constraints)
        for m in extra_measures:
            _measure(m, "measure")
        names = [objective, *self.constraints, *extra_measures]
        self.measures = list(dict.fromkeys(names))
        self.model = AffineHalfVehicle(params, formulation, constants=tuple(constants))
        self.min_stiffness, self.raised_bounds = self._apply_min_stiffness(min_stiffness)
        self.cases = _case_list(case)
        self.case = "sine" if isinstance(self.cases[0], SineCase) else "track"
        signals = list(dict.fromkeys(s for m in self.measures for s in MEASURES[m].signals))
        self._signals = signals
        self._groups = {m: [signals.index(s) for s in MEASURES[m].signals] for m in self.measures}
        self.evaluators = [ResponseEvaluator(signals, c, self.model) for c in self.cases]
        self.evaluations = 0

    def _apply_min_stiffness(self, min_stiffness):
        if min_stiffness is None:
            return {}, {}
        if not isinstance(min_stiffness, dict):
            raise OptimizationError(f"min_stiffness: expected a dict such as {{'k_1x': 1e6}} [N/m], "
                                    f"got {min_stiffness!r}")
        allowed = ("k_1x", "k_2x")
        out, raised = {}, {}
        self.bounds = np.array(self.bounds, dtype=float)        # never a view of the caller's array
        for key, limit in min_stiffness.items():
            if key not in allowed:
                raise OptimizationError(f"min_stiffness {key!r}: unknown; expected one of {', '.join(allowed)}")
            limit = real_number(f"min_stiffness {key}", limit, "N/m", OptimizationError, minimum=0.0)
            out[key] = limit
            if limit == 0:
                continue
            base = float(self.model.base[COEFFICIENTS.index(key)])
            if self.weight_set is None:
                raise OptimizationError(f"min_stiffness {key}: the variables {self.variables!r} have no weight "
                                        f"on {key}; expected 'stage' or 'coefficients' among them")
            if self.weight_set == "stage":
                var = "primary" if key == "k_1x" else "secondary"
            else:
                var = key
            i = self.names.index(var)
            if base <= 0:
                raise OptimizationError(f"min_stiffness {key}: {limit:g} N/m cannot be reached, the vehicle's "
                                        f"{key} is {base:g} N/m (the weight multiplies it)")
            w = limit / base
            lo, hi = self.bounds[i]
            if w >= hi:
                raise OptimizationError(f"min_stiffness {key}: {limit:g} N/m needs a {var} weight >= {w:.4g}, "
                                        f"not below the upper bound {hi:g}; expected a limit < {hi * base:g} N/m "
                                        f"or a wider --bounds")
            if w > lo:
                self.bounds[i, 0] = w
                raised[var] = key
        return out, raised

    def case_dict(self) -> dict:
        """The excitation, for reports and JSON."""
        if self.case == "sine":
            return self.cases[0].to_dict()
        return {"case": "track", "track": self.cases[0].track_name,
                "speeds_kmh": [c.speed_kmh for c in self.cases]}

    def _designs(self, x, extra: int = 0) -> np.ndarray:
        """Designs as an (N, n_var) (or (N, n_var + extra)) array of finite weights, N within the grid limit."""
        from .._limits import MAX_GRID_CELLS, check_count

        x = np.atleast_2d(real_array("x", x, ndim=(1, 2), error=OptimizationError, unit="weights"))
        if x.shape[1] not in (len(self.names), len(self.names) + extra):
            raise OptimizationError(f"x: expected designs of {len(self.names)} weights ({', '.join(self.names)}), "
                                    f"got shape {x.shape}")
        check_count("x", x.shape[0], MAX_GRID_CELLS, "designs")
        return x

    def theta(self, x) -> np.ndarray:
        """Coefficients of designs given as weights.

        Parameters
        ----------
        x : array_like
            Designs as weights of the problem's variables, shape (N, n_var)
            (or (n_var,) for one). [-]

        Returns
        -------
        numpy.ndarray
            ``(k_1x, c_1x, k_2x, c_2x)`` and the named constants (SI values,
            as given), shape (N, 4 + n_constants). [N/m, N s/m, N/m, N s/m, SI]
        """
        # constants only: a baseline row may append the two stage weights
        x = self._designs(x, extra=0 if self.weight_set else 2)
        base, nw = self.model.base[:len(COEFFICIENTS)], len(self.names) - len(self.model.coefficients) + 4
        if self.weight_set == "stage":
            th = stage_coefficients(base, x[:, 0], x[:, 1])
        elif self.weight_set == "coefficients":
            th = coefficient_weights(base, x[:, :nw])
        else:                         # constants only; a baseline row may append the stage weights
            w = x[:, len(self.names):] if x.shape[1] == len(self.names) + 2 else np.ones((x.shape[0], 2))
            th = stage_coefficients(base, w[:, 0], w[:, 1])
        if len(self.model.coefficients) == len(COEFFICIENTS):
            return th
        return np.hstack([th, x[:, nw:nw + len(self.model.coefficients) - len(COEFFICIENTS)]])

    def signal_rms(self, x, executor=None, progress=None) -> np.ndarray:
        """RMS of every signal, worst over the cases.

        Parameters
        ----------
        x : array_like
            Designs as weights of the problem's variables, shape (N, n_var)
            (or (n_var,) for one). [-]
        executor : concurrent.futures.Executor, optional
            Runs the evaluators' chunks (default: serially).
        progress : callable, optional
            Called with the number of designs finished after each chunk.

        Returns
        -------
        numpy.ndarray
            Shape (n_signals, N), rows as :attr:`signals`. [signal units]
        """
        theta = self.theta(x)
        self.evaluations += theta.shape[0]
        per_case = [ev.rms(theta, executor=executor, progress=progress) for ev in self.evaluators]
        return np.max(per_case, axis=0)

    @property
    def signals(self) -> list:
        """The ``(output, weighting)`` signals evaluated, in the rows of :meth:`signal_rms`."""
        return list(self._signals)

    def signal_indices(self, measure: str) -> list[int]:
        """Rows of :meth:`signal_rms` whose maximum is ``measure``.

        Parameters
        ----------
        measure : str
            The objective, a constrained measure or an extra measure of the
            problem (a key of ``MEASURES``).

        Returns
        -------
        list of int
            Indices into :attr:`signals`.

        Raises
        ------
        ParameterError
            For a measure the problem does not evaluate.
        """
        try:
            return list(self._groups[measure])
        except (KeyError, TypeError):
            raise ParameterError(f"measure {measure!r}: not evaluated by this problem; expected one of "
                                 f"{', '.join(self._groups)}") from None

    def measure_values(self, rms) -> dict:
        """Each measure of the problem: the largest RMS of its signals.

        Parameters
        ----------
        rms : numpy.ndarray
            :meth:`signal_rms` of N designs, shape (n_signals, N). [signal units]

        Returns
        -------
        dict
            Measure name -> values, shape (N,). [signal units]
        """
        return {m: np.max(rms[idx], axis=0) for m, idx in self._groups.items()}

    def evaluate(self, x, executor=None, progress=None) -> Evaluation:
        """All measures, the ride index and the constraint violation of designs.

        Parameters
        ----------
        x, executor, progress
            As in :meth:`signal_rms` (weights [-]).

        Returns
        -------
        Evaluation
        """
        x = self._designs(x, extra=0 if self.weight_set else 2)   # constants only: see theta
        values = self.measure_values(self.signal_rms(x, executor, progress))
        ri = ride_index(values[self.objective.name], nonfinite="propagate")
        viol = np.zeros(x.shape[0])
        for m, limit in self.constraints.items():
            with np.errstate(invalid="ignore"):
                viol += np.maximum(0.0, np.nan_to_num(values[m] / limit - 1.0, nan=np.inf))
        return Evaluation(x, values, np.atleast_1d(ri), viol)

    def penalized(self, x) -> np.ndarray:
        """Ride index if feasible, else ``1000 + violation`` (feasible always wins).

        Parameters
        ----------
        x : array_like
            Designs, as in :meth:`theta`. [-]

        Returns
        -------
        numpy.ndarray
            Shape (N,); ``inf`` where not finite. [-]
        """
        e = self.evaluate(x)
        f = np.where(e.feasible, e.ride_index, _PENALTY + e.violation)
        return np.where(np.isfinite(f), f, np.inf)

    def design_dict(self, x) -> dict:
        """One design as ``{variable name: weight}``.

        Parameters
        ----------
        x : array_like
            Weights of the problem's variables, shape (n_var,). [-]

        Returns
        -------
        dict
        """
        names = self.names + (("primary", "secondary") if self.weight_set is None else ())
        return {n: float(v) for n, v in zip(names, np.ravel(x))}     # a baseline row: its stage weights too

    def weights_for(self, stage_primary, stage_secondary) -> np.ndarray:
        """Variables of a design given by stage weights (for the baselines).

        Parameters
        ----------
        stage_primary, stage_secondary : float
            Weights of the primary and the secondary longitudinal stage. [-]

        Returns
        -------
        numpy.ndarray
            Shape (n_var,), the named constants at the vehicle's values [SI];
            for a problem of constants only (n_var + 2,), the stage weights
            appended (read by :meth:`theta`). [-]
        """
        const = self.model.base[len(COEFFICIENTS):]          # named constants as the vehicle gives them
        if self.weight_set == "stage":
            return np.r_[stage_primary, stage_secondary, const]
        if self.weight_set == "coefficients":
            return np.r_[stage_primary, stage_primary, stage_secondary, stage_secondary, const]
        return np.r_[const, stage_primary, stage_secondary]     # the stage weights after the variables
