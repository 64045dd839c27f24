"""The maps of passive design: a weight sweep and an optimization's grid check.

:meth:`railride.design.SweepResult.plot` and
:meth:`railride.design.OptimizationResult.plot` delegate here. Both draw the
map with :func:`~railride.plotting.study_plots.plot_weight_map` (contours in
steps of the significance threshold) and mark the optimum with a star kept
inside the axes.
"""

from __future__ import annotations

import numpy as np

from .._validate import provides
from .study_plots import plot_weight_map

__all__ = ["plot_sweep_map", "plot_sweep_line", "plot_optimization_map", "plot_pareto_front"]


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=(6, 5.2), layout="constrained")[1]


def _mark_optimum(ax, optimum: dict, label: str) -> None:
    """The optimum as a red star at (secondary, primary)."""
    ax.plot([optimum["secondary"]], [optimum["primary"]], marker="*", ms=14, color="#d62728",
            markeredgecolor="white", ls="none", zorder=6, label=label)


def _keep_inside(ax, secondary, primary) -> None:
    """Pad the axes limits so that markers on the grid's edge sit inside the axes, not on the frame."""
    for lim, v in ((ax.set_xlim, secondary), (ax.set_ylim, primary)):
        v = np.asarray(v, float)
        lo, hi = float(np.min(v)), float(np.max(v))
        pad = 0.04 * (hi - lo) if hi > lo else 0.5
        lim(lo - pad, hi + pad)


def _finish(ax, title: str) -> None:
    """The title, readable ticks, and the legend below the axes (off the map)."""
    ax.set_title(title, fontsize=8.5)
    ax.tick_params(labelsize=8)
    ax.xaxis.label.set_fontsize(9)
    ax.yaxis.label.set_fontsize(9)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), fontsize=8, frameon=False)


def plot_pareto_front(front, ax=None):
    """Every grid design (grey dots) and the Pareto front (line): Eq. (1) on the objective against the other measure.

    Parameters
    ----------
    front : railride.design.ParetoFront
        Front and every grid design, ride index and the second measure.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default a new 6 x 4.5 in figure).

    Returns
    -------
    matplotlib.axes.Axes
    """
    provides("front", front, ("all_value", "all_ride_index", "value", "ride_index", "against", "unit", "index_label"),
             "a ParetoFront (pareto_front)")
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(front.all_value, front.all_ride_index, ".", color="0.7", ms=3, label="designs (grid)")
    ax.plot(front.value, front.ride_index, "o-", color="C3", ms=4, label="Pareto front")
    ax.set_xlabel(f"{front.against} [{front.unit}]")
    ax.set_ylabel(f"{front.index_label} [-]")
    ax.legend(fontsize=8)
    return ax


def plot_sweep_map(result, ax=None, significance_pct: float = 1.0):
    """Map of a sweep's RMS over the weights, contoured in steps of ``significance_pct``.

    A grid of one row or one column is drawn as coloured points instead.

    Parameters
    ----------
    result : railride.design.SweepResult
        The sweep.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure).
    significance_pct : float
        Contour step, checked by the caller (> 0). [%]

    Returns
    -------
    matplotlib.axes.Axes
    """
    from ..comfort.naming import index_label

    provides("result", result, ("primary", "secondary", "rms", "optimum", "index_key", "unit", "weighting",
                                "output", "case"), "a SweepResult (sweep)")

    ax = _axes(ax)
    unit = (result.unit or "").split(" ")[0]
    w = f", {result.weighting}-weighted" if result.weighting else ""
    o = result.optimum
    key = result.index_key
    if result.primary.size > 1 and result.secondary.size > 1:
        plot_weight_map(result.primary, result.secondary, result.rms, None, significance_pct,
                        f"RMS {result.output}{w} [{unit}]", ax=ax)
        note = ax.get_title()
    else:
        X, Y = np.meshgrid(result.secondary, result.primary)
        sc = ax.scatter(X.ravel(), Y.ravel(), c=np.asarray(result.rms).ravel(), cmap="viridis")
        ax.figure.colorbar(sc, ax=ax, label=f"RMS {result.output}{w} [{unit}]")
        ax.set_xlabel("secondary longitudinal weight [-]")
        ax.set_ylabel("primary longitudinal weight [-]")
        note = "grid of one row or column"
    what = f"{index_label(key)} {o['ride_index']:.4f}" if key else f"RMS {o['rms']:.4g} {unit}"
    _mark_optimum(ax, o, f"optimum: primary {o['primary']:.3g}, secondary {o['secondary']:.3g}, {what}")
    _keep_inside(ax, result.secondary, result.primary)
    _finish(ax, f"RMS of {result.output}{w} ({result.case['case']} case)\n{note}")
    return ax


def plot_sweep_line(result, axis: str, unit: str, ax=None):
    """A sweep's RMS against one axis (a named network constant or a weight), the optimum marked.

    Parameters
    ----------
    result : railride.design.SweepResult
        The sweep; every other axis has one value.
    axis : str
        The axis drawn (a key of ``result.axes``).
    unit : str
        Its unit (``"-"`` for a weight).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure).

    Returns
    -------
    matplotlib.axes.Axes
    """
    from ..comfort.naming import index_label

    provides("result", result, ("axes", "rms", "optimum", "index_key", "unit", "weighting", "output", "case"),
             "a SweepResult (sweep)")
    ax = _axes(ax)
    x = np.asarray(result.axes[axis], float)
    y = np.asarray(result.rms, float).reshape(x.size)
    ru = (result.unit or "").split(" ")[0]
    w = f", {result.weighting}-weighted" if result.weighting else ""
    o = result.optimum
    key = result.index_key
    what = f"{index_label(key)} {o['ride_index']:.4f}" if key else f"RMS {o['rms']:.4g} {ru}"
    ax.plot(x, y, "o-", color="C0", ms=3, label="designs swept")
    ax.plot([o[axis]], [o["rms"]], marker="*", ms=14, color="#d62728", markeredgecolor="white", ls="none",
            zorder=6, label=f"optimum: {axis} {o[axis]:.4g} {unit}, {what}")
    ax.set_xlabel(f"{axis} [{unit}]")
    ax.set_ylabel(f"RMS {result.output}{w} [{ru}]")
    _finish(ax, f"RMS of {result.output}{w} ({result.case['case']} case)")
    return ax


def plot_optimization_map(result, ax=None, significance_pct: float | None = None):
    """Map of an optimization's objective over its grid check, both optima marked.

    Infeasible grid points are hatched; the grid's best design is a ring.

    Parameters
    ----------
    result : railride.design.OptimizationResult
        A stage-variable result with a grid check (checked by the caller).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure).
    significance_pct : float, optional
        Contour step (default the result's own threshold). [%]

    Returns
    -------
    matplotlib.axes.Axes
    """
    provides("result", result, ("grid", "objective", "optimum", "significance_pct", "index_key", "index_label",
                                "ride_index", "grid_check", "case"), "an OptimizationResult (optimize_dampers)")
    ax = _axes(ax)
    sig = result.significance_pct if significance_pct is None else significance_pct
    g = result.grid
    shape = (len(g.axes[0]), len(g.axes[1]))
    v = np.asarray(g.evaluation.values[result.objective["name"]], float).reshape(shape)
    plot_weight_map(g.axes[0], g.axes[1], v, None, sig,
                    f"RMS {result.objective['name']} [{result.objective['unit']}]", ax=ax)
    note = ax.get_title()
    X, Y = np.meshgrid(g.axes[1], g.axes[0])
    feas = g.evaluation.feasible.reshape(shape)
    if not np.all(feas):
        ax.contourf(X, Y, (~feas).astype(float), levels=[0.5, 1.5], colors="none", hatches=["//"])
    lab = result.index_label if result.index_key else "RMS"
    val = result.ride_index if result.index_key else result.objective["value"]
    _mark_optimum(ax, result.optimum, f"optimizer: {lab} {val:.4g}")
    if result.grid_check and result.grid_check.get("best"):
        b = result.grid_check["best"]
        gval = result.grid_check["ride_index"] if result.index_key else result.grid_check.get("objective")
        ax.plot([b["secondary"]], [b["primary"]], "o", color="white", mec="k", mfc="none", ms=10,
                ls="none", label=f"grid best: {lab} {gval:.4g}", zorder=6)
    _keep_inside(ax, g.axes[1], g.axes[0])
    _finish(ax, f"objective {result.objective['name']} ({result.case['case']} case)\n{note}")
    return ax
