"""Time simulation of the half-vehicle from rest.

The response is computed by python-control's ``forced_response``, an exact
discretization (matrix exponential) of the linear system under a first-order
hold: the input is taken as linear between samples. The model is simulated in
its wheel-*velocity* input form, in which every output — bogie accelerations
through the primary dampers included — is proper; the velocity of the wheel
input is given exactly for a sine (:func:`sine_input`) and by second-order
finite differences otherwise. For a sine sampled at ``fs`` the hold error in
the response is of order ``(2 pi f / fs)^2 / 12`` (3e-6 at 1 Hz, 1 kHz).
"""

from __future__ import annotations

import csv
from numbers import Real
from dataclasses import dataclass

import control
import numpy as np

from .._errors import ParameterError, SignalError
from .._results import plain
from .._validate import describe, instance_of, is_finite, real_array, real_number
from ..vehicle.linear_model import LinearModel
from ..vehicle.model import HalfVehicle

__all__ = ["SimulationResult", "simulate", "simulate_system", "sine_input", "ACCELERATION_OUTPUTS",
           "time_vector", "check_sampling", "MAX_SAMPLES", "MIN_SAMPLES_PER_PERIOD", "track_input",
           "TRACK_RAMP_S"]

#: Largest number of samples a simulation accepts (about 100 MB per output row set).
MAX_SAMPLES = 2_000_000

#: Samples per period of the input a simulation needs: the first-order hold of a sine then errs
#: by (2 pi / 20)^2 / 12 = 0.8 % at most and a sampled peak by 1 - cos(pi / 20) = 1.2 % at most.
MIN_SAMPLES_PER_PERIOD = 20

#: Default fade-in of a track input (:func:`track_input`), the part of a record a comfort
#: evaluation skips by default. [s]
TRACK_RAMP_S = 2.0

#: The nine DOF accelerations, in model order, then the floor accelerations.
ACCELERATION_OUTPUTS = tuple(f"{d}_ddot" for d in HalfVehicle.dofs) + ("z_front_ddot", "z_centre_ddot", "z_rear_ddot")


@dataclass(frozen=True)
class SimulationResult:
    """Outputs of a time simulation.

    Attributes
    ----------
    t : numpy.ndarray
        Time, shape (n,). [s]
    y : numpy.ndarray
        Outputs, shape (n_outputs, n). [output units]
    outputs : tuple of str
        Output names.
    units : tuple of str
        Unit of each output.
    """

    t: np.ndarray
    y: np.ndarray
    outputs: tuple
    units: tuple

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.y[self.outputs.index(name)]
        except ValueError:
            raise SignalError(f"output {name!r}: not simulated; expected one of {', '.join(self.outputs)}") from None

    def max_abs(self, name: str, start_s: float = 0.0) -> float:
        """Largest |y| from ``start_s`` on (0: the whole record, start-up transient included).

        Parameters
        ----------
        name : str
            Output name.
        start_s : float
            Time from the record's first sample where the search starts,
            within the record. [s]

        Returns
        -------
        float
            [output unit]
        """
        y = self[name]
        span = float(self.t[-1] - self.t[0])
        start_s = real_number("start_s", start_s, "s", SignalError, minimum=0.0, maximum=span)
        return float(np.max(np.abs(y[self.t - self.t[0] >= start_s - 1e-12 * max(span, 1.0)])))

    @property
    def fs_hz(self) -> float:
        """Sampling rate of the record. [Hz]"""
        return float((self.t.size - 1) / (self.t[-1] - self.t[0]))

    def evaluate(self, name: str, weighting: str | None = "Wb", start_s: float = 0.0):
        """Time-domain ride metrics of one translational acceleration output.

        The output is treated as a measured record sampled at :attr:`fs_hz`:
        the whole record is weighted by the digital ISO 8041 / Sperling filter
        (from rest, as the simulation starts from rest), then, from
        ``start_s`` on,
        RMS, VDV (ISO 2631-1 Eq. 5, over the evaluated duration), MTVV (1 s),
        peak, crest factor, Sperling's W_z and the ISO 2631-1 basic-method
        check (:func:`railride.comfort.record.evaluate_channel`).

        Parameters
        ----------
        name : str
            A translational acceleration output (unit m/s^2), e.g.
            ``"z_centre_ddot"``.
        weighting : str or None
            Weighting name; None or ``"none"``: unweighted.
        start_s : float
            Skip the record before this time from its first sample (start-up
            transient, the fade-in of a track input, :data:`TRACK_RAMP_S`),
            >= 0 and at least 1 s before the end. [s]

        Returns
        -------
        railride.comfort.record.RecordEvaluation

        Raises
        ------
        SignalError
            For an output that is not simulated or not a translational
            acceleration, or a ``start_s`` that leaves less than 1 s.
        """
        from ..comfort.record import evaluate_channel

        samples = self[name]
        unit = self.units[self.outputs.index(name)]
        if unit.split(" ")[0] != "m/s^2":
            raise SignalError(f"output {name!r}: a {unit} output; the time-domain comfort metrics apply to "
                              f"translational accelerations in m/s^2")
        return evaluate_channel(samples, self.fs_hz, weighting, channel=name, start_s=start_s)

    @property
    def comfort_outputs(self) -> tuple:
        """The translational car-body and floor accelerations (what :meth:`evaluate` is for; not the bogies')."""
        return tuple(o for o, u in zip(self.outputs, self.units)
                     if u.split(" ")[0] == "m/s^2" and not o.startswith(("z_b", "x_b")))

    def to_dict(self) -> dict:
        """Plain data (JSON-ready): ``t`` [s], and per output its samples and unit."""
        return plain({"t": self.t, "outputs": list(self.outputs), "units": list(self.units),
                      "y": {n: row for n, row in zip(self.outputs, self.y)}})

    def __str__(self) -> str:
        t = np.asarray(self.t)
        span = f"{t[0]:g}-{t[-1]:g} s" if t.size else "empty"
        peaks = ", ".join(f"max |{n}| {self.max_abs(n):.4g} {u}" for n, u in zip(self.outputs[:3], self.units))
        more = f" (+{len(self.outputs) - 3} more outputs)" if len(self.outputs) > 3 else ""
        return (f"Simulation: {t.size} samples, {span}, {len(self.outputs)} outputs; over the whole record "
                f"(start-up transient included): {peaks}{more}")

    def to_csv(self, path) -> None:
        """Write ``t`` [s] and one column per output, atomically.

        Parameters
        ----------
        path : str or path-like
            The CSV file to write.
        """
        from .._atomic import atomic_path

        with atomic_path(path, "csv") as tmp, open(tmp, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["t", *self.outputs])
            for k in range(self.t.size):
                w.writerow([repr(float(self.t[k])), *(f"{v:.9e}" for v in self.y[:, k])])

    def plot(self, names=None, axes=None, label=None, **kw):
        """Plot outputs against time, one axis per output; returns the axes.

        Parameters
        ----------
        names : sequence of str, optional
            Outputs to plot (default all).
        axes : sequence of matplotlib.axes.Axes, optional
            One axis per output (default: a new figure).
        label : str, optional
            Legend label of the lines.
        **kw
            Passed to ``Axes.plot``.

        Drawn by :func:`railride.plotting.response_plots.plot_simulation`.
        """
        from ..plotting.response_plots import plot_simulation

        return plot_simulation(self, names=names, axes=axes, label=label, **kw)


def time_vector(duration_s: float, fs_hz: float) -> np.ndarray:
    """Sample times 0, 1/fs, ..., duration. [s]

    Parameters
    ----------
    duration_s : float
        Duration, > 0. [s]
    fs_hz : float
        Sampling rate, > 0. [Hz]

    Returns
    -------
    numpy.ndarray
        The times. [s]

    Raises
    ------
    ParameterError
        For a non-positive value or more than ``MAX_SAMPLES`` samples.
    """
    for name, v in (("duration_s", duration_s), ("fs_hz", fs_hz)):
        if not (isinstance(v, Real) and np.isfinite(_float(v)) and v > 0):
            raise ParameterError(f"{name}: expected a finite value > 0, got {describe(v)}")
    count = float(duration_s) * float(fs_hz) + 1.0
    if not count <= MAX_SAMPLES:
        raise ParameterError(f"duration_s: {float(duration_s):g} s at fs_hz {float(fs_hz):g} Hz gives {count:.3g} "
                             f"samples; expected at most {MAX_SAMPLES} (shorten the duration or lower the "
                             f"sampling rate)")
    n = int(round(duration_s * fs_hz)) + 1
    if n < 3:
        raise ParameterError(f"duration_s: {duration_s!r} s at fs_hz {fs_hz!r} Hz gives {n} samples; expected at least 3")
    return np.arange(n) / float(fs_hz)


def check_sampling(fs_hz: float, frequency_hz: float) -> None:
    """Refuse a sampling rate below :data:`MIN_SAMPLES_PER_PERIOD` times the input frequency.

    Parameters
    ----------
    fs_hz : float
        Sampling rate. [Hz]
    frequency_hz : float
        The sine input's frequency, > 0 (as :func:`sine_input` takes it). [Hz]
    """
    frequency_hz = real_number("frequency_hz", frequency_hz, "Hz", minimum=0, strict=True)
    fs_hz = real_number("fs_hz", fs_hz, "Hz", minimum=0, strict=True)
    need = MIN_SAMPLES_PER_PERIOD * frequency_hz
    if not fs_hz >= need:
        raise ParameterError(f"fs_hz: expected at least {MIN_SAMPLES_PER_PERIOD} samples per period of the "
                             f"{frequency_hz:g} Hz input, i.e. >= {need:g} Hz; got {fs_hz:g} Hz")


def sine_input(t, amplitude: float = 0.01, frequency_hz: float = 1.0):
    """A sine wheel input starting at rest: ``A sin(2 pi f t)`` and its derivative.

    Parameters
    ----------
    t : array_like
        Time. [s]
    amplitude : float
        Amplitude A. [m]
    frequency_hz : float
        Frequency f. [Hz] (the paper's "2 pi" read as rad/s is 1 Hz)

    Returns
    -------
    displacement, velocity : numpy.ndarray
        [m] and [m/s].
    """
    for name, v in (("amplitude", amplitude), ("frequency_hz", frequency_hz)):
        if not (isinstance(v, Real) and np.isfinite(_float(v)) and v > 0):
            raise ParameterError(f"{name}: expected a finite value > 0, got {describe(v)}")
    t = real_array("t", t, error=SignalError, finite=False, nonempty=False, unit="s")
    w = 2 * np.pi * frequency_hz
    if not is_finite(float(amplitude) * max(w, w * w)):
        raise ParameterError(f"amplitude: {float(amplitude):g} m at {float(frequency_hz):g} Hz gives a wheel "
                             f"velocity or acceleration beyond float range; expected a smaller amplitude")
    return amplitude * np.sin(w * t), amplitude * w * np.cos(w * t)


def track_input(params, track, speed_kmh: float, t, seed=None, ramp_s: float = TRACK_RAMP_S) -> dict:
    """Wheel displacements from a random profile of a track spectrum, for :func:`simulate`.

    The four wheels follow one profile (wheel ``i`` at ``V t - s_i``, see
    :func:`railride.track.wheel_offsets`). The profile is drawn by
    :func:`railride.track.random_profile` with spacing ``10 V / fs``, so it
    holds frequencies up to ``fs / 20`` at the wheels (the hold error stays
    below 1 %), and is faded in with a half-cosine over ``ramp_s`` so that
    the simulation can start from rest.

    Parameters
    ----------
    params : VehicleParameters or None
        For the wheel positions (default Table 2).
    track : str or TrackSpectrum
        Spectrum, e.g. ``"erri-low"``.
    speed_kmh : float
        Speed. [km/h]
    t : array_like
        Equally spaced sample times from 0. [s]
    seed : int, optional
        Random seed (reproducible profiles).
    ramp_s : float
        Fade-in time, > 0 (the simulation starts from rest). [s]

    Returns
    -------
    dict
        ``{"z_w1": ..., "z_w4": ...}`` displacements. [m]
    """
    from ..track.spectra import random_profile, speed_ms, wheel_offsets

    t = _check_times(t)
    fs = 1.0 / (t[1] - t[0])
    v = speed_ms(speed_kmh)
    if seed is not None and not isinstance(seed, np.random.Generator):
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ParameterError(f"seed: expected a whole number >= 0 (or a numpy Generator), got {seed!r}")
    ramp = real_number("ramp_s", ramp_s, "s (the fade-in time)", minimum=0, strict=True)
    if not ramp < t[-1]:
        raise ParameterError(f"duration_s: {t[-1]:g} s is not longer than the {ramp:g} s fade-in of the "
                             f"track input; expected a longer duration")
    dx = 10.0 * v / fs
    length = v * t[-1] + float(np.max(wheel_offsets(params))) + 4 * dx
    profile = random_profile(track, length, dx_m=dx, seed=seed)
    z = profile.wheel_inputs(params, speed_kmh, t)
    z = z * np.where(t < ramp, 0.5 - 0.5 * np.cos(np.pi * t / ramp), 1.0)   # one fade for all wheels
    return dict(zip(HalfVehicle.track_inputs, z))


def _float(v) -> float:
    """``float(v)``, or inf for an integer too large for a float."""
    try:
        return float(v)
    except OverflowError:
        return float("inf")


def _check_times(t) -> np.ndarray:
    t = real_array("t", t, error=SignalError, finite=False, nonempty=False, unit="s")
    if t.ndim != 1 or t.size < 3:
        raise SignalError(f"t: got shape {t.shape}; expected at least 3 sample times (1-D)")
    if not np.all(np.isfinite(t)):
        raise SignalError("t: expected finite sample times, got NaN or inf")
    return t


def _samples(label: str, data, names) -> np.ndarray:
    try:
        return np.array([np.asarray(data[n], dtype=float) for n in names])
    except KeyError as exc:
        raise ParameterError(f"{label}: no samples for {exc.args[0]!r}; expected the same keys as "
                             f"wheel_inputs") from None
    except (TypeError, ValueError, OverflowError):
        raise SignalError(f"{label}: expected arrays of numbers of equal length, one per input") from None


def simulate_system(sys: control.StateSpace, t, u, x0=None) -> np.ndarray:
    """Response of any state-space system, exact for linearly interpolated input.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system.
    t : array_like
        Equally spaced sample times, shape (n,). [s]
    u : array_like
        Inputs, shape (n_inputs, n) (or (n,) for one input).
    x0 : array_like, optional
        Initial state (default rest).

    Returns
    -------
    numpy.ndarray
        Outputs, shape (n_outputs, n).
    """
    instance_of("sys", sys, control.StateSpace, "a control.StateSpace")
    t = _check_times(t)
    dt = np.diff(t)
    if np.any(dt <= 0) or np.ptp(dt) > 1e-9 * max(dt.mean(), 1e-300) * t.size:
        raise SignalError("t: expected increasing, equally spaced sample times")
    u = np.atleast_2d(real_array("u", u, error=SignalError, finite=False, nonempty=False))
    if u.shape != (sys.ninputs, t.size):
        raise SignalError(f"u: expected shape ({sys.ninputs}, {t.size}), got {u.shape}")
    if not np.all(np.isfinite(u)):
        raise SignalError("u: expected finite input samples, got NaN or inf")
    resp = control.forced_response(sys, T=t, U=u, X0=0 if x0 is None else x0)
    return np.atleast_2d(resp.outputs)


def simulate(model: HalfVehicle, t, wheel_inputs: dict, wheel_velocities: dict | None = None,
             outputs=ACCELERATION_OUTPUTS) -> SimulationResult:
    """Simulate the half-vehicle from rest under wheel displacement inputs.

    Parameters
    ----------
    model : HalfVehicle
        The vehicle.
    t : array_like
        Equally spaced sample times starting at 0. [s]
    wheel_inputs : dict
        Wheel input name (``"z_w1"`` ...) -> displacement samples. [m]
        Wheels not named see no input.
    wheel_velocities : dict, optional
        Same keys -> input velocities [m/s] (exact derivative, e.g. from
        :func:`sine_input`); default: second-order finite differences.
    outputs : sequence of str
        Outputs to return (default every acceleration, the floor included).

    Returns
    -------
    SimulationResult

    Examples
    --------
    >>> t = time_vector(5.0, 200.0)
    >>> z, v = sine_input(t, 0.01, 1.0)
    >>> r = simulate(HalfVehicle(), t, {"z_w1": z}, {"z_w1": v})
    >>> r["theta_c_ddot"].shape
    (1001,)
    """
    if not isinstance(wheel_inputs, dict) or not wheel_inputs:
        raise ParameterError("wheel_inputs: expected a dict of wheel input name -> samples, got none")
    names = list(wheel_inputs)
    known = model.inputs if isinstance(model, LinearModel) else HalfVehicle.inputs
    for n in names:
        if n not in known:
            raise ParameterError(f"wheel_inputs: unknown input {n!r}; expected one of {', '.join(known)}")
    if not isinstance(model, LinearModel):
        raise ParameterError(f"model: expected a HalfVehicle (a LinearModel), got {type(model).__name__}")
    t = _check_times(t)
    disp = _samples("wheel_inputs", wheel_inputs, names)
    if disp.shape != (len(names), t.size):
        raise SignalError(f"wheel_inputs: expected {t.size} samples per input (as t), got shape {disp.shape[1:]}")
    if np.any(disp[:, 0] != 0):
        raise SignalError("wheel_inputs: the simulation starts from rest; expected zero input at t = 0")
    if wheel_velocities is None:
        vel = np.gradient(disp, t, axis=1, edge_order=2)
    else:
        if not isinstance(wheel_velocities, dict):
            raise ParameterError(f"wheel_velocities: expected a dict like wheel_inputs, got {type(wheel_velocities).__name__}")
        vel = _samples("wheel_velocities", wheel_velocities, names)
        if vel.shape != disp.shape:
            raise SignalError(f"wheel_velocities: expected shape {disp.shape} (as wheel_inputs), got {vel.shape}")
        if not np.all(np.isfinite(vel)):
            raise SignalError("wheel_velocities: expected finite samples, got NaN or inf")
    if not np.all(np.isfinite(disp)):
        raise SignalError("wheel_inputs: expected finite samples, got NaN or inf")
    if isinstance(outputs, str):
        outputs = [outputs]
    outputs = list(outputs)
    sys = model.statespace(inputs=names, outputs=outputs, input_form="velocity")
    y = np.asarray(simulate_system(sys, t, vel))     # a plain array (python-control's loses its labels when pickled)
    if not np.all(np.isfinite(y)):
        raise ParameterError("the response overflowed (non-finite accelerations); expected vehicle "
                             "parameters and inputs of realistic magnitude")
    return SimulationResult(t, y, tuple(outputs), tuple(model.output_unit(o) for o in outputs))
