"""Damper optimization: global + local search over a :class:`~railride.design.damper_problem.DamperProblem`.

The problem (measures, bounds, constraints, batched evaluation) is defined in
:mod:`railride.design.damper_problem`, the Pareto front in
:mod:`railride.design.pareto`.

Search: scipy's differential evolution (global, vectorized: a whole
population is one batched evaluation of :class:`~railride.analysis.batched.evaluator.ResponseEvaluator`),
then SLSQP from its best point (local polish, with the constraints as
smooth inequalities and a max-objective in epigraph form, gradients by
batched central differences). The answer is checked against a brute-force
grid over the same box (:func:`grid_search`). cvxpy is not used here: the
ride index is not convex in the weights (see ``docs/optimization.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._errors import OptimizationError
from .._limits import MAX_GRID_CELLS, check_count
from .._results import plain
from .._validate import instance_of, integer, positive_float
from ..comfort.indices import ride_index
from ..comfort.naming import index_key
from .damper_problem import _FEASIBILITY_RTOL, MEASURES, MIN_PRIMARY_WEIGHT, DamperProblem, Evaluation

__all__ = ["OptimizationResult", "optimize_dampers", "grid_search"]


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
    points = integer("grid points", points, minimum=2, error=OptimizationError)
    check_count("grid points", min(points, MAX_GRID_CELLS + 1) ** len(problem.bounds), MAX_GRID_CELLS, "grid cells")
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
        ``"stage"`` or ``"coefficients"``: what the weights multiply; and/or
        named network constants ``NAME:LO:HI`` (:func:`~railride.design.damper_problem.parse_variables`).
    optimum : dict
        Variable name -> weight at the optimum [-] (a named constant: its
        value [SI]).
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
        feasibility.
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
        return index_key(self.objective.get("outputs", [""])[0], self.objective.get("weighting"),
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
        ``floor-sperling``); for other objectives (``pitch-We``) it does not
        appear (the objective's RMS is ``objective.value``). The same holds
        inside ``baseline`` and ``grid_check``.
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
            elif n in ("primary", "k_1x") and lo == MIN_PRIMARY_WEIGHT:
                out.append(f"The optimum lies on the lower bound of {n} ({lo:.4g}), the default minimum that "
                           f"keeps the wheelsets guided (MIN_PRIMARY_WEIGHT): the objective would prefer a "
                           f"softer primary longitudinal stiffness; widen the bounds only if the vehicle's "
                           f"guidance allows it.")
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
    # k_1x comes from the first variable (the primary weight or k_1x's own): on a lower bound of 0 within the
    # tolerance of at_bound (an optimizer stops some 1e-16 inside it), the stiffness is zero
    n0, (lo0, hi0) = problem.names[0], problem.bounds[0]
    on_zero = n0 in ("primary", "k_1x") and lo0 == 0 and n0 in at_bound and abs(best_x[0] - lo0) <= abs(hi0 - best_x[0])
    if k1x <= 0 or on_zero:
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
    key = index_key(obj.outputs[0], obj.weighting, obj.unit)
    if key:
        from ..comfort.naming import index_label

        index_name = index_label(key)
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
