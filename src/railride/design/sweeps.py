"""The 2-D sweep of the primary and secondary longitudinal weights.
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
    """A map of one RMS response over primary and secondary weights.

    Attributes
    ----------
    primary, secondary : numpy.ndarray
        The weights swept, shapes (n_p,) and (n_s,). [-]
    rms : numpy.ndarray
        RMS of the (weighted) output, shape (n_p, n_s), indexed
        ``[primary, secondary]``. [output unit]
    ride_index : numpy.ndarray
        Eq. (1) on ``rms``, shape (n_p, n_s); a comfort index only where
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

    @property
    def index_key(self) -> str | None:
        """``"paper_pitch_index"`` or ``"sperling_wz"`` where Eq. (1) on this output is one, else None."""
        from ..comfort.naming import index_key

        return index_key(self.output, self.weighting, self.unit)

    @property
    def optimum(self) -> dict:
        """The grid point of the lowest RMS: weights, rms and Eq. (1) on it.

        Eq. (1) is keyed ``ride_index`` here (the library's attribute name);
        :meth:`to_dict` names it by the index that applies.
        """
        r = np.where(np.isfinite(self.rms), self.rms, np.inf)
        i, j = np.unravel_index(int(np.argmin(r)), r.shape)
        return {"primary": float(self.primary[i]), "secondary": float(self.secondary[j]),
                "rms": float(self.rms[i, j]), "ride_index": float(self.ride_index[i, j])}

    @property
    def at_bound(self) -> list:
        """The weights (``"primary"``, ``"secondary"``) whose optimum is at an end of a swept range of several values."""
        o = self.optimum
        return [n for n, v in (("primary", self.primary), ("secondary", self.secondary))
                if np.size(v) > 1 and o[n] in (float(np.min(v)), float(np.max(v)))]

    @property
    def warnings(self) -> list:
        """Plain-text warnings: an optimum on the bound of the swept range (as the optimizer warns)."""
        o = self.optimum
        out = []
        for n in self.at_bound:
            v = getattr(self, n)
            end = "lower" if o[n] == float(np.min(v)) else "upper"
            out.append(f"The optimum lies on the {end} bound of the {n} weights swept ({o[n]:.4g}): the true "
                       f"optimum may be outside the range; widen it if that design is allowed.")
        return out

    def to_dict(self) -> dict:
        """Plain-data form (for JSON).

        ``at_bound`` and ``warnings`` as :attr:`at_bound`, :attr:`warnings`.
        Eq. (1) on the RMS appears under the name of the index that applies
        (``paper_pitch_index``, ``sperling_wz``) and, deprecated, as
        ``ride_index`` -- in the map and in ``optimum``; for other outputs
        (e.g. a Wb/We-weighted or unweighted floor acceleration) neither
        appears.
        """
        key = self.index_key
        o = self.optimum
        ri = o.pop("ride_index")
        d = {"primary": self.primary, "secondary": self.secondary, "rms": self.rms}
        if key is not None:
            o[key] = o["ride_index"] = ri
            d[key] = self.ride_index
            d["ride_index"] = self.ride_index
        d.update({"output": self.output, "weighting": self.weighting, "unit": self.unit, **self.case,
                  "optimum": o, "evaluations": self.evaluations, "at_bound": self.at_bound,
                  "warnings": self.warnings})
        return plain(d)

    def __str__(self) -> str:
        o = self.optimum
        w = f" ({self.weighting}-weighted)" if self.weighting else ""
        key = self.index_key
        ix = f", {_index_label(key)} {o['ride_index']:.4f}" if key else ""
        return (f"Sweep of RMS {self.output}{w}, {self.case.get('case')} case: {len(self.primary)} x "
                f"{len(self.secondary)} weights; optimum primary {o['primary']:.4g}, secondary "
                f"{o['secondary']:.4g}: RMS {o['rms']:.6g} {self.unit}{ix}")

    def plot(self, ax=None, levels: int = 15, significance_pct: float = 1.0):
        """Map of the RMS with contours in steps of ``significance_pct``, the optimum marked.

        Drawn by :func:`railride.plotting.design_plots.plot_sweep_map`, the
        contours at ``min * (1 + k significance_pct / 100)`` (see
        :func:`railride.plotting.study_plots.plot_weight_map`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (default: a new figure).
        levels : int
            Kept for compatibility; the contour levels follow
            ``significance_pct`` (at most 12 steps).
        significance_pct : float
            Contour step, > 0. [%]

        Returns
        -------
        matplotlib.axes.Axes
        """
        from ..plotting.design_plots import plot_sweep_map

        sig = positive_float("significance_pct", significance_pct, "%")
        return plot_sweep_map(self, ax=ax, significance_pct=sig)



def _check_axis(name, values):
    v = np.atleast_1d(real_array(name, values, finite=False, nonempty=False))
    if v.ndim != 1 or v.size == 0:
        raise ParameterError(f"{name}: expected a non-empty 1-D array of weights, got shape {v.shape}")
    check_weights(name, v)
    return v



def sweep(primary, secondary, case=None, output: str = "theta_c_ddot", weighting=None,
          executor=None, params: VehicleParameters | None = None, formulation: str = "lagrange",
          chunk_size: int | None = None, progress=None, method: str = "auto") -> SweepResult:
    """RMS of one response over a grid of primary and secondary weights.

    Parameters
    ----------
    primary, secondary : array_like
        Stage weights on (k_1x, c_1x) and (k_2x, c_2x), each >= 0. [-]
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

    Returns
    -------
    SweepResult

    Examples
    --------
    >>> r = sweep([0.0, 1.0], [0.0, 1.0])
    >>> r.rms.shape
    (2, 2)
    """
    wp = _check_axis("primary", primary)
    ws = _check_axis("secondary", secondary)
    check_count("primary x secondary", wp.size * ws.size, MAX_GRID_CELLS, "grid cells")
    c = SineCase() if case is None else check_case(case)
    model = AffineHalfVehicle(params, formulation)
    ev = ResponseEvaluator([(output, weighting)], c, model,
                           **({"method": method} if isinstance(c, TrackCase) else {}))
    P, S = np.meshgrid(wp, ws, indexing="ij")
    theta = stage_coefficients(model.base, P.ravel(), S.ravel())
    rms = ev.rms(theta, executor=executor, chunk_size=chunk_size, progress=progress)[0].reshape(P.shape)
    unit = HalfVehicle(model.params, formulation).output_unit(output)
    return SweepResult(wp, ws, rms, ride_index(rms, nonfinite="propagate"), output, ev.signals[0][1], c.to_dict(),
                       unit, int(theta.shape[0]))
