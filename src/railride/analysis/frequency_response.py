"""Deterministic frequency-domain results of a model: transmissibility (Bode),
steady sine response, and the H2 norm.
"""

from __future__ import annotations
import math
import warnings
from dataclasses import dataclass, field
import numpy as np
from .._defaults import default_frequency_grid
from .._errors import ArgumentTypeError, ModelError, ParameterError, TrackError
from .._results import plain
from ..comfort.indices import ride_index
from ._plant import _Plant, _TWO_PI, _check_modes, _resolve_weighting
from .._lti import minimal_realization, sine_steady_state
from .._validate import real_array, real_number, text
from .random_response import _weighted_unit, coherent_sum

__all__ = ['h2_norm', 'transmissibility', 'Transmissibility', 'sine_response', 'SineResponse']



def h2_norm(sys) -> float:
    """H2 norm of a stable system, rigid-body states removed on purpose.

    Unlike ``control.norm(sys, 2)``, states that are structurally
    uncontrollable or unobservable are removed first (orthogonal Krylov
    projections), so marginal modes that do not reach the output (e.g.
    rigid-body modes of a free vehicle) do not make the norm infinite.
    Under unit-intensity white noise (``E[w(t)w(t+tau)] = I delta(tau)``)
    the output variance is ``h2_norm(sys)**2``.

    Parameters
    ----------
    sys : control.StateSpace or control.TransferFunction
        Continuous-time system.

    Returns
    -------
    float
        ``sqrt(trace(C P C'))`` with ``A P + P A' + B B' = 0`` on the minimal
        part; ``inf`` (with a RuntimeWarning) if ``D != 0`` or a marginal or
        unstable mode remains.
    """
    import control                      # here: a transmissibility needs neither it nor scipy
    import scipy.linalg as sla

    if isinstance(sys, control.TransferFunction):
        sys = control.ss(sys)
    if not isinstance(sys, control.StateSpace) or sys.isdtime(strict=True):
        raise ModelError("sys: expected a continuous-time StateSpace or TransferFunction")
    A, B, C, D = (np.asarray(m, float) for m in (sys.A, sys.B, sys.C, sys.D))
    if np.any(D != 0):
        warnings.warn("h2_norm: D != 0, the H2 norm is infinite", RuntimeWarning, stacklevel=2)
        return math.inf
    Ar, Br, Cr = minimal_realization(A, B, C)
    try:
        _check_modes(Ar, "system")
    except (TrackError, ModelError) as exc:
        warnings.warn(f"h2_norm: {exc}", RuntimeWarning, stacklevel=2)
        return math.inf
    if Ar.size == 0:
        return 0.0
    P = sla.solve_continuous_lyapunov(Ar, -Br @ Br.T)
    return math.sqrt(max(float(np.trace(Cr @ P @ Cr.T)), 0.0))



# -------------------------------------------------------- transmissibility
def _mode_marks(plant) -> list[dict]:
    if plant.kind == "model":
        from ..vehicle.modes import modal_analysis

        out = []
        for m in modal_analysis(plant.system).modes:
            if m.kind != "oscillatory":
                continue
            out.append({"frequency_hz": m.frequency_hz, "damped_frequency_hz": abs(m.eigenvalue.imag) / _TWO_PI,
                        "damping_ratio": m.damping_ratio, "dominant_dof": m.dominant_dof})
        return out
    out = []
    for l in np.linalg.eigvals(np.asarray(plant.system.A, float)):
        if l.imag > 0:
            out.append({"frequency_hz": abs(l) / _TWO_PI, "damped_frequency_hz": l.imag / _TWO_PI,
                        "damping_ratio": -l.real / abs(l), "dominant_dof": ""})
    return sorted(out, key=lambda d: d["frequency_hz"])



@dataclass(frozen=True)
class Transmissibility:
    """Frequency response of one output to one wheel input or the track.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        [Hz]
    response : numpy.ndarray
        Complex response. [output unit / m]
    output, input : str
        ``input`` is a wheel input or ``"track"`` (coherent, at speed).
    speed_kmh : float or None
        [km/h]
    unit : str
        Output unit.
    modes : list of dict
        ``frequency_hz`` (undamped), ``damped_frequency_hz``,
        ``damping_ratio``, ``dominant_dof`` of the oscillatory modes.
    weighting : str or None
    label : str
    """

    frequency_hz: np.ndarray
    response: np.ndarray
    output: str
    input: str
    speed_kmh: float | None = None
    unit: str = ""
    modes: list = field(default_factory=list)
    weighting: str | None = None
    label: str = ""

    @property
    def magnitude(self) -> np.ndarray:
        """|H|. [output unit / m]"""
        return np.abs(self.response)

    @property
    def phase_deg(self) -> np.ndarray:
        """Unwrapped phase. [deg]"""
        return np.degrees(np.unwrap(np.angle(self.response)))

    @property
    def peaks(self) -> list:
        """Resonance peaks of ``|H|``: interior local maxima, largest first.

        A magnitude still rising (or falling) at the grid's end is not a
        peak; an empty list means no interior maximum on this grid
        (:func:`railride.analysis.peaks.resonance_peaks`, default
        prominence 0.5 dB, at most five).

        Returns
        -------
        list of Peak
            ``frequency_hz`` [Hz] and ``magnitude`` [output unit / m].
        """
        from .peaks import resonance_peaks

        if np.size(self.frequency_hz) < 3:
            return []
        return resonance_peaks(self.frequency_hz, self.magnitude)

    def plot(self, axes=None, mark_modes: bool = True):
        """Bode plot (magnitude and phase); returns the drawn artists.

        Parameters
        ----------
        axes : sequence of matplotlib.axes.Axes, optional
            Magnitude and phase axes (default: a new figure).
        mark_modes : bool
            Mark the natural frequencies of the oscillatory modes.
        """
        from ..plotting.response_plots import plot_bode

        return plot_bode([self], axes=axes, mark_modes=mark_modes)

    def to_dict(self) -> dict:
        return plain({"frequency_hz": self.frequency_hz, "magnitude": self.magnitude,
                      "phase_deg": self.phase_deg, "output": self.output, "input": self.input,
                      "speed_kmh": self.speed_kmh, "unit": self.unit, "modes": self.modes,
                      "weighting": self.weighting, "label": self.label,
                      "peaks": [p.to_dict() for p in self.peaks]})

    def __str__(self) -> str:
        f = np.asarray(self.frequency_hz)
        src = f"track at {self.speed_kmh:g} km/h" if self.input == "track" else self.input
        w = f", {self.weighting}-weighted" if self.weighting else ""
        pk = self.peaks
        where = (", peaks " + ", ".join(f"{p.magnitude:.4g} at {p.frequency_hz:.3g} Hz" for p in pk)) if pk \
            else ", no interior peak"
        lab = f" [{self.label}]" if self.label else ""
        return (f"Transmissibility {src} -> {self.output}{w}{lab}: {f.size} frequencies "
                f"{f.min():g}-{f.max():g} Hz, max |H| {float(np.max(self.magnitude)):.4g} {self.unit}/m{where}")



def transmissibility(system, output, input: str = "z_w1", frequency_hz=None, speed_kmh=None,
                     params=None, weighting=None, label: str = "") -> Transmissibility:
    """Frequency response from a wheel input, or the coherent track, to an output.

    Parameters
    ----------
    system : HalfVehicle or control.StateSpace
    output : str
    input : str
        A wheel input (``z_w1`` ... ``x_w4``) or ``"track"``: the coherent
        four-wheel input ``sum_i H_i e^{-j w tau_i}`` at ``speed_kmh``.
    frequency_hz : array_like, optional
        Default 2000 log-spaced points 0.05-50 Hz. [Hz]
    speed_kmh : float, optional
        Needed for ``input="track"``. [km/h]
    params : VehicleParameters, optional
        Geometry for the delays (StateSpace systems).
    weighting : optional
        Weighting multiplied onto the output.
    label : str

    Returns
    -------
    Transmissibility
    """
    text("output", output, ArgumentTypeError, "an output name")
    text("input", input, ArgumentTypeError, "a wheel input name or 'track'")
    plant = _Plant(system, output, params)
    wt = _resolve_weighting(weighting)
    f = default_frequency_grid() if frequency_hz is None else \
        np.atleast_1d(real_array("frequency_hz", frequency_hz, finite=False, unit="Hz"))
    if not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise ParameterError("frequency_hz: expected finite frequencies > 0 Hz")
    if input == "track":
        if speed_kmh is None:
            raise TrackError("speed_kmh: input 'track' needs a speed > 0 km/h, got none")
        H = coherent_sum(plant.response(f), f, plant.wheel_delays(speed_kmh))
    else:
        if plant.kind == "model" and input not in system.inputs:
            raise ModelError(f"input {input!r}: unknown; expected 'track' or one of {', '.join(system.inputs)}")
        H = plant.response(f, inputs=[input])[0]
        speed_kmh = None
    if wt is not None:
        H = H * wt.response(f)
    return Transmissibility(f, H, output, input, None if speed_kmh is None else float(speed_kmh),
                            _weighted_unit(plant.unit, wt), _mode_marks(plant),
                            wt.label if wt is not None else None, label)



# ------------------------------------------------------------------- sine
@dataclass(frozen=True)
class SineResponse:
    """Steady-state response to a sine input (the paper's Fig. 4 test).

    Attributes
    ----------
    frequency_hz : float
        [Hz]
    input_amplitude : float
        [m]
    amplitude : float
        Peak of the steady-state (weighted) output. [unit]
    rms : float
        ``amplitude / sqrt(2)``. [unit]
    ride_index : float
        Eq. (1) of ``rms``. [-]
    phase_deg : float
        Phase of the output relative to the input. [deg]
    output, input, unit : str
    weighting : str or None
    """

    frequency_hz: float
    input_amplitude: float
    amplitude: float
    rms: float
    ride_index: float
    phase_deg: float
    output: str
    input: str
    unit: str = ""
    weighting: str | None = None

    def to_dict(self) -> dict:
        """Plain data (JSON-ready): every field."""
        return plain(dict(self.__dict__))

    def __str__(self) -> str:
        from ..comfort.naming import comfort_indices, index_label

        w = f" ({self.weighting}-weighted)" if self.weighting else ""
        ix = "".join(f", {index_label(k)} {v:.4f}" if isinstance(v, float) else f", {index_label(k)}: {v}"
                     for k, v in comfort_indices(self.rms, self.output, self.weighting, self.unit).items())
        return (f"Sine {self.input} {self.input_amplitude:g} m at {self.frequency_hz:g} Hz -> {self.output}{w}: "
                f"amplitude {self.amplitude:.6g} {self.unit}, rms {self.rms:.6g} {self.unit}, "
                f"phase {self.phase_deg:.1f} deg{ix}")



def sine_response(model, output, frequency_hz: float = 1.0, amplitude: float = 0.01,
                  input: str = "z_w1", weighting=None, speed_kmh=None, params=None) -> SineResponse:
    """Steady-state amplitude and RMS of an output for a sine input.

    ``y(t) = |W H| A sin(2 pi f t + phi)`` from the exact frequency response
    (no transient, no time stepping).

    Parameters
    ----------
    model : HalfVehicle or control.StateSpace
        The system.
    output : str
        Output name.
    frequency_hz : float
        Sine frequency > 0 (the paper: 2 pi rad/s = 1 Hz). [Hz]
    amplitude : float
        Input amplitude (the paper: 0.01 m). [m]
    input : str
        Wheel input (``"z_w1"``) or ``"track"`` (all wheels, delayed; needs
        ``speed_kmh``).
    weighting : str, control.TransferFunction or control.StateSpace, optional
        Weighting applied to the output.
    speed_kmh : float, optional
        Speed for ``input="track"``. [km/h]
    params : VehicleParameters, optional
        Geometry for the wheel delays of ``input="track"``.

    Returns
    -------
    SineResponse
    """
    f0 = real_number("frequency_hz", frequency_hz, "Hz", minimum=0, strict=True)
    a0 = real_number("amplitude", amplitude, "m", minimum=0)
    tr = transmissibility(model, output, input, [f0], speed_kmh, params, weighting)
    h = complex(tr.response[0])
    peak, rms = (float(x) for x in sine_steady_state(h, a0))
    return SineResponse(f0, a0, peak, rms, ride_index(rms), math.degrees(np.angle(h)), output, input,
                        tr.unit, tr.weighting)
