"""The excitation cases: a steady sine on one wheel, or the coherent random track.

Passed whole to the batched engines (:mod:`railride.analysis.batched`), the
sweep, the design problem and the study; a :class:`TrackCase` resolves its
spectrum once, at construction.
"""

from __future__ import annotations
from dataclasses import dataclass, field
from .._errors import ParameterError
from .._validate import describe, positive_float
from ..vehicle.model import HalfVehicle

__all__ = ['CASES', 'SineCase', 'TrackCase', 'check_case']


#: Excitation cases of a sweep.
CASES = ("sine", "track")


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
