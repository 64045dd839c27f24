"""Resonance peaks of a sampled frequency response: interior local maxima only.

The end of a frequency grid is never a resonance: a magnitude still rising
at the last frequency says the grid is too short, not where a peak is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._errors import ParameterError
from .._validate import integer, real_array, real_number

__all__ = ["Peak", "resonance_peaks"]


@dataclass(frozen=True)
class Peak:
    """One resonance peak.

    Attributes
    ----------
    frequency_hz : float
        Frequency of the local maximum, refined by a parabola through the
        three samples around it (in log frequency and log magnitude). [Hz]
    magnitude : float
        Magnitude there. [unit of the response]
    """

    frequency_hz: float
    magnitude: float

    def to_dict(self) -> dict:
        """``{"frequency_hz", "magnitude"}``."""
        return {"frequency_hz": self.frequency_hz, "magnitude": self.magnitude}

    def __str__(self):
        return f"{self.magnitude:.4g} at {self.frequency_hz:.3f} Hz"


def resonance_peaks(frequency_hz, magnitude, prominence_db: float = 0.5, max_peaks: int = 5) -> list[Peak]:
    """Interior local maxima of ``|H|`` (resonances), largest first.

    Parameters
    ----------
    frequency_hz : array_like
        Increasing frequencies > 0. [Hz]
    magnitude : array_like
        ``|H|`` at those frequencies, >= 0. [unit]
    prominence_db : float
        Minimum prominence of a peak (scipy.signal.find_peaks on
        ``20 log10 |H|``), so that numerical ripple is not a resonance. [dB]
    max_peaks : int
        At most this many peaks, the largest magnitudes.

    Returns
    -------
    list of Peak
        Empty when the response has no interior maximum (e.g. it rises to
        the grid's end).

    Examples
    --------
    >>> f = np.linspace(0.1, 5, 500)
    >>> h = 1 / np.abs(1 - (f / 2) ** 2 + 0.2j * f / 2)       # resonance at 2 Hz
    >>> round(resonance_peaks(f, h)[0].frequency_hz, 2)
    1.98
    """
    from scipy.signal import find_peaks

    f = real_array("frequency_hz", frequency_hz, finite=False, nonempty=False, unit="Hz")
    h = real_array("magnitude", magnitude, finite=False, nonempty=False)
    if f.ndim != 1 or f.shape != h.shape or f.size < 3:
        raise ParameterError(f"frequency_hz, magnitude: expected two 1-D arrays of the same length >= 3, "
                             f"got shapes {f.shape} and {h.shape}")
    if not (np.all(np.isfinite(f)) and np.all(f > 0) and np.all(np.diff(f) > 0)):
        raise ParameterError("frequency_hz: expected finite, increasing frequencies > 0 Hz")
    if not (np.all(np.isfinite(h)) and np.all(h >= 0)):
        raise ParameterError("magnitude: expected finite values >= 0")
    prominence_db = real_number("prominence_db", prominence_db, "dB", minimum=0)
    max_peaks = integer("max_peaks", max_peaks, minimum=0)
    db = 20 * np.log10(np.maximum(h, np.finfo(float).tiny))
    idx, _ = find_peaks(db, prominence=prominence_db)
    peaks = []
    lf = np.log(f)
    for i in idx:                       # find_peaks never returns the first or last sample
        x, y = lf[i - 1:i + 2], db[i - 1:i + 2]
        a, b, _c = np.polyfit(x - x[1], y, 2)
        dx = -b / (2 * a) if a < 0 else 0.0
        dx = float(np.clip(dx, x[0] - x[1], x[2] - x[1]))
        peaks.append(Peak(float(np.exp(x[1] + dx)), float(10 ** (np.polyval([a, b, _c], dx) / 20))))
    peaks.sort(key=lambda p: -p.magnitude)
    return peaks[:max_peaks]
