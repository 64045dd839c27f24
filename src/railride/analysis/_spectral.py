"""The frequency-domain variance engine: grid, ripple band, quadrature, tail.

One engine for every frequency-domain RMS of a coherent four-wheel track
response (:func:`railride.analysis.random_response.track_response_rms`
with ``method="frequency"``, one design at a time, and
:class:`railride.analysis.batched.evaluator.ResponseEvaluator`'s grid engine, many
designs on one shared grid)::

    var = integral |W|^2 |sum_i H_i e^(-j 2 pi f tau_i)|^2 S_t df

* the grid (:func:`integration_grid`): log-spaced, refined around lightly
  damped poles, linearly spaced to resolve the wheelbase ripple up to
  ``lin_hi``;
* the ripple band (:func:`ripple_band`): ``lin_hi`` is where the
  ripple-free mean ``|W|^2 sum_i |H_i|^2 S_t`` (the envelope) left above it
  falls below :data:`RIPPLE_TOL` of the variance; above ``lin_hi`` the
  envelope is integrated instead of the rippled PSD;
* the quadrature (:func:`integrate_psd`): exact for power laws on the
  log-spaced intervals, trapezoidal on the fine ones;
* the tail (:func:`power_law_tail`): the envelope extrapolated as a power
  law above the grid.

:func:`psd_variance` puts the last three together; every function takes
PSDs with leading batch dimensions (designs, signals).
"""

from __future__ import annotations

import math

import numpy as np

from .._defaults import DEFAULTS
from .._errors import ArgumentTypeError, ParameterError, TrackError
from .._validate import integer, real_array
from ..track.spectra import TrackSpectrum, speed_ms, wheel_delays
from ..vehicle.parameters import VehicleParameters

#: Largest grid density accepted (points per decade or per ripple period): far
#: above what any RMS needs; a guard against grids that would exhaust memory.
_MAX_POINTS = 100_000
#: Most points of one part of the grid (as for the linear part below).
_MAX_GRID = 2_000_000

__all__ = ["RIPPLE_TOL", "integration_grid", "integrate_psd", "ripple_band", "power_law_tail",
           "psd_variance", "check_grid", "resolved_spectrum"]

_TWO_PI = 2.0 * math.pi

#: Ripple band: the envelope integral left above ``lin_hi`` over the
#: variance. Above ``lin_hi`` the cross terms of the wheels (the ripple) are
#: dropped; they integrate to a fraction ``~ 1 / (2 pi dtau f)`` of the
#: envelope there, so the relative error of a variance is well below this
#: value. 1e-6 keeps that error below the quadrature's (~1e-5) and costs a
#: few thousand linear points at most (the stricter of the two tolerances the
#: two engines used before: 1e-4 per design, 1e-6 for a shared grid). [-]
RIPPLE_TOL = DEFAULTS["ripple_tol"]     # 1e-6, the table of railride._defaults


def resolved_spectrum(track, name: str = "track"):
    """Check that ``track`` is a resolved spectrum; inner functions take no names or paths.

    A track given by name or table is resolved once, at the entry
    (:func:`railride.track.load_track`: the CLI, a :class:`~railride.analysis.cases.TrackCase`,
    the public functions of :mod:`railride.analysis.random_response`); what
    they call below receives the spectrum object.

    Parameters
    ----------
    track : TrackSpectrum
        The spectrum.
    name : str
        The argument's name, for the message.

    Returns
    -------
    TrackSpectrum
        ``track``.

    Raises
    ------
    ArgumentTypeError
        ``track`` is not a :class:`~railride.track.TrackSpectrum` (e.g. a
        name or a path: resolve it with :func:`railride.track.load_track`).
    """
    if not isinstance(track, TrackSpectrum):
        raise ArgumentTypeError(f"{name}: expected a resolved TrackSpectrum (railride.track.load_track(...)), "
                                f"got {type(track).__name__} {str(track)[:60]!r}")
    return track


def integration_grid(track, speed_kmh, params: VehicleParameters | None = None, poles=None,
                     f_max_hz: float | None = None, points_per_decade: int = 100,
                     points_per_period: int = 16, linear_max_hz: float | None = None) -> np.ndarray:
    """The frequency grid the RMS integrals are computed on.

    The union of: log-spaced points (``points_per_decade``) over the band;
    161 points over +-8 half-power bandwidths around every lightly damped
    pole (damping ratio < 0.5); linearly spaced points, ``points_per_period``
    per period ``1/tau_max`` of the wheelbase ripple, up to
    ``linear_max_hz``; and the corner frequencies of the spectrum. The
    RMS engine sets ``linear_max_hz`` where the ripple-free mean PSD
    ``sum_i |H_i|^2 S_t`` left above it is below :data:`RIPPLE_TOL` of the
    output variance, and integrates that mean above (:func:`ripple_band`).

    Parameters
    ----------
    track : TrackSpectrum
        The resolved spectrum (:func:`railride.track.load_track`); a name
        or a path is refused (:func:`resolved_spectrum`).
    speed_kmh : float
        Speed > 0. [km/h]
    params : VehicleParameters, optional
        For the wheel delays (default Table 2).
    poles : array_like of complex, optional
        Poles of the system (and weighting) to resolve. [1/s]
    f_max_hz : float, optional
        Upper end. Default ``max(100 |pole|max / 2 pi, 100 V b / 2 pi, 10 Hz)``
        (b: upper corner wavenumber), limited by the spectrum's band. [Hz]
    points_per_decade, points_per_period : int
        Densities (``points_per_period = 0``: no linear part).
    linear_max_hz : float, optional
        End of the linear part (default ``f_max_hz``). [Hz]

    Returns
    -------
    numpy.ndarray
        Sorted unique frequencies > 0. [Hz] The band below the first point
        (spectra reaching zero wavenumber) is added by the integrators as one
        rectangle.
    """
    points_per_decade = integer("points_per_decade", points_per_decade, minimum=1, maximum=_MAX_POINTS)
    points_per_period = integer("points_per_period", points_per_period, minimum=0, maximum=_MAX_POINTS)
    spec = resolved_spectrum(track)
    v = speed_ms(speed_kmh)
    band_lo, band_hi = spec.band_hz(speed_kmh)
    corners = [v * w / _TWO_PI for w in spec.corner_wavenumbers()]
    lam = np.atleast_1d(np.asarray([] if poles is None else poles, complex))
    pf = np.abs(lam) / _TWO_PI
    # rigid-body modes (zero longitudinal weights) come out of eig as |lambda| ~ 1e-8 instead of 0:
    # they are not resonances to resolve and must not pull the grid down to f ~ 0
    pf = pf[pf > 1e-7 * max(pf.max(initial=0.0), 1.0)]
    lows = [c for c in corners if c > 0] + list(pf) + [1.0]
    f_lo = band_lo if band_lo > 0 else 1e-4 * min(lows)
    f_hi = f_max_hz if f_max_hz is not None else max(100 * (pf.max() if pf.size else 0.0),
                                                     100 * max(corners, default=0.0), 10.0)
    f_hi = min(f_hi, band_hi)
    if not (f_hi > f_lo):
        raise TrackError(f"f_max_hz: expected above the lowest frequency {f_lo:g} Hz, got {f_hi:g}")
    n_log = points_per_decade * (math.log10(f_hi) - math.log10(f_lo))      # no f_hi / f_lo overflow
    if not n_log <= _MAX_GRID:
        raise TrackError(f"speed_kmh: {float(speed_kmh):g} km/h spreads the track spectrum over "
                         f"{math.log10(f_hi) - math.log10(f_lo):.3g} decades ({f_lo:.3g} to {f_hi:.3g} Hz); "
                         f"expected at most {_MAX_GRID} log-spaced points (raise the speed)")
    parts = [np.geomspace(f_lo, f_hi, max(int(math.ceil(n_log)), 2) + 1)]
    for l in lam:
        w = abs(l)
        if l.imag <= 0 or w == 0:
            continue
        zeta = -l.real / w
        if zeta < 0.5:
            half = max(zeta, 1e-6) * w / _TWO_PI
            parts.append(l.imag / _TWO_PI + half * np.linspace(-8, 8, 161))
    if points_per_period > 0:
        tau = float(np.max(wheel_delays(params, speed_kmh)))
        lin_hi = min(f_hi, linear_max_hz if linear_max_hz is not None else f_hi)
        if tau > 0 and lin_hi > f_lo:
            df = 1.0 / (points_per_period * tau)
            n = int(math.ceil((lin_hi - f_lo) / df)) + 1
            if n > 2_000_000:
                raise TrackError(f"speed_kmh: {v * 3.6:g} km/h needs {n:.3g} frequency points to resolve the "
                                 f"wheelbase ripple up to {lin_hi:g} Hz; expected fewer (raise the speed "
                                 f"or lower f_max_hz)")
            parts.append(np.linspace(f_lo, lin_hi, n))
    parts.append(np.array([c for c in corners if f_lo < c < f_hi]))
    f = np.sort(np.concatenate(parts))      # sorted and unique, as np.unique (which imports numpy.ma: 15 ms)
    f = f[np.concatenate(([True], f[1:] != f[:-1]))] if f.size else f
    return f[(f >= f_lo) & (f <= f_hi)]



def integrate_psd(frequency_hz, psd, from_zero: bool = False):
    """Integral of a one-sided PSD over a (non-uniform) frequency grid.

    A coarse interval (``f_2 > 1.01 f_1``, the log-spaced part) is
    integrated exactly for the power law through its end values (``S = S_1
    (f/f_1)^q``, ``|q| < 10``, both positive): exact on the power-law flanks
    of track spectra. Fine intervals (the ripple-resolving linear part, with
    its notches) use the trapezoidal rule. Second-order accurate everywhere.

    Parameters
    ----------
    frequency_hz : array_like
        Increasing frequencies > 0 (e.g. :func:`integration_grid`), shape
        (n_f,). [Hz]
    psd : array_like
        One-sided PSD at those frequencies, shape (..., n_f) (leading
        dimensions: designs, signals). [unit^2/Hz]
    from_zero : bool
        Add ``[0, f_0]`` as one rectangle (spectra that reach 0 Hz).

    Returns
    -------
    float or numpy.ndarray
        The variance, a float for a 1-D ``psd``, else shape (...). [unit^2]
    """
    f = real_array("frequency_hz", frequency_hz, ndim=1, finite=False, nonempty=False, unit="Hz")
    S = real_array("psd", psd, finite=False, nonempty=False)
    if S.ndim < 1 or S.shape[-1] != f.size:
        raise ParameterError(f"psd: got shape {S.shape}; expected a last axis of {f.size} values, one per "
                             f"frequency")
    f1, f2, S1, S2 = f[:-1], f[1:], S[..., :-1], S[..., 1:]
    out = 0.5 * (S1 + S2) * (f2 - f1)
    coarse = np.flatnonzero((f1 > 0) & (f2 > 1.01 * f1))
    if coarse.size:
        a, b, fa = S1[..., coarse], S2[..., coarse], f1[coarse]
        lr = np.log(f2[coarse] / fa)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            q = np.log(b / a) / lr
            e = q + 1.0
            pl = np.where(np.abs(e) < 1e-9, a * fa * lr, a * fa * np.expm1(e * lr) / np.where(e == 0, 1.0, e))
        good = (a > 0) & (b > 0) & np.isfinite(pl) & (np.abs(q) < 10)
        out[..., coarse] = np.where(good, pl, out[..., coarse])
    total = np.sum(out, axis=-1)
    if from_zero and f.size:
        total = total + S[..., 0] * f[0]
    return float(total) if S.ndim == 1 else total


def check_grid(frequency_hz) -> np.ndarray:
    """A user-given integration grid: increasing, >= 2 frequencies >= 0.

    Parameters
    ----------
    frequency_hz : array_like
        The grid. [Hz]

    Returns
    -------
    numpy.ndarray
        The grid as floats. [Hz]

    Raises
    ------
    ParameterError
        For any other shape or order.
    """
    f = np.asarray(frequency_hz, dtype=float)
    if f.ndim != 1 or f.size < 2 or np.any(np.diff(f) <= 0) or np.any(f < 0) or not np.all(np.isfinite(f)):
        raise ParameterError(
            f"frequency_hz: expected an increasing grid of >= 2 frequencies >= 0 Hz, got shape {f.shape}")
    return f


def _ripple_limit(f1, remaining, level):
    above = np.nonzero(remaining > level)[0]
    return f1[min(above[-1] + 1, f1.size - 1)] if above.size else f1[0]


def ripple_band(grid, integrand, tol: float = RIPPLE_TOL):
    """The grid with the ripple resolved where it matters, for one PSD.

    Pass 1: the envelope on the grid without a linear part, and its
    integral left above each point. Pass 2 (up to four times): the grid with
    the linear part up to ``lin_hi``, the coherent PSD up to ``lin_hi`` and
    the envelope above; ``lin_hi`` moves up until the envelope left above it
    is below ``tol`` of that variance.

    Parameters
    ----------
    grid : callable
        ``grid(linear_max_hz)`` -> frequencies [Hz]; ``grid(None)``: no
        linear part (e.g. :func:`integration_grid` with fixed arguments).
    integrand : callable
        ``integrand(f)`` -> ``(coherent, envelope)`` PSDs at ``f``, shape
        (n_f,). [unit^2/Hz]
    tol : float
        :data:`RIPPLE_TOL`. [-]

    Returns
    -------
    f : numpy.ndarray
        The grid. [Hz]
    coherent, envelope : numpy.ndarray
        The two PSDs on it. [unit^2/Hz]
    lin_hi : float
        End of the ripple band. [Hz]
    """
    f1 = grid(None)
    _, env1 = integrand(f1)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (env1[1:] + env1[:-1]) * np.diff(f1))])
    remaining = cum[-1] - cum                        # envelope integrated above f1[k]
    lin_hi = _ripple_limit(f1, remaining, tol * cum[-1])
    for _ in range(4):
        band = lin_hi                                # the band the grid f resolves
        f = grid(band)
        coh, env = integrand(f)
        var_c = integrate_psd(f, np.where(f <= band, coh, env))
        lin_hi = _ripple_limit(f1, remaining, tol * var_c)
        if lin_hi <= band or band >= f1[-1]:
            break
    return f, coh, env, band


def power_law_tail(frequency_hz, envelope, band_hi_hz: float):
    """Variance above the grid: the envelope extrapolated as a power law.

    ``S ~ f^-p`` through the envelope at ``f_end / 3`` (interpolated) and
    ``f_end``, integrated from ``f_end`` to ``band_hi_hz``.

    Parameters
    ----------
    frequency_hz : array_like
        The grid, shape (n_f,). [Hz]
    envelope : array_like
        Envelope PSD, shape (..., n_f). [unit^2/Hz]
    band_hi_hz : float
        Upper end of the spectrum's band (``inf``: unbounded). [Hz]

    Returns
    -------
    tail : numpy.ndarray
        Shape (...): 0 where the grid reaches the band's end or the
        envelope is not positive, ``inf`` where ``p <= 1.05`` (the variance
        is unbounded). [unit^2]
    p : numpy.ndarray
        The decay exponents, shape (...). [-]
    """
    f = np.asarray(frequency_hz, float)
    env = np.asarray(envelope, float)
    fb = f[-1]
    fa = fb / 3.0
    j = int(np.clip(np.searchsorted(f, fa), 1, f.size - 1))
    frac = (fa - f[j - 1]) / (f[j] - f[j - 1])
    ea = env[..., j - 1] + frac * (env[..., j] - env[..., j - 1])
    eb = env[..., -1]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        p = -np.log(eb / ea) / math.log(3.0)
        tail = eb * fb / (p - 1.0)
        if math.isfinite(band_hi_hz):
            tail = tail * (1.0 - (band_hi_hz / fb) ** (1.0 - p))
    if not fb < band_hi_hz * (1 - 1e-12):
        return np.zeros_like(eb), p
    ok = (ea > 0) & (eb > 0)
    return np.where(ok, np.where(p > 1.05, tail, np.inf), 0.0), p


def psd_variance(frequency_hz, coherent, envelope, lin_hi_hz: float, band_lo_hz: float,
                 band_hi_hz: float | None):
    """Variance of a coherent PSD: ripple band, quadrature and tail.

    Parameters
    ----------
    frequency_hz : array_like
        The grid, shape (n_f,). [Hz]
    coherent, envelope : array_like
        Coherent and envelope PSDs, shape (..., n_f). [unit^2/Hz]
    lin_hi_hz : float
        End of the ripple band (:func:`ripple_band`); above it the envelope
        is integrated (``inf``: the coherent PSD everywhere). [Hz]
    band_lo_hz : float
        Lower end of the spectrum's band; 0 adds ``[0, f_0]`` as one
        rectangle. [Hz]
    band_hi_hz : float or None
        Upper end of the band for the tail (:func:`power_law_tail`); None:
        no tail. [Hz]

    Returns
    -------
    variance, tail : numpy.ndarray
        Shape (...) (floats for 1-D PSDs); ``inf`` where unbounded. [unit^2]
    """
    f = np.asarray(frequency_hz, float)
    psd = np.where(f <= lin_hi_hz, coherent, envelope)
    var = integrate_psd(f, psd, from_zero=band_lo_hz == 0.0)
    if band_hi_hz is None:
        return var, 0.0 * var
    tail, _ = power_law_tail(f, envelope, band_hi_hz)
    if np.ndim(var) == 0:
        tail = float(tail)
    return var + tail, tail
