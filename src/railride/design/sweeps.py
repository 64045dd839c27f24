"""The sweep of the primary and secondary longitudinal weights and of named network constants.

A sweep evaluates one RMS response on the grid of every combination of its
axes: the two stage weights (``primary`` on ``k_1x, c_1x``, ``secondary``
on ``k_2x, c_2x``; a weight not swept stays 1, the vehicle as given) and
any named network constants (``inerter(b_2z = 2000.0)``,
:mod:`railride.vehicle.networks`) with their values in SI units.
"""

from __future__ import annotations
from dataclasses import dataclass, field
import numpy as np
from .._errors import ParameterError
from .._limits import MAX_GRID_CELLS, check_count
from .._results import plain
from ..comfort.naming import index_label as _index_label
from .._validate import positive_float, real_array
from ..vehicle.model import HalfVehicle
from ..vehicle.parameters import VehicleParameters
from ..comfort.indices import ride_index
from ..analysis.batched.affine import AffineHalfVehicle, check_weights, stage_coefficients
from ..analysis.batched.evaluator import ResponseEvaluator
from ..analysis.cases import SineCase, TrackCase, check_case

__all__ = ['SweepResult', 'sweep']



# ------------------------------------------------------------------- sweep
@dataclass(frozen=True)
class SweepResult:
    """A map of one RMS response over the weights and any named network constants.

    Attributes
    ----------
    primary, secondary : numpy.ndarray
        The weights swept, shapes (n_p,) and (n_s,) (``[1.0]``: held at the
        vehicle as given). [-]
    rms : numpy.ndarray
        RMS of the (weighted) output, shape (n_p, n_s) or, with constants,
        (n_p, n_s, n_1, ...), indexed ``[primary, secondary, constant...]``.
        [output unit]
    ride_index : numpy.ndarray
        Eq. (1) on ``rms``, the shape of ``rms``; a comfort index only where
        :attr:`index_key` names one (the paper pitch index for the
        unweighted body pitch, Sperling's W_z for a Sperling-weighted
        translational acceleration). [-]
    output, weighting : str
        The output and its weighting (None: unweighted).
    case : dict
        The excitation (``case``, and ``frequency_hz``/``amplitude``/``wheel``
        or ``track``/``speed_kmh``).
    unit : str
        Unit of ``rms``.
    evaluations : int
        Designs evaluated.
    constants : dict of str -> numpy.ndarray
        The named network constants swept, in axis order, each with its
        values (empty: the weights only). [N/m, N s/m or kg]
    constant_units : dict of str -> str
        The unit of each constant (``"N/m"``, ``"N s/m"``, ``"kg"``).
    """

    primary: np.ndarray
    secondary: np.ndarray
    rms: np.ndarray
    ride_index: np.ndarray
    output: str
    weighting: str | None
    case: dict
    unit: str = ""
    evaluations: int = field(default=0)
    constants: dict = field(default_factory=dict)
    constant_units: dict = field(default_factory=dict)

    @property
    def axes(self) -> dict:
        """Every axis of :attr:`rms` in order: ``primary``, ``secondary``, then the constants."""
        return {"primary": self.primary, "secondary": self.secondary, **self.constants}

    @property
    def index_key(self) -> str | None:
        """``"paper_pitch_index"`` or ``"sperling_wz"`` where Eq. (1) on this output is one, else None."""
        from ..comfort.naming import index_key

        return index_key(self.output, self.weighting, self.unit)

    @property
    def optimum(self) -> dict:
        """The grid point of the lowest RMS: weights, constants, rms and Eq. (1) on it.

        Eq. (1) is keyed ``ride_index`` here (the library's attribute name);
        :meth:`to_dict` names it by the index that applies.
        """
        r = np.where(np.isfinite(self.rms), self.rms, np.inf)
        at = np.unravel_index(int(np.argmin(r)), r.shape)
        out = {n: float(v[i]) for (n, v), i in zip(self.axes.items(), at)}
        return {**out, "rms": float(self.rms[at]), "ride_index": float(self.ride_index[at])}

    @property
    def at_bound(self) -> list:
        """The axes (``"primary"``, ``"secondary"``, constants) whose optimum is at an end of a swept range of several values."""
        o = self.optimum
        return [n for n, v in self.axes.items()
                if np.size(v) > 1 and o[n] in (float(np.min(v)), float(np.max(v)))]

    @property
    def warnings(self) -> list:
        """Plain-text warnings: an optimum on the bound of the swept range (as the optimizer warns)."""
        o = self.optimum
        out = []
        for n in self.at_bound:
            v = self.axes[n]
            end = "lower" if o[n] == float(np.min(v)) else "upper"
            what = f"{n} weights" if n in ("primary", "secondary") else f"{n} values"
            unit = f" {self.constant_units[n]}" if n in self.constant_units else ""
            out.append(f"The optimum lies on the {end} bound of the {what} swept ({o[n]:.4g}{unit}): the true "
                       f"optimum may be outside the range; widen it if that design is allowed.")
        return out

    def to_dict(self) -> dict:
        """Plain-data form (for JSON).

        ``at_bound`` and ``warnings`` as :attr:`at_bound`, :attr:`warnings`.
        ``constants`` maps each swept constant to its values and
        ``constant_units`` to its unit (both empty for the weights only);
        ``optimum`` holds every axis by its name, as ``optimize`` does.
        Eq. (1) on the RMS appears under the name of the index that applies
        (``paper_pitch_index``, ``sperling_wz``), in the map and in
        ``optimum``; for other outputs (e.g. a Wb/We-weighted or unweighted
        floor acceleration) it does not appear.
        """
        key = self.index_key
        o = self.optimum
        ri = o.pop("ride_index")
        d = {"primary": self.primary, "secondary": self.secondary, "constants": dict(self.constants),
             "constant_units": dict(self.constant_units), "rms": self.rms}
        if key is not None:
            o[key] = ri
            d[key] = self.ride_index
        d.update({"output": self.output, "weighting": self.weighting, "unit": self.unit, **self.case,
                  "optimum": o, "evaluations": self.evaluations, "at_bound": self.at_bound,
                  "warnings": self.warnings})
        return plain(d)

    def __str__(self) -> str:
        o = self.optimum
        w = f" ({self.weighting}-weighted)" if self.weighting else ""
        key = self.index_key
        ix = f", {_index_label(key)} {o['ride_index']:.4f}" if key else ""
        grid = " x ".join(f"{np.size(v)} {n}" for n, v in self.axes.items())
        at = ", ".join(f"{n} {o[n]:.4g}{' ' + self.constant_units[n] if n in self.constant_units else ''}"
                       for n in self.axes)
        return (f"Sweep of RMS {self.output}{w}, {self.case.get('case')} case: {grid}; optimum {at}: "
                f"RMS {o['rms']:.6g} {self.unit}{ix}")

    def plot(self, ax=None, significance_pct: float = 1.0):
        """Map of the RMS with contours in steps of ``significance_pct``, the optimum marked.

        Drawn by :func:`railride.plotting.design_plots.plot_sweep_map`, the
        contours at ``min * (1 + k significance_pct / 100)`` (see
        :func:`railride.plotting.study_plots.plot_weight_map`). A sweep
        with constants is drawn where one axis has several values
        (:func:`railride.plotting.design_plots.plot_sweep_line`: the RMS
        against it).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (default: a new figure).
        significance_pct : float
            Contour step, > 0. [%]

        Returns
        -------
        matplotlib.axes.Axes

        Raises
        ------
        ParameterError
            For a sweep with constants and more than one axis of several values.
        """
        from ..plotting.design_plots import plot_sweep_line, plot_sweep_map

        sig = positive_float("significance_pct", significance_pct, "%")
        if not self.constants:
            return plot_sweep_map(self, ax=ax, significance_pct=sig)
        swept = [n for n, v in self.axes.items() if np.size(v) > 1]
        if len(swept) > 1:
            raise ParameterError(f"plot: a sweep with named constants is drawn along one axis of several values; "
                                 f"got {len(swept)} ({', '.join(swept)})")
        name = swept[0] if swept else next(iter(self.constants))
        unit = self.constant_units.get(name, "-")
        return plot_sweep_line(self, name, unit, ax=ax)



def _check_axis(name, values):
    v = np.atleast_1d(real_array(name, values, finite=False, nonempty=False))
    if v.ndim != 1 or v.size == 0:
        raise ParameterError(f"{name}: expected a non-empty 1-D array of weights, got shape {v.shape}")
    check_weights(name, v)
    return v



def _check_constants(constants, params):
    """The named constants' axes (name -> values, SI) and units, checked against the vehicle's networks."""
    if constants is None:
        return {}, {}
    if not isinstance(constants, dict):
        raise ParameterError(f"constants: expected a dict of named network constant -> values [SI], got "
                             f"{type(constants).__name__}")
    known = params.networks.constants if params.networks is not None else {}
    units = {}
    if params.networks is not None:
        from ..vehicle.networks import GROUPS

        for g in GROUPS:
            stack = [params.networks[g].tree]
            while stack:
                node = stack.pop()
                if hasattr(node, "children"):
                    stack.extend(node.children)
                elif node.name in known and node.value is not None:
                    units[node.name] = _LEAF_UNITS[node.kind]
    axes = {}
    for name, values in constants.items():
        if not isinstance(name, str) or name not in known:
            raise ParameterError(f"constants: {name!r} is not a named constant of the vehicle's networks; "
                                 f"expected one of {', '.join(known) or '(none: name one, e.g. inerter(b_2z = 2000.0))'}")
        v = np.atleast_1d(real_array(name, values, finite=False, nonempty=False))
        if v.ndim != 1 or v.size == 0:
            raise ParameterError(f"{name}: expected a non-empty 1-D array of values [{units[name]}], got shape {v.shape}")
        bad = v[~(np.isfinite(v) & (v >= 0))]
        if bad.size:
            raise ParameterError(f"{name}: expected finite values >= 0 [{units[name]}], got {float(bad[0])!r}")
        axes[name] = v
    return axes, {n: units[n] for n in axes}


#: Units of a network leaf's coefficient, by kind.
_LEAF_UNITS = {"spring": "N/m", "damper": "N s/m", "inerter": "kg"}


def sweep(primary=(1.0,), secondary=(1.0,), case=None, output: str = "theta_c_ddot", weighting=None,
          executor=None, params: VehicleParameters | None = None, formulation: str = "lagrange",
          chunk_size: int | None = None, progress=None, method: str = "auto", constants=None) -> SweepResult:
    """RMS of one response over a grid of weights and named network constants.

    The grid is every combination of ``primary``, ``secondary`` and the
    values of each constant; the designs are evaluated together by the batch
    engine (:class:`~railride.analysis.batched.evaluator.ResponseEvaluator`; a vehicle
    with networks by its network engines, no loop over the designs).

    Parameters
    ----------
    primary, secondary : array_like
        Stage weights on (k_1x, c_1x) and (k_2x, c_2x), each >= 0; default
        ``(1.0,)``, the vehicle as given. [-]
    case : SineCase or TrackCase, optional
        The excitation, whole (:class:`~railride.analysis.SineCase`: a
        steady-state sine on one wheel; :class:`~railride.analysis.TrackCase`:
        the coherent four-wheel track input). Default ``SineCase()``, the
        paper's experiment (0.01 m at 1 Hz on ``z_w1``).
    output : str
        Model output, e.g. ``"theta_c_ddot"``. [its unit]
    weighting : str, optional
        Frequency weighting of the output, e.g. ``"We"``.
    executor : concurrent.futures.Executor, optional
        Runs the chunks (e.g. ``ProcessPoolExecutor`` or a dask
        ``Client.get_executor()``); default serial.
    params : VehicleParameters, optional
        Base vehicle whose longitudinal coefficients the weights multiply.
    formulation : {"lagrange", "paper"}
        Model formulation.
    chunk_size : int, optional
        Designs per chunk.
    progress : callable, optional
        Called with the number of designs finished after each chunk.
    method : {"auto", "residue", "frequency"}
        Track-case engine (see :class:`ResponseEvaluator`); ``"auto"``:
        exact residues for rational spectra (ERRI), the grid otherwise.
    constants : dict of str -> array_like, optional
        Named network constants of ``params`` (``inerter(b_2z = 2000.0)``)
        and their values, each finite and >= 0 (0 removes the element), in
        the unit of the element. [N/m, N s/m or kg]

    Returns
    -------
    SweepResult

    Raises
    ------
    ParameterError
        For a bad weight, an unknown constant or a bad value of one.

    Examples
    --------
    >>> r = sweep([0.0, 1.0], [0.0, 1.0])
    >>> r.rms.shape
    (2, 2)
    """
    wp = _check_axis("primary", primary)
    ws = _check_axis("secondary", secondary)
    base_params = VehicleParameters() if params is None else params
    if not isinstance(base_params, VehicleParameters):
        raise ParameterError(f"params: expected a VehicleParameters, got {type(base_params).__name__}")
    axes, units = _check_constants(constants, base_params)
    shape = (wp.size, ws.size) + tuple(v.size for v in axes.values())
    check_count(" x ".join(("primary", "secondary", *axes)), int(np.prod(shape)), MAX_GRID_CELLS, "grid cells")
    c = SineCase() if case is None else check_case(case)
    model = AffineHalfVehicle(base_params, formulation, constants=tuple(axes))
    ev = ResponseEvaluator([(output, weighting)], c, model,
                           **({"method": method} if isinstance(c, TrackCase) else {}))
    grid = np.meshgrid(wp, ws, *axes.values(), indexing="ij")
    theta = stage_coefficients(model.base[:4], grid[0].ravel(), grid[1].ravel())
    if axes:
        theta = np.hstack([theta, np.column_stack([g.ravel() for g in grid[2:]])])
    rms = ev.rms(theta, executor=executor, chunk_size=chunk_size, progress=progress)[0].reshape(shape)
    unit = HalfVehicle(model.params, formulation).output_unit(output)
    return SweepResult(wp, ws, rms, ride_index(rms, nonfinite="propagate"), output, ev.signals[0][1], c.to_dict(),
                       unit, int(theta.shape[0]), axes, units)
