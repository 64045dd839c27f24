"""The entry of the batched engines: :class:`ResponseEvaluator` and its chunked ``rms``.

``ResponseEvaluator(signals, case, ...)`` returns the evaluator of the
engine that applies (:mod:`.sine`, :mod:`.grid`, :mod:`.residue`,
:mod:`.network_residue`); see :mod:`railride.analysis.batched`. A grid of
designs is split into chunks; any :class:`concurrent.futures.Executor` (a
``ProcessPoolExecutor``, or a dask.distributed ``Client.get_executor()``)
runs the chunks.
"""

from __future__ import annotations
import numpy as np
from ..._errors import ArgumentTypeError, ModelError, ParameterError, TrackError
from ..._lti import MODAL_COND
from ..._validate import describe, instance_of, real_number
from ..cases import SineCase, TrackCase
from .affine import AffineHalfVehicle
from .partial_fractions import conjugate_closed, filter_fractions, weighting_fractions, weighting_gain

__all__ = ['TRACK_METHODS', 'ResponseEvaluator']


#: Engines of the track case: ``"auto"`` (residue for rational spectra,
#: else frequency), ``"residue"`` (exact, no grid), ``"frequency"`` (grid).
TRACK_METHODS = ("auto", "residue", "frequency")


#: Residue engine: a design falls back to the grid engine where the a-priori
#: roundoff bound of its variance, ``eps cond(V) sum|terms| / variance``,
#: exceeds this; below it the residue value is at least as accurate as the
#: grid's (~3e-5). The bound is pessimistic: nearly coincident poles give
#: bounds of 1e-4 with actual errors of 1e-9 (checked against the covariance method of track_response_rms).
_RESIDUE_RTOL = 1e-5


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
            from .sine import SineEvaluator

            return super().__new__(SineEvaluator)
        if not isinstance(case, TrackCase):
            raise ParameterError(f"case: expected a SineCase or TrackCase, got {case!r}")
        engine, setup = _track_engine(case, _signal_list(signals), frequency_hz, method)
        if setup is not None and getattr(model, "has_networks", False):     # the residue engine
            from .network_residue import NetworkResidueEvaluator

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
            # unpickled once per worker (:func:`railride._executors.map_chunks`), warmed first on one
            # design (its caches and imports, ~0.03 s) rather than a whole chunk (~0.06 s with them)
            from ..._executors import map_chunks

            parts = map_chunks(executor, self, "_rms_chunk", chunks, progress, [len(c) for c in chunks],
                               warm=chunks[0][:1] if len(chunks) > 1 else None)
        return np.concatenate(parts, axis=1) if parts else np.zeros((self.n_signals, 0))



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
            from .residue import ResidueEvaluator

            return ResidueEvaluator, (filt, fractions, conjugate)
        except ModelError:
            if requested == "residue":
                raise
    from .grid import GridEvaluator

    return GridEvaluator, None                 # e.g. a weighting with repeated poles

