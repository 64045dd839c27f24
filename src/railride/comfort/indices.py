"""Ride-comfort indices and their interpretation scales.

* Sperling's ride index W_z: the RMS form of the paper's Eq. (1),
  ``W_z = 4.42 a_w^0.3`` (a_w the Sperling-weighted RMS acceleration in
  m/s^2), and the classical single-frequency form
  ``W_z = (A^3 B(f)^3)^(1/10)`` with A the acceleration amplitude in cm/s^2
  and B(f) Sperling's weighting (Garg & Dukkipati, *Dynamics of Railway
  Vehicle Systems*, 1984). Several frequencies combine as
  ``W_z = (sum W_zi^10)^(1/10)``. For a sinusoid a_w = A B / sqrt 2, and
  4.42 = (100 sqrt 2)^0.3 to 0.08 %: Eq. (1) is the classical form written
  with the RMS in m/s^2.
* Sperling's scale, the paper's Table 1.
* ISO 2631-1:1997 Annex C comfort bands (overlapping, m/s^2).
* EN 12299:2009 mean comfort, standard method N_MV, and its scale.

Examples
--------
>>> from railride.comfort import sperling_wz, sperling_scale
>>> wz = sperling_wz(0.1)
>>> round(wz, 3), sperling_scale(wz)
(2.215, 'clearly noticeable')
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .._errors import ParameterError, SignalError
from .._results import plain
from .._validate import describe, real_array, real_number, sampling_rate
from .digital import weight_signal
from .filters import weighting_response

__all__ = [
    "SPERLING_EQ1_COEFFICIENT",
    "SPERLING_SCALE",
    "ISO2631_COMFORT_BANDS",
    "EN12299_SCALE",
    "ride_index",
    "sperling_wz",
    "sperling_wz_sinusoid",
    "sperling_wz_combined",
    "sperling_scale",
    "iso2631_comfort",
    "en12299_comfort",
    "nmv_from_percentiles",
    "MeanComfort",
    "mean_comfort",
]

#: Coefficient of the paper's Eq. (1), W_z = 4.42 a_w^0.3 (a_w in m/s^2).
SPERLING_EQ1_COEFFICIENT = 4.42

#: The paper's Table 1 (after Sperling): W_z level -> vibration sensitivity.
SPERLING_SCALE = (
    (1.0, "just noticeable"),
    (2.0, "clearly noticeable"),
    (2.5, "more pronounced but not unpleasant"),
    (3.0, "strong, irregular, but still tolerable"),
    (3.25, "very irregular"),
    (3.5, "extremely irregular, unpleasant, annoying; prolonged exposure intolerable"),
    (4.0, "extremely unpleasant; prolonged exposure harmful"),
)

#: ISO 2631-1:1997 Annex C (C.2.3): (lower, upper, label) in m/s^2; the bands overlap.
ISO2631_COMFORT_BANDS = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, math.inf, "extremely uncomfortable"),
)

#: EN 12299:2009 scale of N_MV: (lower, upper, label).
EN12299_SCALE = (
    (0.0, 1.0, "very comfortable"),
    (1.0, 2.0, "comfortable"),
    (2.0, 4.0, "medium"),
    (4.0, 5.0, "uncomfortable"),
    (5.0, math.inf, "very uncomfortable"),
)

_SPERLING_NAMES = {"vertical": "sperling-vertical", "lateral": "sperling-lateral"}


def _nonnegative(value, name: str) -> float:
    return real_number(name, value, minimum=0)


def ride_index(rms, nonfinite: str = "raise"):
    """Eq. (1) of the paper, ``w_z = 4.42 rms^0.3``, elementwise.

    The one implementation of Eq. (1) in railride: :func:`sperling_wz`,
    :func:`railride.ride_metric`, the sweeps, the optimizer and the
    reproduction all call it.

    Parameters
    ----------
    rms : float or array_like
        RMS of the (weighted) output, >= 0. [m/s^2] (the paper applies it to
        a pitch acceleration in [rad/s^2])
    nonfinite : {"raise", "propagate"}, optional
        ``"raise"`` (default): any non-finite RMS is an error.
        ``"propagate"``: for design sweeps, where an unstable design carries
        an RMS of ``inf``: ``inf`` gives ``inf`` and NaN stays NaN.

    Returns
    -------
    float or numpy.ndarray
        Ride index. [-]

    Examples
    --------
    >>> round(ride_index(0.012), 3)
    1.173
    """
    a = real_array("rms", rms, finite=False, nonempty=False)
    if nonfinite == "propagate":
        out = np.where(np.isposinf(a), np.inf, np.nan)
        ok = np.isfinite(a)
        if np.any(a[ok] < 0):
            raise ParameterError(f"rms: expected values >= 0, got {describe(rms)}")
        out[ok] = SPERLING_EQ1_COEFFICIENT * a[ok] ** 0.3
        return float(out) if out.ndim == 0 else out
    if nonfinite != "raise":
        raise ParameterError(f"nonfinite: expected 'raise' or 'propagate', got {nonfinite!r}")
    if not np.all(np.isfinite(a)) or np.any(a < 0):
        raise ParameterError(f"rms: expected finite values >= 0, got {describe(rms)}")
    out = SPERLING_EQ1_COEFFICIENT * a ** 0.3
    return float(out) if out.ndim == 0 else out


def sperling_wz(a_w_rms: float) -> float:
    """Sperling's ride index from the weighted RMS (the paper's Eq. 1).

    Parameters
    ----------
    a_w_rms : float
        RMS of the Sperling-weighted acceleration (``sperling-vertical`` or
        ``sperling-lateral``). [m/s^2] (the paper applies it to a pitch
        acceleration in rad/s^2)

    Returns
    -------
    float
        W_z = 4.42 a_w_rms^0.3. [-]
    """
    return ride_index(_nonnegative(a_w_rms, "a_w_rms"))


def sperling_wz_sinusoid(amplitude: float, frequency_hz: float, direction: str = "vertical") -> float:
    """Classical single-frequency Sperling index W_z = (A B(f))^0.3.

    Parameters
    ----------
    amplitude : float
        Acceleration amplitude A (peak). [m/s^2] (converted to cm/s^2)
    frequency_hz : float
        Frequency, > 0. [Hz]
    direction : {"vertical", "lateral"}
        Selects B(f) (lateral = 1.25 x vertical).

    Returns
    -------
    float
        W_z. [-]
    """
    a = _nonnegative(amplitude, "amplitude")
    f = _nonnegative(frequency_hz, "frequency_hz")
    if f == 0:
        raise ParameterError("frequency_hz: got 0; expected a frequency > 0 [Hz]")
    if direction not in _SPERLING_NAMES:
        raise ParameterError(f"direction: got {direction!r}; expected 'vertical' or 'lateral'")
    b = abs(complex(weighting_response(_SPERLING_NAMES[direction], [f])[0]))
    return (100.0 * a * b) ** 0.3


def sperling_wz_combined(values) -> float:
    """Combine single-frequency indices: (sum W_zi^10)^(1/10). [-]

    Parameters
    ----------
    values : array_like
        Ride indices W_zi of the single frequencies, finite and >= 0. [-]

    Returns
    -------
    float
        The combined W_z. [-]
    """
    v = real_array("values", values, finite=False, nonempty=False).ravel()
    if v.size == 0 or not np.all(np.isfinite(v)) or np.any(v < 0):
        raise ParameterError(f"values: got {describe(values)}; expected a non-empty list of finite W_z >= 0")
    return float(np.sum(v ** 10) ** 0.1)


def sperling_scale(wz: float) -> str:
    """Description of W_z on Sperling's scale (the paper's Table 1).

    The description of the highest Table 1 level not above ``wz``;
    ``"below just noticeable"`` under 1.

    Parameters
    ----------
    wz : float
        Ride index. [-]

    Returns
    -------
    str
    """
    w = _nonnegative(wz, "wz")
    label = "below just noticeable"
    for level, text in SPERLING_SCALE:
        if w >= level:
            label = text
    return label


def iso2631_comfort(a_w: float) -> str:
    """ISO 2631-1 Annex C likely reaction to a weighted RMS acceleration.

    The Annex C bands overlap; every band containing ``a_w`` is listed,
    joined by ``" / "`` (e.g. 0.55 m/s^2 -> ``"a little uncomfortable /
    fairly uncomfortable"``). Lower bounds are inclusive.

    Parameters
    ----------
    a_w : float
        Weighted RMS acceleration (or vibration total value). [m/s^2]

    Returns
    -------
    str
    """
    a = _nonnegative(a_w, "a_w")
    labels = [text for lo, hi, text in ISO2631_COMFORT_BANDS if lo <= a < hi]
    return " / ".join(labels)


def en12299_comfort(nmv: float) -> str:
    """EN 12299 comfort label of a mean comfort index N_MV.

    Parameters
    ----------
    nmv : float
        Mean comfort index N_MV, >= 0 (see :func:`nmv_from_percentiles`). [-]

    Returns
    -------
    str
        The label of the :data:`EN12299_SCALE` band holding ``nmv``.
    """
    n = _nonnegative(nmv, "nmv")
    for lo, hi, text in EN12299_SCALE:
        if lo <= n < hi:
            return text
    raise AssertionError("unreachable")  # pragma: no cover


def nmv_from_percentiles(a_xp95: float, a_yp95: float, a_zp95: float) -> float:
    """N_MV = 6 sqrt(a_XP95^2 + a_YP95^2 + a_ZP95^2) (EN 12299 standard method).

    Parameters
    ----------
    a_xp95, a_yp95 : float
        95th percentiles of the 5-s RMS of the Wd-weighted x and y
        accelerations. [m/s^2]
    a_zp95 : float
        95th percentile of the 5-s RMS of the Wb-weighted z acceleration. [m/s^2]

    Returns
    -------
    float
        N_MV. [-]
    """
    x, y, z = (_nonnegative(v, n) for v, n in ((a_xp95, "a_xp95"), (a_yp95, "a_yp95"), (a_zp95, "a_zp95")))
    return 6.0 * math.sqrt(x * x + y * y + z * z)


@dataclass(frozen=True)
class MeanComfort:
    """EN 12299 mean comfort, standard method.

    Attributes
    ----------
    nmv : float
        N_MV. [-]
    comfort : str
        Label on the EN 12299 scale.
    a_xp95, a_yp95, a_zp95 : float
        95th percentiles of the 5-s RMS values. [m/s^2]
    n_windows : int
        Number of complete 5-s windows used (EN 12299 asks for 5 minutes,
        i.e. 60 windows).
    window_s : float
        Window length. [s]
    """

    nmv: float
    comfort: str
    a_xp95: float
    a_yp95: float
    a_zp95: float
    n_windows: int
    window_s: float

    def to_dict(self) -> dict:
        """Plain data (JSON-ready): every field."""
        return plain(asdict(self))

    def __str__(self) -> str:
        return (f"EN 12299 mean comfort N_MV {self.nmv:.3f} ({self.comfort}); a_xp95 {self.a_xp95:.4g}, "
                f"a_yp95 {self.a_yp95:.4g}, a_zp95 {self.a_zp95:.4g} m/s^2 over {self.n_windows} "
                f"windows of {self.window_s:g} s")


def _window_rms(a_w: np.ndarray, n: int) -> np.ndarray:
    k = a_w.size // n
    return np.sqrt(np.mean(a_w[: k * n].reshape(k, n) ** 2, axis=1))


def mean_comfort(a_x, a_y, a_z, fs, window_s: float = 5.0) -> MeanComfort:
    """EN 12299 mean comfort N_MV from floor accelerations.

    x and y are weighted with ``Wd``, z with ``Wb-EN12299``
    (:func:`railride.comfort.digital.weight_signal`); RMS values over consecutive
    non-overlapping 5-s windows (an incomplete last window is dropped);
    95th percentiles (``numpy.percentile``, linear interpolation); then
    :func:`nmv_from_percentiles`.

    Parameters
    ----------
    a_x, a_y, a_z : array_like
        Unweighted accelerations, same length. [m/s^2]
    fs : float
        Sampling rate. [Hz]
    window_s : float
        RMS window, 5 s in EN 12299. [s]

    Returns
    -------
    MeanComfort

    Raises
    ------
    SignalError
        For signals of different length or shorter than one window.
    """
    sig = [real_array(n, a, error=SignalError, finite=False, nonempty=False)
           for n, a in (("a_x", a_x), ("a_y", a_y), ("a_z", a_z))]
    if any(s.ndim != 1 for s in sig) or len({s.size for s in sig}) != 1:
        raise SignalError(f"a_x, a_y, a_z: got shapes {[s.shape for s in sig]}; expected three 1-D "
                          f"arrays of the same length")
    fs = sampling_rate(fs)
    window = _nonnegative(window_s, "window_s")
    n = int(round(window * fs))
    if n < 1 or sig[0].size < n:
        raise SignalError(f"record lasts {sig[0].size / fs:g} s; expected at least one {window:g}-s "
                          f"window for N_MV")
    wx = weight_signal(sig[0], fs, "Wd")
    wy = weight_signal(sig[1], fs, "Wd")
    wz = weight_signal(sig[2], fs, "Wb-EN12299")
    p95 = [float(np.percentile(_window_rms(w, n), 95)) for w in (wx, wy, wz)]
    nmv = nmv_from_percentiles(*p95)
    return MeanComfort(nmv, en12299_comfort(nmv), p95[0], p95[1], p95[2], sig[0].size // n, window)
