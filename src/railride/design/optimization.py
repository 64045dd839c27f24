"""Damper optimization: objectives, constraints, global + local search.

The design variables are the paper's "weights" (Table 5) on the Table 2
longitudinal coefficients: either the two stage weights (``primary`` on
k_1x and c_1x, ``secondary`` on k_2x and c_2x) or the four coefficient
weights (``k_1x, c_1x, k_2x, c_2x`` independently).

Every objective and constraint is a *measure*: the worst (largest) RMS of a
group of outputs, optionally frequency weighted, under the excitation case
(and, for several track speeds, the worst over the speeds). See
:data:`MEASURES` for the names and units.

Search: scipy's differential evolution (global, vectorized: a whole
population is one batched evaluation of :class:`~railride.analysis.batch.ResponseEvaluator`),
then SLSQP from its best point (local polish, with the constraints as
smooth inequalities and a max-objective in epigraph form, gradients by
batched central differences). The answer is checked against a brute-force
grid over the same box (:func:`grid_search`). cvxpy is not used here: the
ride index is not convex in the weights (see ``docs/optimization.md``).
"""

from __future__ import annotations

import math
from functools import partial
from dataclasses import dataclass, field

import numpy as np

from .._errors import OptimizationError, ParameterError
from .._results import plain
from .._validate import describe, instance_of, positive_float, real_array, to_float
from ..vehicle.parameters import VehicleParameters
from ..comfort.indices import ride_index
from ..analysis.affine import COEFFICIENTS, AffineHalfVehicle, coefficient_weights, stage_coefficients
from ..analysis.batch import ResponseEvaluator, SineCase, TrackCase

__all__ = [
    "Measure", "MEASURES", "OBJECTIVES", "VARIABLES", "DamperProblem", "Evaluation",
    "OptimizationResult", "optimize_dampers", "grid_search", "parse_bounds", "parse_constraints",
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
        limit = to_float(limit, partial(_limit_refused, name, limit))
        if not (math.isfinite(limit) and limit > 0):
            raise OptimizationError(
                f"constraint {name!r}: expected a finite limit > 0 {m.unit}, got {limit!r}")
        out[name] = limit
    return out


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


class DamperProblem:
    """The damper design problem: variables, bounds, case, objective, constraints.

    Parameters
    ----------
    objective : {"pitch", "pitch-We", "floor-sperling"}
        Measure whose ride index (Eq. 1) is minimized.
    variables : {"stage", "coefficients"}
        Stage weights (primary, secondary) or the four coefficient weights.
    bounds : see :func:`parse_bounds`
        Box on the weights. [-]
    constraints : dict or sequence of str, optional
        Upper limits on other measures (see :func:`parse_constraints`).
    case : {"sine", "track"}
        Excitation: the paper's steady-state sine, or the coherent track input.
    frequency_hz, amplitude, wheel : float, float, str
        Sine case: frequency [Hz], amplitude [m], excited wheel.
    track : str
        Track case: spectrum name.
    speeds_kmh : float or sequence of float
        Track case: speeds [km/h]; with several, each measure is the worst
        over the speeds.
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

    def __init__(self, objective="pitch", variables="stage", bounds=(0.0, 3.0), constraints=None,
                 case="sine", frequency_hz=1.0, amplitude=0.01, wheel="z_w1", track="erri-low",
                 speeds_kmh=120.0, params: VehicleParameters | None = None, formulation="lagrange",
                 extra_measures=(), min_stiffness=None):
        if objective not in OBJECTIVES:
            raise OptimizationError(f"objective {objective!r}: unknown; expected one of {', '.join(OBJECTIVES)}")
        self.objective = MEASURES[objective]
        self.variables = variables
        self.names = _variable_names(variables)
        self.bounds = parse_bounds(bounds, variables)
        self.constraints = parse_constraints(constraints)
        for m in extra_measures:
            _measure(m, "measure")
        names = [objective, *self.constraints, *extra_measures]
        self.measures = list(dict.fromkeys(names))
        self.model = AffineHalfVehicle(params, formulation)
        self.min_stiffness, self.raised_bounds = self._apply_min_stiffness(min_stiffness)
        if case == "sine":
            self.cases = [SineCase(frequency_hz, amplitude, wheel)]
        elif case == "track":
            speeds = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))
            if speeds.size == 0:
                raise ParameterError("speeds_kmh: expected at least one speed, got none")
            self.cases = [TrackCase(track, float(v)) for v in speeds]
        else:
            raise ParameterError(f"case: expected 'sine' or 'track', got {case!r}")
        self.case = case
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
            try:
                limit = float(limit)
            except (TypeError, ValueError):
                raise OptimizationError(f"min_stiffness {key}: expected a number [N/m], got {limit!r}") from None
            if not (math.isfinite(limit) and limit >= 0):
                raise OptimizationError(f"min_stiffness {key}: expected a finite stiffness >= 0 N/m, got {limit!r}")
            out[key] = limit
            if limit == 0:
                continue
            base = float(self.model.base[COEFFICIENTS.index(key)])
            if self.variables == "stage":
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
        return {"case": "track", "track": self.cases[0].track,
                "speeds_kmh": [c.speed_kmh for c in self.cases]}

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
            ``(k_1x, c_1x, k_2x, c_2x)``, shape (N, 4). [N/m, N s/m, N/m, N s/m]
        """
        x = np.atleast_2d(np.asarray(x, dtype=float))
        if self.variables == "stage":
            return stage_coefficients(self.model.base, x[:, 0], x[:, 1])
        return coefficient_weights(self.model.base, x)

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
        x = np.atleast_2d(np.asarray(x, dtype=float))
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
        return {n: float(v) for n, v in zip(self.names, np.ravel(x))}

    def weights_for(self, stage_primary, stage_secondary) -> np.ndarray:
        """Variables of a design given by stage weights (for the baselines).

        Parameters
        ----------
        stage_primary, stage_secondary : float
            Weights of the primary and the secondary longitudinal stage. [-]

        Returns
        -------
        numpy.ndarray
            Shape (n_var,). [-]
        """
        if self.variables == "stage":
            return np.array([stage_primary, stage_secondary], dtype=float)
        return np.array([stage_primary, stage_primary, stage_secondary, stage_secondary], dtype=float)


# ------------------------------------------------------------------ grid
@dataclass
class GridEvaluation:
    """A brute-force grid over the box: per-axis values and all evaluations."""

    axes: list
    evaluation: Evaluation

    def best(self):
        """Index of the feasible design of lowest ride index (None if none)."""
        e = self.evaluation
        ok = e.feasible & np.isfinite(e.ride_index)
        if not np.any(ok):
            return None
        return int(np.flatnonzero(ok)[np.argmin(e.ride_index[ok])])


def grid_search(problem: DamperProblem, points: int = 41, executor=None, progress=None) -> GridEvaluation:
    """Evaluate the problem on a full grid of ``points`` values per variable.

    Parameters
    ----------
    problem : DamperProblem
    points : int
        Grid values per variable (>= 2), inclusive of both bounds.
    executor : concurrent.futures.Executor, optional
        Runs the chunks.
    progress : callable, optional
        Called with the designs finished after each chunk.
    """
    instance_of("problem", problem, DamperProblem, "a DamperProblem")
    if not (isinstance(points, (int, np.integer)) and points >= 2):
        raise OptimizationError(f"grid points: expected an integer >= 2 per variable, got {points!r}")
    axes = [np.linspace(lo, hi, points) for lo, hi in problem.bounds]
    X = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
    return GridEvaluation(axes, problem.evaluate(X, executor=executor, progress=progress))


# ------------------------------------------------------------- optimizer
@dataclass(frozen=True)
class OptimizationResult:
    """Result of :func:`optimize_dampers`.

    Attributes
    ----------
    variables : str
        ``"stage"`` or ``"coefficients"``: what the weights multiply.
    optimum : dict
        Variable name -> weight at the optimum. [-]
    ride_index : float
        Eq. (1) on the objective measure at the optimum. [-]
    objective : dict
        ``name``, ``value`` (worst RMS) [``unit``], ``outputs``, ``weighting``.
    constraints : list of dict
        ``name``, ``limit``, ``value``, ``unit``, ``satisfied`` at the optimum.
    feasible : bool
        False if no design found within the bounds meets the constraints;
        ``optimum`` is then the design of least violation.
    evaluations : int
        Design evaluations spent (global + local search; the grid check and
        baselines are counted in ``grid_check``/not at all).
    baseline : dict
        ``as_given`` (all weights 1: the vehicle as given) and
        ``no_longitudinal`` (all weights 0): ride index, objective value,
        feasibility. ``table2`` is a deprecated duplicate of ``as_given``
        (the name was right only for the paper's Table 2 vehicle).
    grid_check : dict or None
        Brute-force grid: points, best design, its ride index and
        ``optimizer_minus_grid`` (<= ``tolerance`` means no worse).
    case : dict
        The excitation (:meth:`DamperProblem.case_dict`).
    message : str
        The optimizer's termination message.
    bounds : dict
        Variable name -> ``(lo, hi)`` of the search box. [-]
    at_bound : list of str
        Variables whose optimum lies on a bound of the search box.
    grid : GridEvaluation or None
        The evaluated grid of the check (not in :meth:`to_dict`).
    warnings : list of str
        Plain-text warnings an engineer should read before trusting the
        optimum: on a bound of the box, a gain against the vehicle as given
        below ``significance_pct``, zero primary longitudinal stiffness (no
        wheelset guidance).
    gain_pct : float or None
        ``100 (1 - objective / objective as given)`` on the objective RMS;
        None if not finite. [%]
    significance_pct : float
        Threshold below which a gain is reported as not significant. [%]
    min_stiffness : dict
        The stiffness minima that raised lower bounds. [N/m]
    """

    variables: str
    optimum: dict
    ride_index: float
    objective: dict
    constraints: list
    feasible: bool
    evaluations: int
    baseline: dict
    grid_check: dict | None
    case: dict
    message: str
    bounds: dict = field(default_factory=dict)
    at_bound: list = field(default_factory=list)
    grid: GridEvaluation | None = field(default=None, repr=False)
    warnings: list = field(default_factory=list)
    gain_pct: float | None = None
    significance_pct: float = 1.0
    min_stiffness: dict = field(default_factory=dict)

    @property
    def index_key(self) -> str | None:
        """``"paper_pitch_index"`` or ``"sperling_wz"`` where Eq. (1) on the objective is one, else None."""
        return _index_key(self.objective.get("outputs", [""])[0], self.objective.get("weighting"),
                          self.objective.get("unit"))

    @property
    def index_label(self) -> str:
        """Name of Eq. (1) on the objective in text: the index, or ``"Eq. (1) on the RMS"``."""
        from ..comfort.naming import index_label

        key = self.index_key
        return index_label(key) if key else "Eq. (1) on the RMS"

    def to_dict(self) -> dict:
        """The JSON form.

        Eq. (1) on the objective appears under the name of the index that
        applies (``paper_pitch_index`` for ``pitch``, ``sperling_wz`` for
        ``floor-sperling``) and, deprecated, as ``ride_index``; for other
        objectives (``pitch-We``) neither key appears (the objective's RMS
        is ``objective.value``). The same holds inside ``baseline`` and
        ``grid_check``. ``baseline.table2`` is a deprecated duplicate of
        ``baseline.as_given``.
        """
        key = self.index_key

        def named(d):
            if not isinstance(d, dict) or "ride_index" not in d:
                return d
            out = {}
            for k, v in d.items():
                if k == "ride_index":
                    if key is not None:
                        out[key] = v
                        out["ride_index"] = v
                else:
                    out[k] = v
            return out

        d = {"variables": self.variables, "optimum": self.optimum}
        d.update(named({"ride_index": self.ride_index}))
        d.update({"objective": self.objective, "constraints": self.constraints,
                  "feasible": self.feasible, "evaluations": self.evaluations,
                  "baseline": {k: named(v) for k, v in self.baseline.items()},
                  "grid_check": named(self.grid_check), "case": self.case,
                  "bounds": self.bounds, "at_bound": self.at_bound, "min_stiffness": self.min_stiffness,
                  "gain_pct": self.gain_pct, "significance_pct": self.significance_pct,
                  "warnings": list(self.warnings), "message": self.message})
        return plain(d)

    def __str__(self) -> str:
        o = ", ".join(f"{k} {float(v):.4g}" for k, v in self.optimum.items())
        obj = self.objective
        head = (f"{self.index_label} {self.ride_index:.4f} (" if self.index_key else "(")
        gain = "" if self.gain_pct is None else f"; gain {self.gain_pct:.2f} % against the vehicle as given"
        return (f"Optimum of {obj['name']}: {o}; {head}RMS {float(obj['value']):.4g} {obj['unit']}); "
                f"{'feasible' if self.feasible else 'INFEASIBLE'}, {self.evaluations} evaluations{gain}")

    def plot(self, ax=None, significance_pct: float | None = None):
        """Map of the objective RMS over the grid check (stage variables), both optima marked.

        Drawn by :func:`railride.plotting.design_plots.plot_optimization_map`;
        contours are steps of ``significance_pct`` above the map's minimum, so
        a map flatter than one step is one colour.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (default: a new figure).
        significance_pct : float, optional
            Contour step (default :attr:`significance_pct`). [%]

        Returns
        -------
        matplotlib.axes.Axes
        """
        from ..plotting.design_plots import plot_optimization_map

        if self.grid is None or self.variables != "stage":
            raise OptimizationError(
                "plot: expected a stage-variable result with a grid check (variables='stage', grid_points > 0)")
        sig = self.significance_pct if significance_pct is None else _check_significance(significance_pct)
        return plot_optimization_map(self, ax=ax, significance_pct=sig)


def _index_key(output, weighting, unit):
    """The Eq. (1) index that applies to a measure (:func:`railride.comfort.naming.comfort_indices`)."""
    from ..comfort.naming import comfort_indices

    ix = comfort_indices(1.0, output, weighting, unit)
    return next((k for k in ("sperling_wz", "paper_pitch_index") if k in ix), None)


def _check_significance(pct):
    return positive_float("significance_pct", pct, "%", error=OptimizationError)


def _warnings(problem, best_x, feasible, at_bound, gain_pct, significance_pct, baseline, index_name):
    """The plain-text warnings of an optimization result."""
    out = []
    for n, x, (lo, hi) in zip(problem.names, best_x, problem.bounds):
        if n not in at_bound:
            continue
        if abs(x - lo) <= abs(hi - x):
            if n in problem.raised_bounds:
                k = problem.raised_bounds[n]
                out.append(f"The optimum lies on the lower bound of {n} ({lo:.4g}), set by the minimum {k} of "
                           f"{problem.min_stiffness[k]:g} N/m: the stiffness limit is active and decides the "
                           f"design.")
            elif lo == 0:
                out.append(f"The optimum lies on the lower bound of {n} (0: the element removed): the "
                           f"objective is best without it; check that the vehicle can do without it.")
            else:
                out.append(f"The optimum lies on the lower bound of {n} ({lo:.4g}): the true optimum may be "
                           f"outside the search box; widen the bounds if that design is allowed.")
        else:
            out.append(f"The optimum lies on the upper bound of {n} ({hi:.4g}): a larger {n} weight may give "
                       f"a lower {index_name}; widen the bounds to check.")
    if gain_pct is not None and feasible and gain_pct < significance_pct:
        ref = "" if baseline["as_given"]["feasible"] else " (the vehicle as given breaks a constraint)"
        out.append(f"The gain against the vehicle as given (all weights 1) is {gain_pct:.2f} % of the objective "
                   f"RMS, below the {significance_pct:g} % significance threshold{ref}: the optimum is not "
                   f"a meaningful improvement.")
    k1x = float(problem.theta(best_x)[0, 0])
    if k1x <= 0:
        out.append("The optimum has zero primary longitudinal stiffness (k_1x = 0 N/m): the wheelsets have no "
                   "longitudinal guidance, which no running vehicle can have; set a minimum "
                   "(min_stiffness={'k_1x': ...}, CLI --min-k1x).")
    return out


def _polish(problem: DamperProblem, x0, maxiter=100):
    """SLSQP from x0: epigraph for a max-objective, constraints per output."""
    from scipy.optimize import minimize

    lo, hi = problem.bounds[:, 0], problem.bounds[:, 1]
    n = lo.size
    obj_idx = problem.signal_indices(problem.objective.name)
    con = [(i, limit) for m, limit in problem.constraints.items() for i in problem.signal_indices(m)]
    h = 1e-6 * (hi - lo)
    cache = {}

    def values_and_jac(x):
        key = tuple(np.round(x, 15))
        if key in cache:
            return cache[key]
        xp = np.minimum(x + h, hi)
        xm = np.maximum(x - h, lo)
        pts = [x]
        for i in range(n):
            a, b = x.copy(), x.copy()
            a[i], b[i] = xp[i], xm[i]
            pts += [a, b]
        rms = problem.signal_rms(np.array(pts))                      # (n_sig, 1 + 2n)
        f0 = rms[:, 0]
        jac = np.stack([(rms[:, 1 + 2 * i] - rms[:, 2 + 2 * i]) / (xp[i] - xm[i]) for i in range(n)], axis=1)
        cache.clear()
        cache[key] = (f0, jac)
        return f0, jac

    def ri_and_grad(x):
        f0, jac = values_and_jac(np.clip(x, lo, hi))
        a = f0[obj_idx]
        ri = ride_index(a, nonfinite="propagate")
        dri = (0.3 * ri / np.maximum(a, 1e-300))[:, None] * jac[obj_idx]
        return np.atleast_1d(ri), np.atleast_2d(dri)

    z0 = np.append(x0, np.max(ri_and_grad(np.asarray(x0, float))[0]))
    cons = [{"type": "ineq",
             "fun": lambda z: z[-1] - ri_and_grad(z[:-1])[0],
             "jac": lambda z: np.hstack([-ri_and_grad(z[:-1])[1], np.ones((len(obj_idx), 1))])}]
    if con:
        ci = np.array([i for i, _ in con])
        cl = np.array([limit for _, limit in con])
        cons.append({"type": "ineq",
                     "fun": lambda z: 1.0 - values_and_jac(np.clip(z[:-1], lo, hi))[0][ci] / cl,
                     "jac": lambda z: np.hstack([-values_and_jac(np.clip(z[:-1], lo, hi))[1][ci] / cl[:, None],
                                                 np.zeros((len(ci), 1))])})
    res = minimize(lambda z: z[-1], z0, jac=lambda z: np.eye(n + 1)[-1], method="SLSQP",
                   bounds=list(zip(lo, hi)) + [(None, None)], constraints=cons,
                   options={"maxiter": maxiter, "ftol": 1e-12})
    return np.clip(res.x[:-1], lo, hi)


def optimize_dampers(problem: DamperProblem | None = None, *, seed: int = 0, popsize: int = 15,
                     maxiter: int = 60, tol: float = 1e-7, polish: bool = True,
                     grid_points: int = 41, grid_tolerance: float = 1e-6, executor=None,
                     progress=None, significance_pct: float = 1.0, **problem_options) -> OptimizationResult:
    """Minimize the ride index over the damper weights.

    Parameters
    ----------
    problem : DamperProblem, optional
        The problem; if None it is built from ``problem_options``
        (the keyword arguments of :class:`DamperProblem`).
    seed : int
        Seed of differential evolution (results are reproducible).
    popsize, maxiter, tol : int, int, float
        Differential evolution settings (population multiplier, generations,
        relative convergence tolerance).
    polish : bool
        Run SLSQP from the differential-evolution best point.
    grid_points : int
        Values per variable of the brute-force grid check (0: no check).
    grid_tolerance : float
        The optimizer passes the check if its ride index is at most the grid
        minimum plus this. [-]
    executor : concurrent.futures.Executor, optional
        Runs the grid check's chunks.
    progress : callable, optional
        ``progress(stage, fraction)`` after each generation and grid chunk.
    significance_pct : float
        A gain of the objective RMS against the vehicle as given below this
        is reported in :attr:`OptimizationResult.warnings` as not
        significant; also the contour step of :meth:`OptimizationResult.plot`.
        [%]
    **problem_options
        Keyword arguments of :class:`DamperProblem` (only without ``problem``).

    Returns
    -------
    OptimizationResult
    """
    from scipy.optimize import differential_evolution

    if problem is None:
        problem = DamperProblem(**problem_options)
    elif problem_options:
        raise OptimizationError(
            f"{next(iter(problem_options))}: unexpected with a DamperProblem; expected either one")
    for name, v, lo in (("popsize", popsize, 1), ("maxiter", maxiter, 1)):
        if not (isinstance(v, (int, np.integer)) and v >= lo):
            raise OptimizationError(f"{name}: expected an integer >= {lo}, got {v!r}")
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and 0 <= seed < 2**32):
        raise OptimizationError(f"seed: expected an integer in [0, 2**32), got {seed!r}")
    if not (isinstance(grid_points, (int, np.integer)) and (grid_points == 0 or grid_points >= 2)):
        raise OptimizationError(f"grid_points: expected 0 (no check) or an integer >= 2, got {grid_points!r}")
    significance_pct = _check_significance(significance_pct)
    problem.evaluations = 0
    generation = [0]

    def callback(*_args, **_kw):
        generation[0] += 1
        if progress is not None:
            progress("global search", min(1.0, generation[0] / maxiter))

    de = differential_evolution(
        lambda X: problem.penalized(X.T), problem.bounds, vectorized=True, updating="deferred",
        seed=seed, popsize=popsize, maxiter=maxiter, tol=tol, polish=False, callback=callback)
    best_x = np.clip(de.x, problem.bounds[:, 0], problem.bounds[:, 1])
    best = problem.evaluate(best_x)
    if polish:
        try:
            xp = _polish(problem, best_x)
            ep = problem.evaluate(xp)
            better = (ep.feasible[0] and (not best.feasible[0] or ep.ride_index[0] < best.ride_index[0])) or \
                     (not best.feasible[0] and ep.violation[0] < best.violation[0])
            if better:
                best_x, best = xp, ep
        except (ValueError, ArithmeticError):
            pass      # a failed polish keeps the global-search answer
    evaluations = problem.evaluations

    obj = problem.objective
    constraints = [{"name": m, "limit": lim, "value": float(best.values[m][0]),
                    "unit": MEASURES[m].unit, "satisfied": bool(best.values[m][0] <= lim * (1 + _FEASIBILITY_RTOL))}
                   for m, lim in problem.constraints.items()]
    feasible = bool(best.feasible[0])

    baseline = {}
    for key, w in (("as_given", 1.0), ("no_longitudinal", 0.0)):
        e = problem.evaluate(problem.weights_for(w, w))
        baseline[key] = {"weights": problem.design_dict(problem.weights_for(w, w)),
                         "ride_index": float(e.ride_index[0]), "objective": float(e.values[obj.name][0]),
                         "feasible": bool(e.feasible[0])}
    baseline["table2"] = dict(baseline["as_given"])      # deprecated name of "as_given"

    grid_check, grid = None, None
    if grid_points:
        total = grid_points ** len(problem.names)
        done = [0]

        def gprog(k):
            done[0] += k
            if progress is not None:
                progress("grid check", done[0] / total)

        grid = grid_search(problem, grid_points, executor=executor, progress=gprog)
        i = grid.best()
        grid_check = {"points_per_variable": grid_points, "points": total, "tolerance": grid_tolerance}
        if i is None:
            grid_check.update({"best": None, "ride_index": None, "feasible_points": 0,
                               "optimizer_minus_grid": None, "no_worse": None})
        else:
            gri = float(grid.evaluation.ride_index[i])
            diff = float(best.ride_index[0]) - gri if feasible else None
            grid_check.update({
                "best": problem.design_dict(grid.evaluation.x[i]), "ride_index": gri,
                "objective": float(grid.evaluation.values[obj.name][i]),
                "feasible_points": int(np.count_nonzero(grid.evaluation.feasible)),
                "optimizer_minus_grid": diff,
                "no_worse": bool(feasible and diff <= grid_tolerance)})

    span = problem.bounds[:, 1] - problem.bounds[:, 0]
    at_bound = [n for n, x, (lo, hi), d in zip(problem.names, best_x, problem.bounds, span)
                if d > 0 and (x - lo <= 1e-6 * d or hi - x <= 1e-6 * d)]
    index_key = _index_key(obj.outputs[0], obj.weighting, obj.unit)
    if index_key:
        from ..comfort.naming import index_label

        index_name = index_label(index_key)
    else:
        index_name = f"RMS {obj.name}"
    ref = baseline["as_given"]["objective"]
    value = float(best.values[obj.name][0])
    gain_pct = 100.0 * (1.0 - value / ref) if ref > 0 and math.isfinite(ref) and math.isfinite(value) else None
    warnings = _warnings(problem, best_x, feasible, at_bound, gain_pct, significance_pct, baseline, index_name)
    if feasible:
        message = "optimum found" + (
            f"; on the bound of {', '.join(at_bound)}: a wider range may give a lower {index_name}"
            if at_bound else "")
    else:
        message = ("no design within the bounds meets the constraints; "
                   "'optimum' is the design of least constraint violation")
    return OptimizationResult(
        variables=problem.variables, optimum=problem.design_dict(best_x),
        ride_index=float(best.ride_index[0]),
        objective={"name": obj.name, "value": float(best.values[obj.name][0]), "unit": obj.unit,
                   "outputs": list(obj.outputs), "weighting": obj.weighting},
        constraints=constraints, feasible=feasible, evaluations=int(evaluations), baseline=baseline,
        grid_check=grid_check, case=problem.case_dict(), message=message, at_bound=at_bound,
        bounds={n: [float(lo), float(hi)] for n, (lo, hi) in zip(problem.names, problem.bounds)},
        grid=grid, warnings=warnings, gain_pct=gain_pct, significance_pct=significance_pct,
        min_stiffness=dict(problem.min_stiffness))


def __getattr__(name):
    # ParetoFront and pareto_front moved to railride.design.pareto; the old
    # import path keeps working (lazily: pareto imports this module).
    if name in ("ParetoFront", "pareto_front"):
        from . import pareto

        return getattr(pareto, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
