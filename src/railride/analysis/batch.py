"""Fast evaluation of many damper designs at once, and the 2-D weight sweep.

The mass matrix does not depend on the longitudinal suspension, and the
stiffness, damping, input and output matrices are *affine* in the four
longitudinal coefficients ``theta = (k_1x, c_1x, k_2x, c_2x)``::

    K(theta) = K0 + sum_i theta_i K_i        (likewise C, K_u, C_u, outputs)

:class:`AffineHalfVehicle` takes ``K0`` from a :class:`~railride.vehicle.model.HalfVehicle`
built with the four coefficients set to zero and each ``K_i`` from one built
with a unit coefficient, so no matrix is typed twice. Many designs are then
evaluated with batched linear algebra (:class:`ResponseEvaluator`):

* sine case (the paper's experiment): one batched n x n complex solve per
  design (n degrees of freedom) at the excitation frequency; the steady-state RMS of a sine of
  amplitude ``A`` is ``|H(j 2 pi f)| A / sqrt(2)``;
* track case, ``method="residue"`` (default for rational spectra such as
  ERRI): the exact variance without a frequency grid. With the shaping
  filter ``G`` of :meth:`railride.track.TrackSpectrum.shaping_filter`,
  wheel ``i``'s branch ``T_i = W H_i G`` is strictly proper (``G`` has
  relative degree 2, ``H_i`` at most ``E s``), so
  ``T_i(s) = sum_k r_ik / (s - lambda_k)`` over the poles of the plant, the
  filter and the weighting, and by residues (closing the contour in the
  left half-plane, ``d = tau_j - tau_i >= 0``)::

      (1/2 pi) int T_i(jw) T_j(-jw) e^(jwd) dw
          = - sum_k sum_l r_ik r_jl e^(lambda_k d) / (lambda_k + lambda_l)

  summed over the wheel pairs (:func:`residue_variance`). Per design: one
  batched eigendecomposition per block of the (reduced) state matrix (the
  model's exact symmetries split it, :meth:`AffineHalfVehicle.modal_blocks`;
  blocks no output sees are left out, a block no design changes is
  decomposed once per evaluator) and
  ``O(L^2)`` arithmetic, ``L ~ 26`` poles. Rigid-body modes (zero
  longitudinal weights: ``K n = C n = 0``, uncontrollable by the track) are
  removed exactly before the eigendecomposition by a mass-orthogonal
  projection. A design whose residues are not accurate (eigenvector
  matrix ill conditioned, a marginal pole seen by the output, nearly
  coincident poles) falls back to the grid engine below;
* track case, ``method="frequency"`` (any spectrum; FRA spectra with their
  sharp band, tables): per design one eigendecomposition of the 2n x 2n
  state matrix (n degrees of freedom), then a shared frequency grid in modal form
  ``q(s) = V_q (s - Lambda)^-1 V^-1 [0; M^-1 F(s)]`` with
  ``F(s) = (K_u + s C_u) p(s)`` and ``p(s)`` the delayed wheel inputs.
  Designs whose eigenvector matrix is ill conditioned fall back to a direct
  solve of ``(K + s C + s^2 M) Q = F(s)`` at every frequency.

A grid is split into chunks; any :class:`concurrent.futures.Executor`
(a ``ProcessPoolExecutor``, or a dask.distributed ``Client.get_executor()``)
runs the chunks.
"""

from __future__ import annotations
import math
from dataclasses import dataclass, field
import numpy as np
from .._errors import ArgumentTypeError, ModelError, ParameterError, TrackError
from .._lti import MODAL_COND, marginal_modes, modal_form, system_scale, second_order_realization, second_order_response, sine_steady_state
from .._validate import describe, instance_of, positive_float, real_number
from ..vehicle.model import HalfVehicle
from ._spectral import check_grid, integration_grid, psd_variance
from ._batch_linalg import exceeds as _exceeds, modal_inputs as _modal_inputs
from ._batch_linalg import solve_each as _solve_each
from .affine import AffineHalfVehicle
from .residue import branch_residues, conjugate_closed, filter_fractions, residue_terms, weighting_fractions, weighting_gain

__all__ = ['CASES', 'TRACK_METHODS', 'SineCase', 'TrackCase', 'check_case', 'ResponseEvaluator', 'SineEvaluator',
           'GridEvaluator', 'ResidueEvaluator']


#: Excitation cases of a sweep.
CASES = ("sine", "track")


#: Engines of the track case: ``"auto"`` (residue for rational spectra,
#: else frequency), ``"residue"`` (exact, no grid), ``"frequency"`` (grid).
TRACK_METHODS = ("auto", "residue", "frequency")


#: Memory budget for one chunk's modal arrays. [bytes]
_CHUNK_BYTES = 32e6


#: Residue engine: singular values of the mass-normalised ``[K; C]`` (each
#: scaled to unit largest entry) below this mark rigid-body directions.
_RIGID_TOL = 1e-10


#: Residue engine: a pole the classifier :func:`railride._lti.marginal_modes`
#: calls marginal is dropped if its residues are below
#: ``_MARGINAL_RESIDUE`` of the largest, else the design falls back.

_MARGINAL_RESIDUE = 1e-10


#: Residue engine: a design falls back to the grid engine where the a-priori
#: roundoff bound of its variance, ``eps cond(V) sum|terms| / variance``,
#: exceeds this; below it the residue value is at least as accurate as the
#: grid's (~3e-5). The bound is pessimistic: nearly coincident poles give
#: bounds of 1e-4 with actual errors of 1e-9 (checked against the covariance method of track_response_rms).
_RESIDUE_RTOL = 1e-5


#: Residue engine: a block whose output columns are below this fraction of
#: the output row's largest entry is not seen by that output (roundoff of
#: the block rotation; see ``ResponseEvaluator._seen_blocks``). [-]
_UNSEEN_TOL = 1e-12


#: Residue engine: designs per chunk.
_RESIDUE_CHUNK = 1024


# --------------------------------------------------------------------- cases
@dataclass(frozen=True)
class SineCase:
    """Steady-state sine on one wheel (the paper: 0.01 m at 1 Hz on z_w1).

    Parameters
    ----------
    frequency_hz : float
        Excitation frequency, > 0. [Hz]
    amplitude : float
        Displacement amplitude, > 0. [m]
    wheel : str
        The excited wheel input, one of the model's inputs (the
        half-vehicle's ``z_w1..z_w4, x_w1..x_w4``).
    """

    frequency_hz: float = 1.0
    amplitude: float = 0.01
    wheel: str = "z_w1"

    def __post_init__(self):
        object.__setattr__(self, "frequency_hz", positive_float("frequency_hz", self.frequency_hz, "Hz"))
        object.__setattr__(self, "amplitude", positive_float("amplitude", self.amplitude, "m"))
        if self.wheel not in HalfVehicle.inputs:
            raise ParameterError(
                f"wheel {self.wheel!r}: unknown; expected one of {', '.join(HalfVehicle.inputs)}")

    def to_dict(self):
        return {"case": "sine", "frequency_hz": self.frequency_hz,
                "amplitude": self.amplitude, "wheel": self.wheel}


@dataclass(frozen=True)
class TrackCase:
    """Coherent four-wheel random track input (exact wheelbase delays).

    The spectrum is resolved once, here (:func:`railride.track.load_track`),
    and every engine uses :attr:`spectrum`.

    Parameters
    ----------
    track : str or TrackSpectrum
        Track spectrum: a name of :func:`railride.track.track_spectrum`
        (e.g. ``"erri-low"``), a CSV table, or a
        :class:`~railride.track.TrackSpectrum`.
    speed_kmh : float
        Running speed, > 0. [km/h]

    Attributes
    ----------
    spectrum : TrackSpectrum
        The resolved spectrum.
    """

    track: object = "erri-low"
    speed_kmh: float = 120.0
    spectrum: object = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        from ..track.spectra import load_track

        object.__setattr__(self, "speed_kmh", positive_float("speed_kmh", self.speed_kmh, "km/h"))
        object.__setattr__(self, "spectrum", load_track(self.track))

    @property
    def track_name(self) -> str:
        """The track as given if a name or path, else the spectrum's name."""
        return self.track if isinstance(self.track, str) else self.spectrum.name

    def to_dict(self):
        return {"case": "track", "track": self.track_name, "speed_kmh": self.speed_kmh}


def check_case(case, name: str = "case"):
    """Check that ``case`` is an excitation case object.

    Parameters
    ----------
    case : SineCase or TrackCase
        The excitation.
    name : str
        The argument's name, for the message.

    Returns
    -------
    SineCase or TrackCase
        ``case``.
    """
    if not isinstance(case, (SineCase, TrackCase)):
        raise ParameterError(f"{name}: expected a SineCase or a TrackCase (railride.analysis), got {describe(case)}")
    return case


# -------------------------------------------------------------- evaluator
def _signal_list(signals):
    if isinstance(signals, str) or not isinstance(signals, (list, tuple)):
        raise ArgumentTypeError(f"signals: expected a list of output names or (output, weighting) pairs, "
                                f"got {type(signals).__name__} {describe(signals)}")
    out = []
    for i, s in enumerate(signals):
        if isinstance(s, str):
            s = (s, None)
        if not (isinstance(s, (list, tuple)) and len(s) == 2 and isinstance(s[0], str)
                and (s[1] is None or isinstance(s[1], str))):
            raise ArgumentTypeError(f"signals[{i}]: expected an output name or an (output, weighting) pair of "
                                    f"strings, got {describe(s)}")
        o, w = s
        out.append((str(o), None if w in (None, "none", "") else str(w)))
    if not out:
        raise ModelError("signals: expected at least one (output, weighting) pair, got none")
    return out


class ResponseEvaluator:
    """RMS responses of many designs at once, for one excitation case.

    The entry of the batched engines: ``ResponseEvaluator(signals, case,
    ...)`` returns the evaluator of the engine that applies, one class per
    engine: :class:`SineEvaluator` (sine case), :class:`GridEvaluator`
    (track case, ``method="frequency"``) or :class:`ResidueEvaluator`
    (track case, ``method="residue"``, falling back to the grid engine
    design by design). They share this class's :meth:`rms` (chunks,
    executor, progress).

    Parameters
    ----------
    signals : sequence of str or (str, str or None)
        Outputs to evaluate, each optionally with a frequency weighting name
        (see :func:`railride.comfort.filters.weighting_response`).
    case : SineCase or TrackCase
        The excitation.
    model : AffineHalfVehicle, optional
        The affine model (default: Table 2, Lagrange formulation).
    frequency_hz : array_like, optional
        Track case only: override the integration grid of the
        ``"frequency"`` engine. [Hz]
    method : {"auto", "residue", "frequency"}
        Track case only. ``"residue"``: exact variance by residues, for
        rational spectra (:attr:`railride.track.TrackSpectrum.is_rational`,
        e.g. ERRI); ``"frequency"``: quadrature on a shared grid, for any
        spectrum; ``"auto"`` (default): ``"residue"`` where it applies,
        else ``"frequency"``.
    cond_limit : float
        Grid engine: above this estimate of ``cond(V)`` (the eigenvector
        matrix of a design) the design is evaluated by direct solves instead
        of the modal form (default :data:`railride._lti.MODAL_COND`, the rule of
        :func:`railride._lti.modal_form`; 0: always). [-]
    residue_rtol : float
        Residue engine: a design falls back to the grid engine where the
        roundoff bound of its variance exceeds this fraction of it (default
        :data:`_RESIDUE_RTOL`; negative: every design falls back). [-]

    Attributes
    ----------
    method : str or None
        The track engine in use (None in the sine case).

    Notes
    -----
    Sine case: RMS of the steady state, ``|W(j w)| |H(j w)| A / sqrt(2)``.
    Track case, ``"residue"``: ``RMS^2`` of :func:`residue_variance` on the
    branches ``W H_i G`` (``G`` the spectrum's shaping filter), exact up to
    roundoff like ``track_response_rms(..., method="covariance")``; designs
    whose residues are not accurate to ``residue_rtol`` use the
    ``"frequency"`` engine. Track case, ``"frequency"``: ``RMS^2 =
    integral |W|^2 |sum_i H_i e^(-j w tau_i)|^2 S df`` by the engine of
    :mod:`railride.analysis._spectral` (grid, ripple band, quadrature,
    tail), the one :func:`railride.analysis.random_response.track_response_rms`
    uses, on one grid for every design: that of the base design.
    """


    def __new__(cls, signals=None, case=None, model=None, frequency_hz=None, method: str = "auto", *args, **kwargs):
        if cls is not ResponseEvaluator:            # an engine class, or unpickling
            return super().__new__(cls)
        if isinstance(case, SineCase):
            return super().__new__(SineEvaluator)
        if not isinstance(case, TrackCase):
            raise ParameterError(f"case: expected a SineCase or TrackCase, got {case!r}")
        engine, setup = _track_engine(case, _signal_list(signals), frequency_hz, method)
        if engine is ResidueEvaluator and getattr(model, "has_networks", False):
            engine = NetworkResidueEvaluator
        obj = super().__new__(engine)
        obj._residue_setup = setup
        return obj

    def __init__(self, signals, case, model: AffineHalfVehicle | None = None, frequency_hz=None,
                 method: str = "auto", cond_limit: float = MODAL_COND, residue_rtol: float = _RESIDUE_RTOL):
        self.model = model if model is not None else AffineHalfVehicle()
        instance_of("model", self.model, AffineHalfVehicle)
        self.case = case
        self.signals = _signal_list(signals)
        self.outputs = sorted({o for o, _ in self.signals}, key=self.model.output_index)
        self._sig_out = np.array([self.outputs.index(o) for o, _ in self.signals])
        self.method = None
        self.cond_limit = real_number("cond_limit", cond_limit, finite=False)
        self.residue_rtol = real_number("residue_rtol", residue_rtol, finite=False)
        self._setup(frequency_hz)

    def _setup(self, frequency_hz):                  # the engine's own set-up
        raise NotImplementedError

    def _rms_chunk(self, theta):                     # the engine: RMS of one chunk, (n_signals, N)
        raise NotImplementedError

    def default_chunk(self) -> int:
        """Designs per chunk of :meth:`rms` when none is given."""
        raise NotImplementedError

    # -------------------------------------------------------------- public
    @property
    def n_signals(self) -> int:
        return len(self.signals)

    def rms(self, theta, executor=None, chunk_size: int | None = None, progress=None) -> np.ndarray:
        """RMS of every signal for designs ``theta``.

        Parameters
        ----------
        theta : array_like
            Designs ``(k_1x, c_1x, k_2x, c_2x)``, shape (N, 4). [SI]
        executor : concurrent.futures.Executor, optional
            Runs the chunks (default: serially in this process).
        chunk_size : int, optional
            Designs per chunk (default: 1024 for the residue engine, else by
            a memory budget of ~32 MB).
        progress : callable, optional
            Called with the number of designs finished after each chunk.

        Returns
        -------
        numpy.ndarray
            Shape (n_signals, N), in each output's unit (weighted if a
            weighting is given). ``inf`` where the response is unbounded
            (an unstable design seen by the output; with the grid engine,
            an undamped mode excited at a grid frequency).
        """
        theta = self.model.check_theta(theta)
        n = theta.shape[0]
        if chunk_size is None:
            chunk_size = self.default_chunk()
        if not (isinstance(chunk_size, (int, np.integer)) and chunk_size >= 1):
            raise ParameterError(f"chunk_size: expected an integer >= 1, got {chunk_size!r}")
        chunks = [theta[i:i + chunk_size] for i in range(0, n, chunk_size)]
        if executor is None:
            parts = []
            for c in chunks:
                parts.append(self._rms_chunk(c))
                if progress is not None:
                    progress(len(c))
        else:
            # the serial path's chunks (hence the same numbers), one task each, the evaluator
            # unpickled once per worker (:func:`railride._executors.map_chunks`)
            from .._executors import map_chunks

            parts = map_chunks(executor, self, "_rms_chunk", chunks, progress, [len(c) for c in chunks])
        return np.concatenate(parts, axis=1) if parts else np.zeros((self.n_signals, 0))



class SineEvaluator(ResponseEvaluator):
    """The sine engine: one batched n x n complex solve per design at the excitation frequency.

    The steady-state RMS of a sine of amplitude ``A`` is ``|W| |H| A / sqrt(2)``
    (:func:`railride._lti.sine_steady_state`), ``H`` by
    :func:`railride._lti.second_order_response`. Built by
    :class:`ResponseEvaluator` for a :class:`SineCase`.
    """

    def _setup(self, frequency_hz):
        case = self.case
        f = np.array([case.frequency_hz])
        if case.wheel not in self.model.inputs:
            raise ParameterError(
                f"wheel {case.wheel!r}: unknown; expected one of {', '.join(self.model.inputs)}")
        self._jin = self.model.inputs.index(case.wheel)
        self._sine_gain = np.array([weighting_gain(w, f)[0] if w else 1.0 for _, w in self.signals])

    def default_chunk(self) -> int:
        """Designs per chunk of :meth:`rms` when none is given."""
        return 4096

    def _rms_chunk(self, theta):
        m = self.model
        K, C, Ku, Cu = m.matrices(theta)
        Cq, Cv, Ca, Du, Dv = m.output_matrices(self.outputs, theta)
        j = slice(self._jin, self._jin + 1)
        M = m.mass(theta) if m.has_networks else m.M
        Y = second_order_response(2j * np.pi * self.case.frequency_hz, M, K, C, Ku[:, :, j], Cu[:, :, j],
                                  Cq, Cv, Ca, Du[:, :, j], Dv[:, :, j], solve=_solve_each)[:, :, 0]  # (N, n_out)
        return sine_steady_state(Y.T[self._sig_out], self.case.amplitude, self._sine_gain[:, None])[1]



def _track_engine(case, signals, frequency_hz, method):
    """The engine class of a track case, and the residue engine's set-up (or None).

    ``"auto"``: the residue engine for a rational spectrum without a given
    grid, unless a weighting has no simple-pole partial fractions (e.g.
    repeated poles); else the grid engine.
    """
    if method not in TRACK_METHODS:
        raise ParameterError(f"method: expected one of {', '.join(TRACK_METHODS)}, got {method!r}")
    spectrum = case.spectrum
    for _, w in signals:                   # validates every weighting name
        if w:
            weighting_gain(w, [1.0])
    if method == "residue" and frequency_hz is not None:
        raise ParameterError("frequency_hz: a grid is only used by method 'frequency'; got a grid "
                             "with method 'residue'")
    if method == "residue" and not spectrum.is_rational:
        raise TrackError(f"method 'residue': track {spectrum.name!r} is not a rational spectrum "
                         f"bounded at zero wavenumber without band limits; expected e.g. erri-low, "
                         f"or method 'frequency'")
    requested = method
    if method == "auto":
        method = "residue" if frequency_hz is None and spectrum.is_rational else "frequency"
    if method == "residue":
        try:
            filt = filter_fractions(spectrum, case.speed_kmh)
            fractions = {w: weighting_fractions(w) for w in {w for _, w in signals if w}}
            # the plant's poles are those of a real matrix (exact conjugate pairs): the residue
            # sum can run over half of them where the filter's and the weighting's do too
            conjugate = {w: conjugate_closed(filt) and (w is None or conjugate_closed(fractions[w]))
                         for w in {w for _, w in signals}}
            return ResidueEvaluator, (filt, fractions, conjugate)
        except ModelError:
            if requested == "residue":
                raise
    return GridEvaluator, None                 # e.g. a weighting with repeated poles


class GridEvaluator(ResponseEvaluator):
    """The grid engine of the track case: a shared frequency grid in modal form.

    Per design one modal form of the 2n x 2n state matrix
    (:func:`railride._lti.modal_form`), then ``H(s) = C V (s - Lambda)^-1
    V^-1 B + D + E s`` on the grid of the base design, the coherent sum
    (:func:`~railride.analysis.random_response.coherent_sum`) and the
    quadrature of :mod:`railride.analysis._spectral`; a design whose modal
    form is not usable gets a direct solve
    (:func:`railride._lti.second_order_response`) at every frequency. Built
    by :class:`ResponseEvaluator` for a :class:`TrackCase` with
    ``method="frequency"`` (any spectrum).
    """

    def _setup(self, frequency_hz):
        from ..track.spectra import speed_ms

        case = self.case
        self._spectrum = case.spectrum
        self.delays = np.asarray(self.model.wheel_offsets() / speed_ms(case.speed_kmh), dtype=float)
        self._grid_override = None if frequency_hz is None else np.asarray(frequency_hz, dtype=float)
        self._grid_ready = False
        self.method = "frequency"
        self._setup_grid()

    def default_chunk(self) -> int:
        """Designs per chunk of :meth:`rms` when none is given (a memory budget of ~32 MB)."""
        self._setup_grid()
        n_f = self._s.size
        per_design = 16.0 * n_f * (2 * self.model.M.shape[0] + 10 * len(self.outputs))
        return int(max(8, min(512, _CHUNK_BYTES // per_design)))

    def _rms_chunk(self, theta):
        return self._track_chunk(theta)

    @property
    def frequency_hz(self) -> np.ndarray:
        """The grid of the ``"frequency"`` engine (the residue engine's fallback). [Hz]"""
        self._setup_grid()
        return self._f

    def _setup_grid(self):
        """The shared grid, its ripple band and the weighted spectrum (built once, on first use)."""
        if self._grid_ready:
            return
        case, spectrum = self.case, self._spectrum
        self._band_lo, band_hi = spectrum.band_hz(case.speed_kmh)
        if self._grid_override is None:
            f, self._lin_hi = self._track_grid(spectrum, case.speed_kmh)
            self._tail_to = band_hi
        else:
            f = check_grid(self._grid_override)
            self._lin_hi, self._tail_to = math.inf, None       # coherent PSD everywhere, no tail
        psd = np.asarray(spectrum.temporal_psd(f, case.speed_kmh), dtype=float)
        self._f = f
        self._s = 2j * np.pi * f
        w2 = np.array([weighting_gain(w, f) ** 2 if w else np.ones_like(f) for _, w in self.signals])
        self._w2psd = w2 * psd[None, :]                                          # (n_sig, n_f)
        self._grid_ready = True

    def _track_grid(self, spectrum, speed_kmh):
        """One grid for every design, and its ripple band ``lin_hi`` [Hz].

        The grid of :func:`railride.analysis.random_response.track_response_rms`
        for the base design (:func:`railride.analysis._spectral.ripple_band`,
        tolerance :data:`~railride.analysis._spectral.RIPPLE_TOL`), with the
        poles of the base design and of every weighting, and the ripple
        resolved up to the largest ``lin_hi`` of the signals. For one signal
        the base design's RMS is the one ``track_response_rms`` gives."""
        from ._plant import _Plant, _resolve_weighting
        from .random_response import _grid_poles, _resolved_psd

        ref = self.model.model(self.model.base)
        wts = {w: _resolve_weighting(w) for w in {w for _, w in self.signals}}
        plants = {o: _Plant(ref, o) for o, _ in self.signals}
        poles = np.concatenate([_grid_poles(plants[self.signals[0][0]], None)]
                               + [wt.poles for wt in wts.values() if wt is not None])
        lin_hi = max(_resolved_psd(plants[o], spectrum, speed_kmh, wts[w], poles=poles)[3]
                     for o, w in self.signals)
        f = integration_grid(spectrum, speed_kmh, self.model.params, poles, linear_max_hz=lin_hi)
        return f, lin_hi

    def _vertical_matrices(self, theta):
        """K, C, K_u, C_u and the output rows of the designs, vertical wheel inputs only."""
        m = self.model
        K, C, Ku, Cu = m.matrices(theta)
        Cq, Cv, Ca, Du, Dv = m.output_matrices(self.outputs, theta)
        v = self.model.track_columns
        return (K, C, Ku[:, :, v], Cu[:, :, v], Cq, Cv, Ca, Du[:, :, v], Dv[:, :, v])


    def _track_chunk(self, theta):
        """Residue form ``H(s) = C V (s - Lambda)^-1 V^-1 B + D + E s`` per design.

        (A, B, C, D, E) is the displacement-input realization of
        :meth:`railride.vehicle.model.HalfVehicle.statespace` (states q and
        ``w = q' - M^-1 C_u u``) with the improper term E of
        :meth:`~railride.vehicle.model.HalfVehicle.improper_term`, for the four
        vertical wheel inputs; batched over the designs.
        """
        n = theta.shape[0]
        K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv = self._vertical_matrices(theta)
        if self.model.has_networks:                # the descriptor realization, batched
            from ._network_batch import network_realization

            A, B, Cs, D, E, regular = network_realization(self.model, theta, K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv)
        else:
            A, B, Cs, D, E = second_order_realization(1.0 / self.model.m_diag, K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv)
        s = self._s
        k = len(self.outputs)
        nw = len(self.model.track_columns)
        H = np.empty((n, k, nw, s.size), dtype=complex)                         # per-wheel responses
        lam, CV, VB, good = modal_form(A, B, Cs, self.cond_limit)      # (N, 2n), (N, n_out, 2n), (N, 2n, 4)
        if self.model.has_networks:
            good &= regular
        gi = np.flatnonzero(good)
        if gi.size:
            CV, VB = CV[gi], VB[gi]
            R = (CV[:, :, None, :] * np.swapaxes(VB, 1, 2)[:, None, :, :]).reshape(gi.size, nw * k, lam.shape[1])
            Phi = 1.0 / (s[None, None, :] - lam[gi][:, :, None])               # (G, 2 n_dof, n_f)
            # einsum, not matmul: numpy's stacked complex matmul is several times slower here
            H[gi] = np.einsum("gik,gkf->gif", R, Phi).reshape(gi.size, k, nw, s.size) \
                + D[gi][..., None] + E[gi][..., None] * s
        Mt = self.model.mass(theta) if self.model.has_networks else None
        for i in np.flatnonzero(~good):
            H[i] = self._track_direct(K[i], C[i], Ku[i], Cu[i], Cq[i], Cv[i], Ca[i], Du[i], Dv[i],
                                      None if Mt is None else Mt[i])
        from .random_response import coherent_sum

        Y = coherent_sum(H, self._f, self.delays)                               # (N, k, n_f)
        coh = (Y.real ** 2 + Y.imag ** 2)[:, self._sig_out, :] * self._w2psd[None]    # (N, n_sig, n_f)
        env = (H.real ** 2 + H.imag ** 2).sum(axis=2)[:, self._sig_out, :] * self._w2psd[None]
        with np.errstate(invalid="ignore"):
            var, _ = psd_variance(self._f, coh, env, self._lin_hi, self._band_lo, self._tail_to)
        return np.sqrt(var).T

    def _track_direct(self, K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv, M=None):
        """Direct solve at every frequency, one design (rigid-body modes); ``M`` default the model's."""
        out = second_order_response(self._s, self.model.M if M is None else M, K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv,
                                    solve=_solve_each)                          # (n_f, n_out, 4)
        return np.moveaxis(out, 0, -1)




class ResidueEvaluator(GridEvaluator):
    """The residue engine of the track case: exact variances without a grid.

    See the module docstring (``method="residue"``); a design whose residues
    are not accurate falls back to the grid engine it extends
    (:meth:`GridEvaluator._track_chunk`). Built by :class:`ResponseEvaluator`
    for a :class:`TrackCase` with a rational spectrum (``method="residue"``,
    or ``"auto"``).
    """

    def _setup(self, frequency_hz):
        from ..track.spectra import speed_ms

        case = self.case
        self._spectrum = case.spectrum
        self.delays = np.asarray(self.model.wheel_offsets() / speed_ms(case.speed_kmh), dtype=float)
        self._grid_override = None
        self._grid_ready = False
        self._filter, self._fractions, self._conjugate = self._residue_setup
        self.method = "residue"

    def default_chunk(self) -> int:
        """Designs per chunk of :meth:`rms` when none is given."""
        return _RESIDUE_CHUNK

    def _rms_chunk(self, theta):
        return self._track_chunk_residue(theta)

    def _track_systems(self, theta, blocks=None):
        """Displacement-input realizations of the designs, block by block, rigid-body modes removed.

        In mass-normalised coordinates ``p = M^(1/2) q``, rotated by the
        model's :meth:`~railride.analysis.affine.AffineHalfVehicle.modal_blocks`
        ``Q`` (``p = Q r``), ``K~`` and ``C~`` are block diagonal for every
        design: each block is an independent subsystem driven by the wheels,
        and the response is the sum of the blocks' (the symmetric vehicle:
        three blocks of 5, 2 and 2 degrees of freedom instead of one of 9).
        In each block the common right null space of ``K~`` and ``C~``
        (singular values of ``[K~; C~]`` below :data:`_RIGID_TOL`) holds the
        rigid-body motions of zero longitudinal weights. Where it is also a
        left null space and the wheel forces do not act on it (both hold for
        the Lagrange assembly: every element with a coefficient > 0 sees no
        deflection there), its coordinate obeys ``xi'' = 0``:
        uncontrollable, zero in the stationary state. The rest, ``r = U
        eta`` with ``U`` the orthonormal complement, is exact with unit
        mass: ``eta'' + U'C~U eta' + U'K~U eta = U'Q'M^-1/2 (K_u u + C_u u')``.

        ``blocks`` (indices into the model's blocks; default: all) limits
        the realizations to those blocks (:meth:`_seen_blocks`).

        Yields
        ------
        index, A, B, Cs, D, E
            Designs of one block and one reduced order ``n`` and their state
            matrix (G, 2n, 2n), inputs (G, 2n, 4), outputs (G, n_out, 2n),
            and the block's share of the feedthrough D and of the improper
            term E (G, n_out, 4) for the four vertical wheels; the response
            of a design is ``H(s) = sum over its blocks of Cs (s - A)^-1 B + D
            + E s``, plus the direct terms of :meth:`_direct_terms`.
        """
        theta = np.asarray(theta, dtype=float)
        zero = np.zeros((theta.shape[0], len(self.outputs), len(self.model.track_columns)))
        every = self._block_parts()
        for b in (range(len(every)) if blocks is None else blocks):
            parts = every[b]
            Kt, Ct, Kut, Cut, Cqt, Cvt, Cat = (x0[None] + np.tensordot(theta, dx, axes=(1, 0))
                                               for x0, dx in parts)
            yield from self._block_systems(Kt, Ct, Kut, Cut, Cqt, Cvt, Cat, zero)

    def _block_parts(self):
        """The affine parts ``(x0, dx)`` of ``K~, C~, K~_u, C~_u, C~_q, C~_v, C~_a`` of every block.

        Rotated once per evaluator (``x~ = hQ' x hQ`` etc., ``hQ = M^-1/2
        Q``): a design's block matrices are then ``x0 + sum_i theta_i dx_i``,
        the same affine combination as :meth:`AffineHalfVehicle.matrices`
        followed by the rotation, without the rotation per design.
        """
        if getattr(self, "_parts_cache", None) is None:
            m = self.model
            Q, blocks = m.modal_blocks()
            hQ = (1.0 / np.sqrt(m.m_diag))[:, None] * Q                 # q = M^-1/2 Q r
            sel = [m.output_index(o) for o in self.outputs]

            def rot(parts, f):
                x0, dx = parts
                return f(x0), np.array([f(d) for d in dx])

            K = rot(m.parts["K"], lambda x: hQ.T @ x @ hQ)
            C = rot(m.parts["C"], lambda x: hQ.T @ x @ hQ)
            v = m.track_columns
            Ku = rot(m.parts["K_u"], lambda x: hQ.T @ x[:, v])
            Cu = rot(m.parts["C_u"], lambda x: hQ.T @ x[:, v])
            Cq, Cv, Ca = (rot(m.parts[k], lambda x: x[sel] @ hQ) for k in ("C_q", "C_v", "C_a"))
            cache = []
            for blk in blocks:
                cache.append(((K[0][blk, blk], K[1][:, blk, blk]), (C[0][blk, blk], C[1][:, blk, blk]),
                              (Ku[0][blk], Ku[1][:, blk]), (Cu[0][blk], Cu[1][:, blk]),
                              (Cq[0][:, blk], Cq[1][:, :, blk]), (Cv[0][:, blk], Cv[1][:, :, blk]),
                              (Ca[0][:, blk], Ca[1][:, :, blk])))
            self._parts_cache = [tuple((np.ascontiguousarray(a), np.ascontiguousarray(b)) for a, b in c)
                                 for c in cache]
        return self._parts_cache

    def _seen_blocks(self):
        """Indices of the blocks of :meth:`_block_parts` that some output of the evaluator sees.

        A block contributes ``C~_s (s - A)^-1 B + D + E s`` with ``C~_s``,
        ``D`` and ``E`` linear in the block's columns of the output rows
        ``C~_q, C~_v, C~_a`` (:func:`railride._lti.second_order_realization`):
        where those columns are zero for every design (``x0`` and every
        ``dx_i``), the block adds nothing to any output and needs no
        eigendecomposition. By the model's symmetry such a column is zero
        exactly (e.g. the body's pitch does not see the bounce-like
        blocks); the rotation ``hQ`` leaves roundoff there (~1e-15 of the
        row), so "zero" means at most :data:`_UNSEEN_TOL` of the largest
        entry of the same output row and part over all blocks. A coupling of
        that size would change a variance by about that fraction (a cross
        term, linear in it), far below the residue engine's accuracy.
        """
        if getattr(self, "_seen_cache", None) is None:
            parts = self._block_parts()
            n_out = len(self.outputs)
            seen = np.zeros((len(parts), n_out), dtype=bool)
            for p in range(4, 7):                                    # C~_q, C~_v, C~_a
                mags = [np.maximum(np.abs(c[p][0]), np.abs(c[p][1]).max(axis=0)).max(axis=1)
                        for c in parts]                                # (n_out,) per block
                scale = np.max(mags, axis=0)
                for b, mag in enumerate(mags):
                    seen[b] |= mag > _UNSEEN_TOL * scale
            # no block seen (an output of feedthrough only): keep the first, as before
            self._seen_cache = [b for b in range(len(parts)) if seen[b].any()] or [0]
        return self._seen_cache

    def _constant_blocks(self):
        """Indices of the blocks of :meth:`_block_parts` that no design changes.

        A block is constant where every ``dx_i`` of its parts (``K~, C~,
        K~_u, C~_u`` and the output columns) is at most :data:`_UNSEEN_TOL`
        of the largest ``dx_i`` of the same part over all blocks (roundoff
        of the rotation; e.g. the body's bounce, which the longitudinal
        elements do not reach). Its eigendecomposition is done once per
        evaluator (:meth:`_block_modes`).
        """
        if getattr(self, "_constant_cache", None) is None:
            parts = self._block_parts()
            const = np.ones(len(parts), dtype=bool)
            for p in range(7):
                mags = [float(np.abs(c[p][1]).max()) if c[p][1].size else 0.0 for c in parts]
                const &= np.array(mags) <= _UNSEEN_TOL * max(mags)
            self._constant_cache = [b for b in range(len(parts)) if const[b]]
        return self._constant_cache

    def _block_modes(self, theta, blocks):
        """Modal form of the designs' blocks: ``(index, lambda, R, |V|_F^2, |V^-1|_F^2, D, E, scale)``.

        For each realization of :meth:`_track_systems` (designs ``index``
        of one block and reduced order, ``m`` states): the poles ``lambda``
        (G, m), the residues ``R = (C_s V)_o (V^-1 B)_(i, m)`` (G, n_out, 4,
        m) of ``C_s (s - A)^-1 B``, the squared Frobenius norms of ``V`` and
        ``V^-1``, the block's ``D``, ``E`` and the
        :func:`~railride._lti.system_scale` of its state matrix. A block of
        :meth:`_constant_blocks` is decomposed once (the base design) and
        broadcast to every design.
        """
        n = theta.shape[0]
        const = self._constant_blocks()
        if getattr(self, "_modes_cache", None) is None:
            self._modes_cache = {}
        for b in blocks:
            if b in const:
                if b not in self._modes_cache:
                    self._modes_cache[b] = [self._modes(*sys) for sys in
                                            self._track_systems(self.model.base[None, :], [b])]
                for _, *arrays in self._modes_cache[b]:
                    yield (np.arange(n),) + tuple(np.broadcast_to(a, (n,) + a.shape[1:]) for a in arrays)
            else:
                for sys in self._track_systems(theta, [b]):
                    yield self._modes(*sys)

    @staticmethod
    def _modes(idx, A, B, Cs, Db, Eb):
        """:meth:`_block_modes` of one realization (one batched eigendecomposition)."""
        lb, V = np.linalg.eig(A)
        VB, nvi = _modal_inputs(A, B, lb, V)                                  # (G, 4, m), (G,)
        nv = np.full(idx.size, float(A.shape[1]))          # |V|_F^2: LAPACK's eigenvectors have unit 2-norm
        CV = Cs @ V                                                           # (G, n_out, m)
        return idx, lb, CV[:, :, None, :] * VB[:, None, :, :], nv, nvi, Db, Eb, system_scale(A)

    def _state_count(self, seen):
        """States of the seen blocks' realizations (the rows of the pole arrays)."""
        return 2 * sum(self._block_parts()[b][0][0].shape[0] for b in seen)

    def _direct_terms(self, theta):
        """The output's own feedthrough ``D_u`` and ``D_v`` (G, n_out, 4), vertical wheels."""
        m = self.model
        sel = [m.output_index(o) for o in self.outputs]
        Du, Dv = (m.combine(m.parts[k], np.asarray(theta, dtype=float), sel) for k in ("D_u", "D_v"))
        v = m.track_columns
        return Du[:, :, v], Dv[:, :, v]

    @staticmethod
    def _block_systems(Kt, Ct, Kut, Cut, Cqt, Cvt, Cat, zero):
        nk = np.abs(Kt).max(axis=(1, 2))
        nc = np.abs(Ct).max(axis=(1, 2))
        nk[nk == 0], nc[nc == 0] = 1.0, 1.0
        Kn, Cn = Kt / nk[:, None, None], Ct / nc[:, None, None]
        n_dof = Kt.shape[1]
        g = Kt.shape[0]
        # Cheap exclusion first: sigma_min([K; C]) >= sigma_min(K + C) / sqrt(2) (triangle
        # inequality), and for a symmetric K + C that is at least its smallest eigenvalue:
        # a Cholesky factor of K + C - 4 sqrt(2) _RIGID_TOL I (roundoff ~1e-15 against the
        # margin) clears a design (sigma_min >= 2 _RIGID_TOL: no rigid direction). Designs it
        # does not clear (zero weights, or an unsymmetric K, C) get the SVD that counts the
        # rigid directions, so the classification is the SVD's.
        S = Kn + Cn
        sym = np.abs(S - np.swapaxes(S, 1, 2)).max(axis=(1, 2)) <= 1e-14 * np.abs(S).max(axis=(1, 2))
        cleared = np.zeros(g, dtype=bool)
        if sym.all():
            cleared = _exceeds(S, 4 * math.sqrt(2) * _RIGID_TOL)
        elif sym.any():
            cleared[sym] = _exceeds(S[sym], 4 * math.sqrt(2) * _RIGID_TOL)
        rigid = np.zeros(g, dtype=int)
        check = np.flatnonzero(~cleared)
        Vh = np.empty((g, n_dof, n_dof))
        if check.size:
            sv, Vh[check] = np.linalg.svd(np.concatenate([Kn[check], Cn[check]], axis=1))[1:]
            rigid[check] = (sv < _RIGID_TOL).sum(axis=1)
        for i in np.flatnonzero(rigid):                     # is the deflation exact for this design?
            Un = Vh[i, n_dof - rigid[i]:]                     # (r, n), orthonormal rows
            ok = (np.abs(Un @ Kt[i]).max() <= 1e3 * _RIGID_TOL * nk[i]
                  and np.abs(Un @ Ct[i]).max() <= 1e3 * _RIGID_TOL * nc[i]
                  and np.abs(Un @ Kut[i]).max() <= 1e3 * _RIGID_TOL * max(np.abs(Kut[i]).max(), 1e-300)
                  and np.abs(Un @ Cut[i]).max() <= 1e3 * _RIGID_TOL * max(np.abs(Cut[i]).max(), 1e-300))
            if not ok:
                rigid[i] = 0                                  # keep it whole (the fallback handles it)
        for r in np.unique(rigid):
            idx = np.flatnonzero(rigid == r)
            if r == n_dof:
                continue                                      # the whole block is rigid: no response
            if r == 0 and idx.size == g:                      # every design whole: no copies
                Kr, Cr, Kur, Cur, Cqr, Cvr, Car = Kt, Ct, Kut, Cut, Cqt, Cvt, Cat
            elif r == 0:
                Kr, Cr, Kur, Cur, Cqr, Cvr, Car = (x[idx] for x in (Kt, Ct, Kut, Cut, Cqt, Cvt, Cat))
            else:
                U = Vh[idx, :n_dof - r]                       # (G, n, n_dof): U' of the docstring
                Ut = np.swapaxes(U, 1, 2)
                Kr, Cr = U @ Kt[idx] @ Ut, U @ Ct[idx] @ Ut
                Kur, Cur = U @ Kut[idx], U @ Cut[idx]
                Cqr, Cvr, Car = Cqt[idx] @ Ut, Cvt[idx] @ Ut, Cat[idx] @ Ut
            # unit masses in eta: states eta and w = eta' - C~_u u
            z = zero if idx.size == g else zero[idx]
            A, B, Cs, D, E = second_order_realization(np.ones(Kr.shape[1]), Kr, Cr, Kur, Cur,
                                                      Cqr, Cvr, Car, z, z)
            yield idx, A, B, Cs, D, E

    def _track_chunk_residue(self, theta):
        """Exact variances by residues (:func:`residue_variance`), no grid.

        Per design ``H_i(s) = sum_m rho_im / (s - mu_m) + D_i + E_i s`` from
        one eigendecomposition per block of :meth:`_track_systems` that an
        output sees (:meth:`_seen_blocks`, :meth:`_block_modes`); the
        residues of ``T_i = W H_i G`` are ``rho_im W(mu_m) G(mu_m)`` at the
        plant poles, ``W(phi) H_i(phi) Res G`` at the filter poles and ``Res
        W H_i(nu) G(nu)`` at the weighting poles. A design falls back to the
        ``"frequency"`` engine if its eigenvectors are singular, a marginal
        pole carries residue, or ``eps cond(V) sum|terms|`` exceeds
        ``residue_rtol`` of its variance (``cond(V) = |V|_F |V^-1|_F`` of the
        block-diagonal eigenvector matrix); an unstable pole that carries
        residue gives ``inf``.
        """
        n = theta.shape[0]
        out = np.empty((self.n_signals, n))
        redo = np.zeros((self.n_signals, n), dtype=bool)
        eps = np.finfo(float).eps
        filt = self._filter
        n_out = len(self.outputs)
        D, E = self._direct_terms(theta)
        D, E = D.copy(), E.copy()
        seen = self._seen_blocks()
        size = self._state_count(seen)                               # states of the seen blocks
        lam = np.full((n, size), -1.0 + 0j)          # unused slots: a stable pole without residue
        nw = len(self.model.track_columns)
        rho = np.zeros((n, n_out, nw, size), dtype=complex)
        nv, nvi = np.zeros(n), np.zeros(n)
        scale = np.ones(n)                  # system_scale of the block-diagonal realization: max over blocks
        fill = np.zeros(n, dtype=int)
        for idx, lb, R, nv_b, nvi_b, Db, Eb, scale_b in self._block_modes(theta, seen):
            whole = idx.size == n                       # every design: slices, no fancy indexing
            at = slice(None) if whole else idx
            D[at] += Db
            E[at] += Eb
            m = lb.shape[1]
            nv[at] += nv_b
            nvi[at] += nvi_b
            scale[at] = np.maximum(scale[at], scale_b)
            f0 = fill[idx]
            if whole and (f0 == f0[0]).all():
                lam[:, f0[0]:f0[0] + m] = lb
                rho[:, :, :, f0[0]:f0[0] + m] = R
            else:
                cols = f0[:, None] + np.arange(m)[None, :]                    # (G, m)
                lam[idx[:, None], cols] = lb
                rho[idx[:, None, None, None], np.arange(n_out)[None, :, None, None],
                    np.arange(nw)[None, None, :, None], cols[:, None, None, :]] = R
            fill[at] += m
        with np.errstate(over="ignore", invalid="ignore"):
            cond = np.sqrt(nv * nvi)
        usable = np.isfinite(cond)
        # marginal poles (rigid-body modes the projection kept) are harmless
        # where they carry no residue; an unstable pole that does means no
        # stationary response (inf)
        marginal, unstable = marginal_modes(lam)                       # (N, L_p)
        lam = np.where(marginal | ~usable[:, None], -1.0, lam)               # any stable value: no residue
        for k, (o, w) in enumerate(self.signals):
            j = self.outputs.index(o)
            rj = np.where(usable[:, None, None], rho[:, j], 0.0)              # (N, 4, L_p)
            seen = np.abs(rj).max(axis=1) > _MARGINAL_RESIDUE * np.abs(rj).max(axis=(1, 2))[:, None]
            unbounded = np.any(unstable & seen, axis=1)
            ok = usable & ~np.any(marginal & seen, axis=1)
            rj = np.where(marginal[:, None, :], 0.0, rj)
            wt = self._fractions[w] if w else None
            poles, res = branch_residues(lam, rj, D[:, j], E[:, j], filt, wt)
            var, bound = residue_terms(poles, res, self.delays, self._conjugate[w])
            with np.errstate(invalid="ignore"):
                good = ok & np.isfinite(var) & (var > 0) & (eps * cond * bound <= self.residue_rtol * var)
                # an output the track does not reach at all (e.g. the force of a damper of zero
                # weight): every residue is exactly zero, and so is the variance
                good |= ok & (bound == 0) & (self.residue_rtol >= 0)
            out[k] = np.where(unbounded, np.inf, np.sqrt(np.where(good, var, 0.0)))
            redo[k] = ~good & ~unbounded
        designs = np.flatnonzero(redo.any(axis=0))
        if designs.size:
            self._setup_grid()
            grid = self._track_chunk(theta[designs])
            sub = redo[:, designs]
            out[:, designs] = np.where(sub, grid, out[:, designs])
        return out


class NetworkResidueEvaluator(ResidueEvaluator):
    """The residue engine for a vehicle with networks (:mod:`railride.analysis._network_batch`).

    The model's symmetry blocks (of ``M``, ``K`` and ``C``, no mass
    normalisation), and per block a batched descriptor realization and one
    eigendecomposition per design (a block no design changes: once); no
    rigid-body deflation (a marginal pole a design's output sees sends it to
    the grid engine). Otherwise :class:`ResidueEvaluator`, with its fallback
    to the grid engine. Built by :class:`ResponseEvaluator` for a network
    model where the residue engine applies.
    """

    def _block_parts(self):
        if getattr(self, "_parts_cache", None) is None:
            from ._network_batch import block_parts

            self._parts_cache, self._partitions = block_parts(self)
        return self._parts_cache

    def _state_count(self, seen):
        self._block_parts()
        return sum(self._partitions[b].n_states for b in seen)

    def _constant_blocks(self):
        if getattr(self, "_constant_cache", None) is None:
            parts = self._block_parts()
            const = np.ones(len(parts), dtype=bool)
            for p in range(len(parts[0])):                       # with M (a named inertance may vary)
                mags = [float(np.abs(c[p][1]).max()) if c[p][1].size else 0.0 for c in parts]
                const &= np.array(mags) <= _UNSEEN_TOL * max(max(mags), 1e-300)
            self._constant_cache = [b for b in range(len(parts)) if const[b]]
        return self._constant_cache

    def _block_modes(self, theta, blocks):
        from ._network_batch import block_modes

        n = theta.shape[0]
        const = self._constant_blocks()
        if getattr(self, "_modes_cache", None) is None:
            self._modes_cache = {}
        for b in blocks:
            if b in const:
                if b not in self._modes_cache:
                    self._modes_cache[b] = block_modes(self, self.model.base[None, :], b)[1:]
                yield (np.arange(n),) + tuple(np.broadcast_to(a, (n,) + a.shape[1:]) for a in self._modes_cache[b])
            else:
                yield block_modes(self, theta, b)


