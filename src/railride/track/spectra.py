"""Vertical track irregularity spectra, wheel delays and random profiles.

Conventions (used everywhere in railride)
-----------------------------------------
* Wavenumber ``Omega`` in **rad/m** (``Omega = 2 pi / wavelength``).
* Spatial PSD ``S(Omega)`` **one-sided** in **m^2/(rad/m)**: the variance of
  the vertical profile is ``sigma^2 = integral_0^inf S(Omega) dOmega`` [m^2].
* Temporal PSD at the wheel, speed ``V`` [m/s]: one-sided in **m^2/Hz**,
  ``S_t(f) = (2 pi / V) S(2 pi f / V)``, so that
  ``integral_0^inf S_t(f) df = sigma^2`` (the density transforms with
  ``dOmega = (2 pi / V) df``).
* Shaping filters are driven by **unit-intensity white noise** ``w``
  (``E[w(t) w(t+tau)] = delta(tau)``; two-sided PSD 1 per Hz, one-sided 2
  per Hz). Then the variance of the filter output equals its squared H2
  norm, and its one-sided PSD in m^2/Hz equals :meth:`TrackSpectrum.temporal_psd`.

Named spectra (:data:`TRACK_SPECTRA`)
-------------------------------------
``erri-low``, ``erri-high``
    ERRI B176 (ORE B176) vertical level, the "German" low/high-interference
    form ``S = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))``,
    ``Omega_c = 0.8246 rad/m``, ``Omega_r = 0.0206 rad/m``, ``A_v = 4.032e-7``
    (low) and ``1.080e-6`` (high) m rad. Bounded at ``Omega -> 0``.
``fra-1`` .. ``fra-6``
    US FRA track classes (Hamid & Yang), ``S = k A_v Omega_c^2 / (Omega^2
    (Omega^2 + Omega_c^2))``, ``k = 0.25``, ``Omega_c = 0.8245 rad/m``,
    ``A_v`` = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339 cm^2 rad/m for
    classes 1..6. Unbounded at ``Omega -> 0``: it is used with a sharp
    long-wavelength cut-off, by default wavelengths up to 100 m
    (``max_wavelength_m``, a parameter).

Sources and checks are in ``docs/track.md`` and ``tests/data/``.
"""

from __future__ import annotations

import csv
import math
import os
import re
import sys
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._errors import TrackError
from .._results import plain
from .._textio import parse_number, shorten
from .._validate import describe, is_finite, path_like, real_number, to_float
from ..vehicle.parameters import VehicleParameters

if TYPE_CHECKING:  # python-control is imported by shaping_filter(), which returns its system
    import control

__all__ = [
    "TRACK_SPECTRA", "TrackSpectrum", "TrackProfile", "track_spectrum", "load_track",
    "speed_ms", "wheel_offsets", "wheel_delays", "random_profile", "FRA_DEFAULT_MAX_WAVELENGTH_M",
    "MAX_SPEED_KMH",
]

#: Most samples of one random profile (about 0.3 GB of work arrays); a guard
#: against a length or spacing that would exhaust memory.
_MAX_PROFILE_POINTS = 2**24

#: Highest speed accepted: beyond any railway (the record is 574.8 km/h, 2007). [km/h]
MAX_SPEED_KMH = 1000.0

#: Largest accepted user PSD table file (16 MiB). [bytes]
MAX_TABLE_BYTES = 1 << 24
#: Default long-wavelength cut-off of the FRA spectra. [m]
FRA_DEFAULT_MAX_WAVELENGTH_M = 100.0

_ERRI_SOURCE = ("ERRI B176 (ORE B176) vertical level; constants as quoted in the GENSYS "
                "TRC_IPSD manual (ORE B176 high level) and public railway-dynamics code")
_FRA_SOURCE = ("US FRA track classes 1-6 (Hamid & Yang 1981; Garg & Dukkipati 1984); "
               "A_v in cm^2 rad/m, Omega_c = 0.8245 rad/m, k = 0.25")

#: Named spectra: parameters in the units of their sources.
#: ``A_v`` [m rad] (= m^2 (rad/m)), ``Omega_c``, ``Omega_r`` [rad/m], ``k`` [-].
TRACK_SPECTRA: dict[str, dict] = {
    "erri-low": {"form": "erri", "A_v": 4.032e-7, "Omega_c": 0.8246, "Omega_r": 0.0206,
                 "description": "ERRI B176 vertical level, low irregularity", "source": _ERRI_SOURCE},
    "erri-high": {"form": "erri", "A_v": 1.080e-6, "Omega_c": 0.8246, "Omega_r": 0.0206,
                  "description": "ERRI B176 vertical level, high irregularity", "source": _ERRI_SOURCE},
}
for _cls, _av_cm2 in zip(range(1, 7), (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339)):
    TRACK_SPECTRA[f"fra-{_cls}"] = {
        "form": "fra", "A_v": _av_cm2 * 1e-4, "Omega_c": 0.8245, "k": 0.25,
        "description": f"US FRA class {_cls} vertical profile", "source": _FRA_SOURCE}
del _cls, _av_cm2


# ------------------------------------------------------------------ helpers
def speed_ms(speed_kmh) -> float:
    """Convert a speed to m/s, checking it is finite and positive.

    Parameters
    ----------
    speed_kmh : float
        Vehicle speed. [km/h]

    Returns
    -------
    float
        Speed. [m/s]
    """
    def refused():
        return TrackError(f"speed_kmh: expected a finite speed > 0 km/h, got {describe(speed_kmh)}")

    if isinstance(speed_kmh, (complex, np.complexfloating, bool, np.bool_)):
        raise refused()
    v = to_float(speed_kmh, refused)
    if not math.isfinite(v) or v <= 0.0 or v > MAX_SPEED_KMH:
        raise TrackError(f"speed_kmh: expected a finite speed > 0 and <= {MAX_SPEED_KMH:g} km/h, got {v:g}")
    if v / 3.6 < sys.float_info.min:
        raise TrackError(f"speed_kmh: {v:g} km/h is below the smallest normal float in m/s; expected a "
                         f"speed > 0 km/h that is representable")
    return v / 3.6


def wheel_offsets(params: VehicleParameters | None = None) -> np.ndarray:
    """Distances of the four wheels behind wheel 1.

    Parameters
    ----------
    params : VehicleParameters, optional
        Vehicle (default Table 2); ``l_c``, ``l_b`` are half distances.

    Returns
    -------
    numpy.ndarray
        ``[0, 2 l_b, 2 l_c, 2 l_c + 2 l_b]``, shape (4,). [m]
    """
    p = VehicleParameters() if params is None else params
    if not isinstance(p, VehicleParameters):
        raise TrackError(f"params: expected a VehicleParameters, got {type(p).__name__}")
    return np.array([0.0, 2 * p.l_b, 2 * p.l_c, 2 * p.l_c + 2 * p.l_b])


def wheel_delays(params: VehicleParameters | None, speed_kmh) -> np.ndarray:
    """Time delays of the four wheels behind wheel 1.

    ``tau_i = (distance of wheel i behind wheel 1) / V``.

    Parameters
    ----------
    params : VehicleParameters or None
        Vehicle (None: Table 2).
    speed_kmh : float
        Speed, > 0. [km/h]

    Returns
    -------
    numpy.ndarray
        Delays, shape (4,). [s]

    Examples
    --------
    >>> wheel_delays(None, 36.0)        # 10 m/s, 2l_b = 2.5 m, 2l_c = 17.5 m
    array([0.  , 0.25, 1.75, 2.  ])
    """
    return wheel_offsets(params) / speed_ms(speed_kmh)


def _as_wavenumber(wavenumber) -> np.ndarray:
    om = np.asarray(wavenumber, dtype=float)
    if not np.all(np.isfinite(om)) or np.any(om < 0):
        raise TrackError(f"wavenumber: expected finite wavenumbers >= 0 rad/m, got {wavenumber!r}")
    return om


# ------------------------------------------------------------- the spectrum
@dataclass(frozen=True, eq=False)
class TrackSpectrum:
    """A one-sided vertical track irregularity spectrum.

    Rational spectra have the form ``S(Omega) = gain / ((Omega^2 + a^2)
    (Omega^2 + b^2))`` (ERRI: ``a = Omega_r``, ``b = Omega_c``, ``gain =
    A_v Omega_c^2``; FRA: ``a = 0``, ``b = Omega_c``, ``gain = k A_v
    Omega_c^2``). Tables are interpolated log-log between their points.
    Outside ``[min_wavenumber, max_wavenumber]`` the spectrum is zero (a
    sharp cut-off).

    Attributes
    ----------
    name : str
        Name, e.g. ``"erri-low"``.
    kind : {"rational", "table"}
    gain : float
        Rational numerator. [m^2 (rad/m)^3]
    a, b : float
        Rational corner wavenumbers, ``0 <= a < b``. [rad/m]
    wavenumber, psd : numpy.ndarray or None
        Table points. [rad/m], [m^2/(rad/m)]
    min_wavenumber, max_wavenumber : float
        Band of the spectrum (``2 pi / max_wavelength`` .. ``2 pi /
        min_wavelength``). [rad/m]
    description, source : str
    """

    name: str
    kind: str
    gain: float = 0.0
    a: float = 0.0
    b: float = 0.0
    wavenumber: np.ndarray | None = None
    psd: np.ndarray | None = None
    min_wavenumber: float = 0.0
    max_wavenumber: float = math.inf
    description: str = ""
    source: str = ""

    def __repr__(self):
        band = ""
        if self.min_wavenumber > 0 or math.isfinite(self.max_wavenumber):
            band = f", band=[{self.min_wavenumber:g}, {self.max_wavenumber:g}] rad/m"
        return f"TrackSpectrum({self.name!r}, kind={self.kind!r}{band})"

    # ............................................................. queries
    @property
    def is_rational(self) -> bool:
        """True for a rational spectrum bounded at 0 with no cut-off.

        Exactly these spectra have a finite-dimensional shaping filter and
        can be used with the exact covariance (Lyapunov) method.
        """
        return (self.kind == "rational" and self.a > 0 and self.min_wavenumber == 0.0
                and math.isinf(self.max_wavenumber))

    @property
    def max_wavelength_m(self) -> float:
        """Longest wavelength in the band (inf if none). [m]"""
        return math.inf if self.min_wavenumber == 0 else 2 * math.pi / self.min_wavenumber

    @property
    def min_wavelength_m(self) -> float:
        """Shortest wavelength in the band (0 if none). [m]"""
        return 0.0 if math.isinf(self.max_wavenumber) else 2 * math.pi / self.max_wavenumber

    def band_hz(self, speed_kmh) -> tuple[float, float]:
        """Temporal band ``(V Omega_min, V Omega_max) / (2 pi)``. [Hz]

        Parameters
        ----------
        speed_kmh : float
            Vehicle speed ``V``. [km/h]

        Returns
        -------
        tuple of float
            Lowest and highest temporal frequency of the band. [Hz]
        """
        v = speed_ms(speed_kmh)
        return v * self.min_wavenumber / (2 * math.pi), v * self.max_wavenumber / (2 * math.pi)

    def corner_wavenumbers(self) -> tuple[float, ...]:
        """Wavenumbers where the spectrum changes slope. [rad/m]"""
        if self.kind == "rational":
            return tuple(w for w in (self.a, self.b) if w > 0)
        return (float(self.wavenumber[0]), float(self.wavenumber[-1]))

    # ......................................................... evaluation
    def spatial_psd(self, wavenumber) -> np.ndarray:
        """One-sided spatial PSD.

        Parameters
        ----------
        wavenumber : array_like
            Wavenumbers ``Omega >= 0``. [rad/m]

        Returns
        -------
        numpy.ndarray
            ``S(Omega)``. [m^2/(rad/m)]; 0 outside the band.
        """
        om = _as_wavenumber(wavenumber)
        inside = (om >= self.min_wavenumber) & (om <= self.max_wavenumber)
        out = np.zeros(om.shape)
        if self.kind == "rational":
            o2 = om[inside] ** 2
            with np.errstate(divide="ignore"):
                out[inside] = self.gain / ((o2 + self.a ** 2) * (o2 + self.b ** 2))
        else:
            k, s = self.wavenumber, self.psd
            inside &= (om >= k[0]) & (om <= k[-1])
            out[inside] = np.exp(np.interp(np.log(om[inside]), np.log(k), np.log(s)))
        return out

    def temporal_psd(self, frequency_hz, speed_kmh) -> np.ndarray:
        """One-sided displacement PSD seen by a wheel at speed V.

        ``S_t(f) = (2 pi / V) S(2 pi f / V)``.

        Parameters
        ----------
        frequency_hz : array_like
            Frequencies >= 0. [Hz]
        speed_kmh : float
            Speed > 0. [km/h]

        Returns
        -------
        numpy.ndarray
            ``S_t(f)``. [m^2/Hz]
        """
        v = speed_ms(speed_kmh)
        f = np.asarray(frequency_hz, dtype=float)
        if not np.all(np.isfinite(f)) or np.any(f < 0):
            raise TrackError(f"frequency_hz: expected finite frequencies >= 0 Hz, got {frequency_hz!r}")
        return (2 * math.pi / v) * self.spatial_psd(2 * math.pi * f / v)

    # ..................................................... shaping filter
    def regularised(self, max_wavelength_m: float | None = None) -> "TrackSpectrum":
        """A rational spectrum bounded at 0 that a shaping filter can realise.

        For FRA (``a = 0``) the factor ``Omega^2`` becomes ``Omega^2 +
        Omega_0^2`` with ``Omega_0 = 2 pi / max_wavelength_m`` (default: the
        spectrum's own cut-off wavelength, else 100 m); the sharp band is
        dropped. The result equals the original within 1 % for wavelengths
        shorter than ``max_wavelength_m / 10``. A spectrum that is already
        rational and bounded loses only its band limits.

        Parameters
        ----------
        max_wavelength_m : float, optional
            Wavelength of the low-wavenumber corner. [m]
        """
        if self.kind != "rational":
            raise TrackError(f"track {self.name!r}: a table spectrum has no rational form to regularise")
        if self.a > 0:
            return replace(self, min_wavenumber=0.0, max_wavenumber=math.inf,
                           name=self.name if self.is_rational else f"{self.name}~")
        lam = max_wavelength_m if max_wavelength_m is not None else (
            self.max_wavelength_m if math.isfinite(self.max_wavelength_m) else FRA_DEFAULT_MAX_WAVELENGTH_M)
        if not (isinstance(lam, (int, float)) and is_finite(lam) and lam > 0):
            raise TrackError(f"max_wavelength_m: expected a finite wavelength > 0 m, got {lam!r}")
        return replace(self, a=2 * math.pi / lam, min_wavenumber=0.0, max_wavenumber=math.inf,
                       name=f"{self.name}~{lam:g}m",
                       description=f"{self.description}, regularised: Omega^2 -> Omega^2 + (2 pi/{lam:g} m)^2")

    def shaping_filter(self, speed_kmh) -> control.StateSpace:
        """State-space filter from unit-intensity white noise to the profile.

        ``G(s) = sqrt(pi gain V^3) / ((s + a V)(s + b V))``, driven by white
        noise ``w`` with ``E[w(t) w(t+tau)] = delta(tau)``: the one-sided
        PSD of its output ``z_track`` [m] is :meth:`temporal_psd` [m^2/Hz],
        and ``var(z_track) = ||G||_2^2``. The second output is
        ``z_track_dot = dz/dt`` [m/s] (both are states, so chains with a
        vehicle stay strictly proper).

        Only for :attr:`is_rational` spectra; for FRA use
        ``spectrum.regularised().shaping_filter(v)``.

        Parameters
        ----------
        speed_kmh : float
            Speed > 0. [km/h]

        Returns
        -------
        control.StateSpace
            2 states, input ``w``, outputs ``z_track``, ``z_track_dot``.
        """
        import control                    # here: the sweeps take the matrices, without python-control

        return control.ss(*self.shaping_matrices(speed_kmh), inputs=["w"], outputs=["z_track", "z_track_dot"],
                          states=["xf_1", "xf_2"], name=f"track_{self.name}")

    def shaping_matrices(self, speed_kmh) -> tuple:
        """``(A, B, C, D)`` of :meth:`shaping_filter`, as numpy arrays.

        Parameters
        ----------
        speed_kmh : float
            Speed > 0. [km/h]

        Returns
        -------
        tuple of numpy.ndarray
            Shapes (2, 2), (2, 1), (2, 2), (2, 1); states ``xf_1, xf_2``,
            input ``w``, outputs ``z_track`` [m] and ``z_track_dot`` [m/s].
        """
        v = speed_ms(speed_kmh)
        if not self.is_rational:
            why = ("it is unbounded at zero wavenumber (FRA form)" if self.kind == "rational" and self.a == 0
                   else "it has a sharp band limit" if self.kind == "rational" else "it is a table")
            raise TrackError(
                f"track {self.name!r}: no finite shaping filter because {why}; "
                f"expected a rational spectrum bounded at 0 (use spectrum.regularised())")
        p, q = self.a * v, self.b * v
        K = math.sqrt(math.pi * self.gain * v ** 3)
        A = np.array([[0.0, 1.0], [-p * q, -(p + q)]])
        B = np.array([[0.0], [1.0]])
        C = np.array([[K, 0.0], [0.0, K]])
        D = np.zeros((2, 1))
        return A, B, C, D

    # ........................................................... tables
    @classmethod
    def from_csv(cls, path, wavenumber_unit: str | None = None, psd_unit: str | None = None,
                 sided: str = "one", name: str | None = None) -> "TrackSpectrum":
        """Load a user PSD table (CSV of wavenumber and PSD).

        The file has two numeric columns; lines starting with ``#`` are
        comments; an optional header row names the columns with their
        units in brackets, e.g. ``wavenumber [rad/m],psd [m^2/(rad/m)]``.
        Units may instead (or also, consistently) be passed as arguments.

        Parameters
        ----------
        path : str or path-like
            The CSV file.
        wavenumber_unit : {"rad/m", "1/m"}, optional
            Unit of column 1 (``1/m`` = cycles per metre).
        psd_unit : str, optional
            Unit of column 2: ``L^2/(W)`` with ``L`` in m, cm, mm and ``W``
            in rad/m, 1/m; e.g. ``m^2/(rad/m)``, ``mm^2/(1/m)``.
        sided : {"one", "two"}
            ``"two"``: the table is a two-sided density; it is doubled.
        name : str, optional
            Name of the spectrum (default: the file name).

        Returns
        -------
        TrackSpectrum
            A ``"table"`` spectrum in rad/m and m^2/(rad/m), one-sided,
            zero outside the table's wavenumber range.
        """
        path = Path(path)
        label = str(path)
        from .._textio import read_text

        text = read_text(path, f"track table {label!r}", TrackError, MAX_TABLE_BYTES, unreadable="cannot read")
        rows, header = [], None
        for lineno, line in enumerate(text.splitlines(), 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            cells = [c.strip() for c in next(csv.reader([s]))]
            try:
                vals = [parse_number(c) for c in cells]
            except ValueError:
                if header is None and not rows:
                    header = cells
                    continue
                raise TrackError(f"track table {label!r} line {lineno}: expected two numbers, "
                                 f"got {shorten(s, 60)}") from None
            if len(vals) != 2:
                raise TrackError(f"track table {label!r} line {lineno}: expected 2 columns, got {len(vals)}")
            rows.append(vals)
        if header is not None and len(header) != 2:
            raise TrackError(f"track table {label!r}: header must name 2 columns, got {shorten(', '.join(header), 80)}")
        hk = _bracket_unit(header[0]) if header else None
        hp = _bracket_unit(header[1]) if header else None
        wu = _merge_unit(label, "wavenumber_unit", wavenumber_unit, hk)
        pu = _merge_unit(label, "psd_unit", psd_unit, hp)
        k_factor = _wavenumber_factor(label, wu)
        p_factor = _psd_factor(label, pu)
        if sided not in ("one", "two"):
            raise TrackError(f"sided: expected 'one' or 'two', got {sided!r}")
        if len(rows) < 2:
            raise TrackError(f"track table {label!r}: expected at least 2 rows of (wavenumber, psd), got {len(rows)}")
        arr = np.array(rows)
        k, s = arr[:, 0] * k_factor, arr[:, 1] * p_factor * (2.0 if sided == "two" else 1.0)
        if not np.all(np.isfinite(arr)):
            raise TrackError(f"track table {label!r}: expected finite numbers, found nan/inf")
        if np.any(k <= 0) or np.any(np.diff(k) <= 0):
            raise TrackError(f"track table {label!r}: expected wavenumbers > 0 and strictly increasing")
        if np.any(s <= 0):
            raise TrackError(f"track table {label!r}: expected PSD values > 0 (log-log interpolation)")
        k.setflags(write=False)
        s.setflags(write=False)
        return cls(name=name or path.name, kind="table", wavenumber=k, psd=s,
                   min_wavenumber=float(k[0]), max_wavenumber=float(k[-1]),
                   description=f"user PSD table {path.name}", source=label)


_UNIT_RE = re.compile(r"\[([^\]]*)\]")


def _bracket_unit(cell: str) -> str | None:
    m = _UNIT_RE.search(cell)
    return m.group(1).strip() if m else None


def _norm_unit(u: str) -> str:
    return u.replace(" ", "").replace("**", "^").replace("²", "^2").replace("cycle/m", "1/m").replace("cycles/m", "1/m")


def _merge_unit(label, what, given, header):
    if given is None and header is None:
        raise TrackError(f"track table {label!r}: {what} not declared; expected it in the header "
                         f"(e.g. 'wavenumber [rad/m],psd [m^2/(rad/m)]') or as an argument")
    if given is not None and header is not None and _norm_unit(given) != _norm_unit(header):
        raise TrackError(f"track table {label!r}: {what} {given!r} contradicts the header unit {header!r}")
    return _norm_unit(given if given is not None else header)


def _wavenumber_factor(label, unit) -> float:
    factors = {"rad/m": 1.0, "1/m": 2 * math.pi}
    if unit not in factors:
        raise TrackError(f"track table {label!r}: wavenumber_unit {unit!r} unknown; expected 'rad/m' or '1/m'")
    return factors[unit]


def _psd_factor(label, unit) -> float:
    m = re.fullmatch(r"(m|cm|mm)\^2/\(?(rad/m|1/m)\)?", unit)
    if not m:
        raise TrackError(f"track table {label!r}: psd_unit {unit!r} unknown; expected L^2/(W) with "
                         f"L in m, cm, mm and W in rad/m, 1/m, e.g. 'm^2/(rad/m)'")
    length = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}[m.group(1)]
    per = {"rad/m": 1.0, "1/m": 1.0 / (2 * math.pi)}[m.group(2)]
    return length ** 2 * per


def track_spectrum(name: str, max_wavelength_m: float | None = None,
                   min_wavelength_m: float | None = None) -> TrackSpectrum:
    """Return a named track spectrum.

    Parameters
    ----------
    name : str
        One of :data:`TRACK_SPECTRA`: ``erri-low``, ``erri-high``,
        ``fra-1`` .. ``fra-6``.
    max_wavelength_m : float, optional
        Long-wavelength cut-off (longest wavelength kept). Default: none
        for ERRI (bounded at 0), 100 m for FRA. ``inf`` removes it. [m]
    min_wavelength_m : float, optional
        Short-wavelength cut-off (default none). [m]

    Returns
    -------
    TrackSpectrum

    Examples
    --------
    >>> s = track_spectrum("erri-low")
    >>> round(float(s.spatial_psd(0.0)), 8)     # A_v / Omega_r^2  [m^2/(rad/m)]
    0.00095014
    """
    if not isinstance(name, str) or name not in TRACK_SPECTRA:
        raise TrackError(f"track {name!r}: unknown; expected one of {', '.join(TRACK_SPECTRA)} "
                         f"or a CSV table")
    d = TRACK_SPECTRA[name]
    if d["form"] == "erri":
        gain, a = d["A_v"] * d["Omega_c"] ** 2, d["Omega_r"]
        default_lam = math.inf
    else:
        gain, a = d["k"] * d["A_v"] * d["Omega_c"] ** 2, 0.0
        default_lam = FRA_DEFAULT_MAX_WAVELENGTH_M
    lam_max = default_lam if max_wavelength_m is None else _check_wavelength("max_wavelength_m", max_wavelength_m)
    lam_min = 0.0 if min_wavelength_m is None else _check_wavelength("min_wavelength_m", min_wavelength_m)
    if a == 0.0 and math.isinf(lam_max):
        raise TrackError(f"max_wavelength_m: track {name!r} is unbounded at zero wavenumber; "
                         f"expected a finite cut-off wavelength (default {FRA_DEFAULT_MAX_WAVELENGTH_M:g} m)")
    if lam_min >= lam_max:
        raise TrackError(f"min_wavelength_m: expected < max_wavelength_m = {lam_max:g} m, got {lam_min:g}")
    return TrackSpectrum(name=name, kind="rational", gain=gain, a=a, b=d["Omega_c"],
                         min_wavenumber=0.0 if math.isinf(lam_max) else 2 * math.pi / lam_max,
                         max_wavenumber=math.inf if lam_min == 0 else 2 * math.pi / lam_min,
                         description=d["description"], source=d["source"])


def _table_band(table: TrackSpectrum, max_wavelength_m, min_wavelength_m) -> TrackSpectrum:
    """``table`` with its band narrowed to the cut-off wavelengths given (None: the table's own limit)."""
    if max_wavelength_m is None and min_wavelength_m is None:
        return table
    lo, hi = table.min_wavenumber, table.max_wavenumber
    if max_wavelength_m is not None:
        lam = _check_wavelength("max_wavelength_m", max_wavelength_m)
        lo = max(lo, 0.0 if math.isinf(lam) else 2 * math.pi / lam)
    if min_wavelength_m is not None:
        lam = _check_wavelength("min_wavelength_m", min_wavelength_m)
        hi = min(hi, 2 * math.pi / lam)
    if not lo < hi:
        given = {k: v for k, v in (("max_wavelength_m", max_wavelength_m), ("min_wavelength_m", min_wavelength_m))
                 if v is not None}
        raise TrackError(f"{', '.join(given)}: track table {table.name!r} covers wavelengths "
                         f"{2 * math.pi / table.max_wavenumber:g}-{2 * math.pi / table.min_wavenumber:g} m; "
                         f"expected a cut-off that leaves a band of it, got "
                         f"{', '.join(f'{v!r} m' for v in given.values())}")
    return replace(table, min_wavenumber=lo, max_wavenumber=hi)


def _check_wavelength(field_name, value) -> float:
    try:
        v = float(value)
    except OverflowError:
        v = math.inf
    except (TypeError, ValueError):
        v = math.nan
    if math.isnan(v) or v <= 0:
        raise TrackError(f"{field_name}: expected a wavelength > 0 m (or inf), got {value!r}")
    return v


def load_track(spec, max_wavelength_m: float | None = None, min_wavelength_m: float | None = None,
               wavenumber_unit: str | None = None, psd_unit: str | None = None) -> TrackSpectrum:
    """Resolve a track given by name, CSV path or :class:`TrackSpectrum`.

    Parameters
    ----------
    spec : str, path-like or TrackSpectrum
        A name of :data:`TRACK_SPECTRA`, or a path to a CSV table (see
        :meth:`TrackSpectrum.from_csv`).
    max_wavelength_m, min_wavelength_m : float, optional
        Cut-offs (see :func:`track_spectrum`): of a named spectrum, or the
        band of a CSV table narrowed to them (the table is zero outside its
        rows already; a cut-off outside them changes nothing). [m]
    wavenumber_unit, psd_unit : str, optional
        Units of a CSV table when its header does not declare them.

    Raises
    ------
    TrackError
        For an unknown name, a bad table, a cut-off that is not a
        wavelength > 0 m, or cut-offs that leave no band.
    """
    if isinstance(spec, TrackSpectrum):
        return spec
    if isinstance(spec, str) and spec in TRACK_SPECTRA:
        given = [n for n, v in (("wavenumber_unit", wavenumber_unit), ("psd_unit", psd_unit)) if v is not None]
        if given:
            raise TrackError(f"{given[0]}: applies to a CSV table only; the named spectrum {spec!r} has "
                             f"its own units (omit it)")
        return track_spectrum(spec, max_wavelength_m, min_wavelength_m)
    if isinstance(spec, (str, os.PathLike)):
        path_like("track", spec, TrackError)
    if isinstance(spec, (str, os.PathLike)) and (str(spec).lower().endswith(".csv") or Path(spec).is_file()):
        table = TrackSpectrum.from_csv(spec, wavenumber_unit=wavenumber_unit, psd_unit=psd_unit)
        return _table_band(table, max_wavelength_m, min_wavelength_m)
    raise TrackError(f"track {shorten(spec, 60) if isinstance(spec, str) else describe(spec)}: unknown; expected one of "
                     f"{', '.join(TRACK_SPECTRA)} or a CSV table")


# ------------------------------------------------------------ random profile
@dataclass(frozen=True, eq=False)
class TrackProfile:
    """A sampled vertical profile, periodic with period ``length_m``.

    Attributes
    ----------
    position_m : numpy.ndarray
        Sample positions ``0, dx, ..., L - dx``. [m]
    elevation_m : numpy.ndarray
        Vertical irregularity. [m]
    track : str
        Name of the spectrum it was drawn from.
    """

    position_m: np.ndarray
    elevation_m: np.ndarray
    track: str = ""

    @property
    def length_m(self) -> float:
        """Period of the profile. [m]"""
        return float(self.position_m[1] - self.position_m[0]) * self.position_m.size

    def at(self, position_m) -> np.ndarray:
        """Elevation at arbitrary positions (periodic, linear interpolation). [m]

        Parameters
        ----------
        position_m : array_like
            Positions along the track, any real value (the profile repeats
            with period ``length_m``). [m]

        Returns
        -------
        numpy.ndarray
            Elevations, same shape as ``position_m``. [m]
        """
        x = np.asarray(position_m, dtype=float)
        L = self.length_m
        xp = np.append(self.position_m, L)
        zp = np.append(self.elevation_m, self.elevation_m[0])
        return np.interp(np.mod(x, L), xp, zp)

    def wheel_inputs(self, params: VehicleParameters | None, speed_kmh, time_s) -> np.ndarray:
        """Elevations under the four wheels, wheel 1 at ``x = V t``.

        Parameters
        ----------
        params : VehicleParameters or None
            Vehicle whose wheel spacing is used; ``None`` for Table 2.
        speed_kmh : float
            Vehicle speed ``V``. [km/h]
        time_s : array_like
            Times. [s]

        Returns
        -------
        numpy.ndarray
            Shape (4, n_t): ``z(V t - s_i)`` with ``s_i`` from
            :func:`wheel_offsets`. [m]
        """
        v = speed_ms(speed_kmh)
        t = np.asarray(time_s, dtype=float)
        return np.array([self.at(v * t - s) for s in wheel_offsets(params)])

    def to_dict(self) -> dict:
        """Plain data (JSON-ready): positions [m], elevations [m] and the spectrum's name."""
        return plain({"position_m": self.position_m, "elevation_m": self.elevation_m, "track": self.track,
                      "length_m": self.length_m})

    def __str__(self) -> str:
        z = np.asarray(self.elevation_m)
        rms = float(np.sqrt(np.mean(z ** 2))) if z.size else float("nan")
        return (f"Track profile {self.track or '(unnamed)'}: {z.size} samples over {self.length_m:g} m, "
                f"rms {1e3 * rms:.3g} mm")

    def plot(self, ax=None):
        """Plot elevation [mm] against position [m]; returns the line.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; default the current axes.

        Returns
        -------
        matplotlib.lines.Line2D
            The line drawn.

        Drawn by :func:`railride.plotting.response_plots.plot_track_profile`.
        """
        from ..plotting.response_plots import plot_track_profile

        return plot_track_profile(self, ax=ax)


def random_profile(track, length_m: float, dx_m: float = 0.25, seed=None,
                   amplitudes: str = "gaussian") -> TrackProfile:
    """Draw a random vertical profile with a given spectrum.

    Harmonic synthesis on the wavenumbers ``Omega_k = 2 pi k / L``
    (``k = 1 .. N/2 - 1``, ``N = L / dx``) with variance ``S(Omega_k)
    dOmega`` each, by an inverse FFT. The profile is periodic with period
    ``L``. Content above ``pi / dx`` (wavelengths shorter than ``2 dx``) and
    below ``2 pi / L`` is not represented.

    Parameters
    ----------
    track : TrackSpectrum or str
        The spectrum.
    length_m : float
        Profile length ``L`` (= period). [m]
    dx_m : float
        Sample spacing. [m]
    seed : int or numpy.random.Generator, optional
        Random source.
    amplitudes : {"gaussian", "deterministic"}
        ``"gaussian"``: complex Gaussian coefficients (a Gaussian process;
        the sample variance fluctuates, relative std ``sqrt(sum m_k^2) /
        sum m_k`` with ``m_k`` the harmonic variances). ``"deterministic"``:
        amplitude ``sqrt(2 S dOmega)`` and random phase (the variance over
        one period is exactly ``sum S dOmega``).

    Returns
    -------
    TrackProfile
    """
    spec = load_track(track)
    L = real_number("length_m", length_m, "m", TrackError, finite=False)
    dx = real_number("dx_m", dx_m, "m", TrackError, finite=False)
    if not (math.isfinite(L) and math.isfinite(dx) and dx > 0 and L >= 4 * dx):
        raise TrackError(f"length_m, dx_m: expected finite dx > 0 and length >= 4 dx, got {L!r}, {dx!r}")
    if amplitudes not in ("gaussian", "deterministic"):
        raise TrackError(f"amplitudes: expected 'gaussian' or 'deterministic', got {amplitudes!r}")
    if not L / dx <= _MAX_PROFILE_POINTS:
        raise TrackError(f"length_m, dx_m: {L:g} m at a {dx:g} m spacing is {L / dx:.3g} points; expected at most "
                         f"{_MAX_PROFILE_POINTS} (shorten the profile or widen the spacing)")
    n = int(round(L / dx))
    n += n % 2
    L = n * dx
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    k = np.arange(n // 2 + 1)
    d_om = 2 * math.pi / L
    var_k = spec.spatial_psd(k * d_om) * d_om
    var_k[0] = var_k[-1] = 0.0
    if amplitudes == "gaussian":
        c = (rng.standard_normal(k.size) + 1j * rng.standard_normal(k.size)) * np.sqrt(var_k)
    else:
        c = np.sqrt(2 * var_k) * np.exp(2j * math.pi * rng.random(k.size))
    z = np.fft.irfft(c * n / 2, n)
    return TrackProfile(position_m=np.arange(n) * dx, elevation_m=z, track=spec.name)
