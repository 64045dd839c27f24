"""Ride analysis under a stationary random track: PSDs, RMS and H2 metrics.

The four wheels see one profile ``z(x)``; wheel ``i`` sees it delayed by
``tau_i`` (:func:`railride.track.wheel_delays`). They are always combined
coherently: the output per unit track displacement is
``H_c(f) = sum_i H_i(j 2 pi f) exp(-j 2 pi f tau_i)`` (:func:`coherent_input`),
never four independent noises.

Three ways to the variance of a (weighted) output, one engine each:

``"frequency"``
    ``var = integral |W H_c|^2 S_t(f) df`` on :func:`integration_grid`
    (log-spaced, refined near lightly damped poles, linearly spaced to resolve
    the delay ripples), piecewise power-law rule (:func:`integrate_psd`),
    analytic power-law tail. Any
    spectrum, any output of a :class:`~railride.vehicle.model.HalfVehicle` (the exact
    direct solve) or of a :class:`control.StateSpace`.
``"covariance"``
    Exact lagged-covariance method for a rational spectrum (shaping filter of
    :meth:`~railride.track.TrackSpectrum.shaping_filter`): one undelayed
    branch per wheel is stacked with the filter, its stationary covariance
    ``P`` solves a Lyapunov equation, and the delayed terms are
    ``H_i expm(A (tau_j - tau_i)) P H_j'``. Rigid-body modes (zero
    longitudinal weights) are removed on purpose as structurally
    uncontrollable/unobservable states of each branch; a marginal mode that
    stays means an unbounded variance and is an error that says so. The
    shaping filter makes every branch strictly proper, so a nonzero ``D`` of
    the plant (body accelerations from wheel displacement) is harmless.
``"pade"``
    Like ``"covariance"`` but the delays replaced by Pade approximants of
    ``pade_order`` -- an approximation: :func:`ride_metric` reports its
    relative error against the exact method.

Eq. (1) of the paper, ``4.42 rms^0.3`` (:func:`ride_index`), is Sperling's W_z only
for a Sperling-weighted translational acceleration and the *paper pitch
index* on the unweighted body pitch acceleration; the results name it so
(:func:`railride.comfort.naming.comfort_indices`).
"""

from __future__ import annotations
import math
from dataclasses import dataclass
import numpy as np
from .._defaults import default_frequency_grid
from .._errors import ArgumentTypeError, ParameterError, TrackError
from .._limits import MAX_SPEEDS, check_count
from .._results import plain
from ..comfort.indices import ride_index
from ..comfort.naming import comfort_indices, index_key
from ..track.spectra import load_track, speed_ms
from ._spectral import RIPPLE_TOL, integrate_psd, integration_grid, power_law_tail, psd_variance, resolved_spectrum, ripple_band
from ._plant import _Plant, _Responses, _TWO_PI, _check_modes, _is_control, _resolve_weighting
from .._lti import minimal_realization, series
from .._validate import complex_array, real_array

__all__ = ['RIDE_METHODS', 'TrackResponse', 'coherent_input', 'coherent_sum', 'integration_grid', 'shared_track_grid', 'integrate_psd', 'wheel_response', 'coherent_response', 'track_response_rms', 'ride_metric', 'RideMetric', 'output_psd', 'OutputPSD', 'speed_sweep', 'SpeedSweep']


RIDE_METHODS = ("frequency", "covariance", "pade")



# ========================================================= building blocks
def coherent_input(frequency_hz, delays) -> np.ndarray:
    """Coherent combination vector of the four wheels.

    Parameters
    ----------
    frequency_hz : array_like
        Frequencies. [Hz]
    delays : array_like
        Wheel delays ``tau_i`` (:func:`railride.track.wheel_delays`). [s]

    Returns
    -------
    numpy.ndarray
        ``exp(-j 2 pi f tau_i)``, complex, shape (n_wheels, n_f). The output
        per unit track displacement is ``sum_i H_i(f) e_i(f)``.
    """
    f = np.atleast_1d(real_array("frequency_hz", frequency_hz, ndim=(0, 1), finite=False, unit="Hz"))
    tau = np.atleast_1d(real_array("delays", delays, ndim=(0, 1), finite=False, unit="s"))
    return np.exp(-1j * _TWO_PI * tau[:, None] * f[None, :])



def coherent_sum(wheel_responses, frequency_hz, delays) -> np.ndarray:
    """The coherent sum over the wheels, ``sum_i H_i(f) exp(-j 2 pi f tau_i)``.

    The one implementation: :func:`coherent_response`, the random-response
    engines, :func:`~railride.analysis.frequency_response.transmissibility`,
    :func:`output_psd` and the batched grid engine call it.

    Parameters
    ----------
    wheel_responses : array_like
        ``H_i(j 2 pi f)``, shape (..., n_wheels, n_f), complex. [output unit / m]
    frequency_hz : array_like
        Frequencies, shape (n_f,). [Hz]
    delays : array_like
        Wheel delays ``tau_i``, shape (n_wheels,). [s]

    Returns
    -------
    numpy.ndarray
        Complex, shape (..., n_f). [output unit / m]

    Examples
    --------
    Two wheels half a period apart cancel:

    >>> bool(abs(coherent_sum([[1.0], [1.0]], [1.0], [0.0, 0.5])[0]) < 1e-15)
    True
    """
    H = complex_array("wheel_responses", wheel_responses)
    E = coherent_input(frequency_hz, delays)
    if H.ndim < 2 or H.shape[-2:] != E.shape:
        raise ParameterError(f"wheel_responses: expected shape (..., {E.shape[0]}, {E.shape[1]}) (wheels, "
                             f"frequencies), got {H.shape}")
    return np.sum(H * E, axis=-2)


def wheel_response(system, output, frequency_hz, params=None) -> np.ndarray:
    """Responses of one output to the four vertical wheel inputs.

    Parameters
    ----------
    system : HalfVehicle or control.StateSpace
        With inputs ``z_w1..z_w4`` [m].
    output : str
        Output name.
    frequency_hz : array_like
        Frequencies > 0. [Hz]
    params : VehicleParameters, optional
        Geometry for the wheel delays (default the model's, or Table 2 for
        a StateSpace).

    Returns
    -------
    numpy.ndarray
        ``H_i(j 2 pi f)``, complex, shape (4, n_f). [output unit / m]
    """
    return _Plant(system, output, params).response(frequency_hz)



def coherent_response(system, output, frequency_hz, speed_kmh, params=None) -> np.ndarray:
    """Response of one output per unit track displacement at speed V.

    ``H_c(f) = sum_i H_i(j 2 pi f) exp(-j 2 pi f tau_i)`` (:func:`coherent_sum`).

    Parameters
    ----------
    system, output, frequency_hz, params
        As in :func:`wheel_response` (frequencies [Hz]).
    speed_kmh : float
        Speed > 0. [km/h]

    Returns
    -------
    numpy.ndarray
        Complex, shape (n_f,). [output unit / m]
    """
    plant = _Plant(system, output, params)
    f = np.atleast_1d(real_array("frequency_hz", frequency_hz, unit="Hz"))
    tau = plant.wheel_delays(speed_kmh)
    return coherent_sum(plant.response(f), f, tau)



# ============================================================ the engines
@dataclass
class _Integral:
    variance: float
    tail_fraction: float



def _frequency_variance(plant, spec, speed_kmh, wt, points_per_decade=100, points_per_period=16,
                        f_max_hz=None, ripple_tol=RIPPLE_TOL) -> _Integral:
    speed_ms(speed_kmh)          # checks the speed
    band_lo, band_hi = spec.band_hz(speed_kmh)
    if band_lo == 0.0 and not plant.clearly_stable():
        A, Bu, Bud, C, Du, Dud = plant.branch()
        for i in range(len(plant.track_inputs)):
            Ar, _, _ = minimal_realization(A, np.column_stack([Bu[:, i], Bud[:, i]]), C)
            _check_modes(Ar, f"output {plant.output!r} at wheel {i + 1}")
    f, coh, env, lin_hi = _resolved_psd(plant, spec, speed_kmh, wt, points_per_decade, points_per_period,
                                        f_max_hz, ripple_tol)
    if not np.all(np.isfinite(np.where(f <= lin_hi, coh, env))):
        raise TrackError(f"output {plant.output!r}: non-finite PSD on the integration grid")
    tail, p = power_law_tail(f, env, band_hi)
    if math.isinf(tail):
        raise TrackError(f"output {plant.output!r}: unbounded variance - the output PSD decays "
                         f"only as f^-{float(p):.2f} at high frequency")
    var, tail = psd_variance(f, coh, env, lin_hi, band_lo, band_hi)
    return _Integral(var, tail / var if var > 0 else 0.0)



def _grid_poles(plant, wt):
    """Poles the integration grid resolves: the plant's and the weighting's. [1/s]"""
    poles = plant.poles()
    return np.concatenate([poles, wt.poles]) if wt is not None else poles



def _resolved_psd(plant, spec, speed_kmh, wt, points_per_decade=100, points_per_period=16,
                  f_max_hz=None, ripple_tol=RIPPLE_TOL, poles=None):
    """Grid, coherent and envelope PSDs and ripple band of one output (:func:`ripple_band`).

    ``poles``: the poles the grid resolves (default :func:`_grid_poles`).
    """
    if poles is None:
        poles = _grid_poles(plant, wt)
    tau = plant.wheel_delays(speed_kmh)

    def integrand(f):
        H = plant.response(f)
        S = spec.temporal_psd(f, speed_kmh)
        W2 = np.abs(wt.response(f)) ** 2 if wt is not None else 1.0
        coh = np.abs(coherent_sum(H, f, tau)) ** 2 * W2 * S
        env = np.sum(np.abs(H) ** 2, axis=0) * W2 * S
        return coh, env

    def grid(linear_max_hz):
        return integration_grid(spec, speed_kmh, plant.params, poles, f_max_hz, points_per_decade,
                                points_per_period if linear_max_hz is not None else 0,
                                linear_max_hz=linear_max_hz)

    return ripple_band(grid, integrand, ripple_tol)



def shared_track_grid(system, signals, spectrum, speed_kmh, params=None):
    """One integration grid for several signals of one system, and its ripple band.

    The grid :func:`track_response_rms` (``method="frequency"``) uses for the
    first signal's output, with the poles of the system and of every
    weighting, and the ripple resolved up to the largest ripple band
    (:func:`railride.analysis._spectral.ripple_band`) of the signals. For one
    signal it is the grid of :func:`track_response_rms`. The batched grid
    engine (:class:`railride.analysis.batched.grid.GridEvaluator`) evaluates
    every design on the grid of its base design.

    Parameters
    ----------
    system : LinearModel or control.StateSpace
        The system (as in :func:`track_response_rms`).
    signals : sequence of (str, str or None)
        (output, weighting name or None) pairs, at least one.
    spectrum : TrackSpectrum
        The resolved track spectrum (:func:`railride.track.load_track`).
    speed_kmh : float
        Speed, > 0. [km/h]
    params : VehicleParameters, optional
        Geometry for the wheel delays of the grid (default the system's).

    Returns
    -------
    frequency_hz : numpy.ndarray
        The grid. [Hz]
    linear_max_hz : float
        End of its ripple band (the coherent PSD is integrated up to it, the
        envelope above). [Hz]
    """
    spectrum = resolved_spectrum(spectrum)
    wts = {w: _resolve_weighting(w) for w in {w for _, w in signals}}
    plants = {o: _Plant(system, o) for o, _ in signals}
    poles = np.concatenate([_grid_poles(plants[signals[0][0]], None)]
                           + [wt.poles for wt in wts.values() if wt is not None])
    lin_hi = max(_resolved_psd(plants[o], spectrum, speed_kmh, wts[w], poles=poles)[3]
                 for o, w in signals)
    params = plants[signals[0][0]].params if params is None else params
    f = integration_grid(spectrum, speed_kmh, params, poles, linear_max_hz=lin_hi)
    return f, lin_hi



def _branch_system(plant, wt):
    """Undelayed branch matrices incl. weighting: inputs v = [u, u'] per wheel."""
    A, Bu, Bud, C, Du, Dud = plant.branch()
    branches = []
    for i in range(len(plant.track_inputs)):
        Bi = np.column_stack([Bu[:, i], Bud[:, i]])
        Di = np.array([[Du[i], Dud[i]]])
        sysi = (A, Bi, C, Di)
        if wt is not None:
            sysi = series(sysi, (wt.A, wt.B, wt.C, wt.D))
        branches.append(sysi)
    return branches



def _stacked(plant, spec, speed_kmh, wt):
    """Filter + four reduced undelayed branches: (A_xi, B_xi, [H_i])."""
    filt = spec.shaping_filter(speed_kmh)
    Af, Bf, Cv = (np.asarray(m, float) for m in (filt.A, filt.B, filt.C))   # Cv: [z; z']
    blocks = []
    for i, (Ai, Bi, Ci, Di) in enumerate(_branch_system(plant, wt)):
        Ar, Br, Cr = minimal_realization(Ai, Bi, Ci)
        _check_modes(Ar, f"output {plant.output!r} at wheel {i + 1}")
        blocks.append((Ar, Br @ Cv, Cr, Di @ Cv))
    nf = Af.shape[0]
    Ax, Bx, offsets = _driven_blocks(Af, Bf, [(Ar, BC) for Ar, BC, _, _ in blocks])
    H = []
    for (Ar, _, Cr, DC), k in zip(blocks, offsets):
        h = np.zeros(Ax.shape[0])
        h[:nf] = DC[0]
        h[k:k + Ar.shape[0]] = Cr[0]
        H.append(h)
    return Ax, Bx, H



def _driven_blocks(A0, B0, blocks):
    """``[[A0, 0], [G_i, A_i]]``: blocks ``(A_i, G_i)`` driven by the first states.

    Returns the state matrix, the input matrix ``[B0; 0]`` and the first state
    index of each block.
    """
    n0 = A0.shape[0]
    sizes = [Ai.shape[0] for Ai, _ in blocks]
    N = n0 + sum(sizes)
    A = np.zeros((N, N))
    A[:n0, :n0] = A0
    B = np.zeros((N, B0.shape[1]))
    B[:n0] = B0
    offsets = []
    k = n0
    for (Ai, Gi), m in zip(blocks, sizes):
        A[k:k + m, k:k + m] = Ai
        A[k:k + m, :n0] = Gi
        offsets.append(k)
        k += m
    return A, B, offsets



def _require_rational(spec, method):
    if not spec.is_rational:
        raise TrackError(f"method {method!r}: track {spec.name!r} is not a rational spectrum bounded at "
                         f"zero wavenumber without band limits; expected e.g. erri-low, or "
                         f"track.regularised(), or method='frequency'")



def _covariance_variance(plant, spec, speed_kmh, wt) -> float:
    """Exact lagged-covariance variance (Lyapunov + matrix exponentials)."""
    import scipy.linalg as sla

    _require_rational(spec, "covariance")
    Ax, Bx, H = _stacked(plant, spec, speed_kmh, wt)
    P = sla.solve_continuous_lyapunov(Ax, -Bx @ Bx.T)
    tau = plant.wheel_delays(speed_kmh)
    var = sum(float(h @ P @ h) for h in H)
    nw = len(plant.track_inputs)
    for i in range(nw):
        for j in range(i + 1, nw):
            d = tau[j] - tau[i]            # >= 0: wheel j is behind wheel i
            var += 2.0 * float(H[i] @ (sla.expm(Ax * d) @ (P @ H[j])))
    return max(var, 0.0)



def _pade_variance(plant, spec, speed_kmh, wt, order) -> float:
    """Variance with the delays replaced by Pade approximants (approximate)."""
    _require_rational(spec, "pade")
    if not (isinstance(order, (int, np.integer)) and not isinstance(order, bool) and 1 <= order <= 14):
        raise ParameterError(f"pade_order: expected an integer 1..14 (higher orders are numerically "
                             f"unreliable), got {order!r}")
    Ax, Bx, H = _stacked(plant, spec, speed_kmh, wt)
    tau = plant.wheel_delays(speed_kmh)
    import scipy.linalg as sla
    import scipy.signal as ss

    N = Ax.shape[0]
    mats = [(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1)))]
    import control

    num, den = control.pade(1.0, int(order))       # in normalised time s' = s tau
    Ap, Bp, Cp, Dp = ss.tf2ss(num, den)
    _, (sc, _) = sla.matrix_balance(Ap, permute=False, separate=True)   # companion form is badly scaled
    Ap, Bp, Cp = Ap * (1.0 / sc)[:, None] * sc[None, :], Bp / sc[:, None], Cp * sc[None, :]
    for t in tau[1:]:
        mats.append((Ap / t, Bp / t, Cp, Dp))
    A, B, offsets = _driven_blocks(Ax, Bx, [(Ap, Bp @ h[None, :]) for h, (Ap, Bp, _, _) in zip(H, mats)])
    Cout = np.zeros(A.shape[0])
    for h, (Ap, _, Cp, Dp), k in zip(H, mats, offsets):
        Cout[:N] += Dp[0, 0] * h
        Cout[k:k + Ap.shape[0]] = Cp[0]
    P = sla.solve_continuous_lyapunov(A, -B @ B.T)
    return max(float(Cout @ P @ Cout), 0.0)



def _variance(plant, spec, speed_kmh, wt, method, pade_order=6, **grid):
    if not isinstance(method, str):
        raise ArgumentTypeError(f"method: expected one of {', '.join(RIDE_METHODS)} (a string), got "
                                f"{type(method).__name__} {method!r:.60}")
    if method == "frequency":
        return _frequency_variance(plant, spec, speed_kmh, wt, **grid)
    if method == "covariance":
        return _Integral(_covariance_variance(plant, spec, speed_kmh, wt), 0.0)
    if method == "pade":
        return _Integral(_pade_variance(plant, spec, speed_kmh, wt, pade_order), 0.0)
    raise ParameterError(f"method: expected one of {', '.join(RIDE_METHODS)}, got {method!r}")



# =============================================================== public API
def track_response_rms(system, output, track, speed_kmh, params=None, weighting=None,
                       method: str = "frequency", pade_order: int = 6, **grid) -> float:
    """RMS of a (weighted) output under the stationary random track.

    The four wheels see one profile, delayed by ``tau_i``, combined
    coherently (see the module docstring for the three methods).

    Parameters
    ----------
    system : HalfVehicle or control.StateSpace
        A model, or any continuous-time system whose inputs include
        ``z_w1..z_w4`` [m] (other inputs are held at zero), e.g. a closed
        loop with an active suspension.
    output : str
        Output name (e.g. ``"theta_c_ddot"``, ``"z_front_ddot"``).
    track : TrackSpectrum or str
        Spectrum or its name (``erri-low`` ...) or a CSV table path.
    speed_kmh : float
        Speed > 0. [km/h]
    params : VehicleParameters, optional
        Geometry for the wheel delays; default the model's, or Table 2 for a
        StateSpace.
    weighting : str, control.TransferFunction or control.StateSpace, optional
        Frequency weighting applied to the output (e.g. ``"We"``).
    method : {"frequency", "covariance", "pade"}
        See the module docstring. ``"covariance"`` and ``"pade"`` need a
        rational spectrum bounded at zero wavenumber (ERRI).
    pade_order : int
        Order 1..14 of the Pade approximants (``method="pade"``).
    **grid
        ``points_per_decade``, ``points_per_period``, ``f_max_hz`` of
        :func:`integration_grid` (``method="frequency"``).

    Returns
    -------
    float
        RMS in the output's unit (e.g. [rad/s^2]).

    Raises
    ------
    TrackError
        Non-positive speed, unknown or unusable track, unbounded variance.
    ModelError
        Unknown output, missing inputs, unstable system.
    """
    spec = load_track(track)
    speed_ms(speed_kmh)
    plant = _Plant(system, output, params)
    wt = _resolve_weighting(weighting)
    return math.sqrt(_variance(plant, spec, speed_kmh, wt, method, pade_order, **grid).variance)



class TrackResponse:
    """:func:`track_response_rms` of many outputs of one system, sharing its work.

    For a StateSpace (e.g. a closed loop) the outputs share one
    eigendecomposition and the resolvents of their grids; the spectrum and
    the weightings are resolved once. ``self(output, weighting, method)``
    equals ``track_response_rms(system, output, track, speed_kmh,
    params=params, weighting=weighting, method=method)``.

    Parameters
    ----------
    system : HalfVehicle or control.StateSpace
        The system (a StateSpace with the track inputs ``z_w1..z_w4``).
    track : str or TrackSpectrum
        Track spectrum.
    speed_kmh : float
        Speed, > 0. [km/h]
    params : VehicleParameters, optional
        Geometry for the wheel delays (StateSpace systems).
    """

    def __init__(self, system, track, speed_kmh, params=None):
        self.spec = load_track(track)
        speed_ms(speed_kmh)
        self.system, self.speed_kmh, self.params = system, speed_kmh, params
        self.shared = _Responses(system) if _is_control(system, "StateSpace") else None
        self._weightings = {}

    def __call__(self, output, weighting=None, method: str = "frequency") -> float:
        """RMS of one output.

        Parameters
        ----------
        output : str
            Output name.
        weighting : str, control.TransferFunction or control.StateSpace, optional
            Frequency weighting of the output.
        method : {"frequency", "covariance", "pade"}
            As in :func:`track_response_rms`.

        Returns
        -------
        float
            RMS in the output's (weighted) unit.
        """
        key = weighting if weighting is None or isinstance(weighting, str) else id(weighting)
        if key not in self._weightings:
            self._weightings[key] = _resolve_weighting(weighting)
        plant = _Plant(self.system, output, self.params, shared=self.shared)
        return math.sqrt(_variance(plant, self.spec, self.speed_kmh, self._weightings[key], method).variance)



@dataclass(frozen=True)
class RideMetric:
    """RMS of one output at one speed on one track, and the comfort index that applies.

    Which index applies is decided by :func:`railride.comfort.naming.comfort_indices`
    (see :attr:`indices`): Sperling's W_z for a Sperling-weighted
    translational acceleration, the paper pitch index for the unweighted
    body pitch acceleration, the ISO 2631-1 comfort band for a Wb/Wk/Wd
    weighted acceleration, none otherwise.

    Attributes
    ----------
    rms : float
        RMS of the (weighted) output. [unit]
    ride_index : float
        Eq. (1) of the paper evaluated on the RMS, ``4.42 rms^0.3``, whatever
        the signal; it is a comfort index only where :attr:`indices` says
        so (``sperling_wz`` or ``paper_pitch_index``). [-]
    method, track, output : str
    speed_kmh : float
        [km/h]
    weighting : str or None
    unit : str
        Unit of ``rms``.
    pade_relative_error : float or None
        For ``method="pade"``: ``rms_pade / rms_exact - 1``. [-]
    tail_fraction : float
        Share of the variance from the extrapolated high-frequency tail
        (``method="frequency"``). [-]
    """

    rms: float
    ride_index: float
    method: str
    track: str
    speed_kmh: float
    output: str
    weighting: str | None
    unit: str = ""
    pade_relative_error: float | None = None
    tail_fraction: float = 0.0

    @property
    def indices(self) -> dict:
        """The comfort indices that apply, by name (:func:`~railride.comfort.naming.comfort_indices`).

        Zero or more of ``sperling_wz`` [-], ``paper_pitch_index`` [-] and
        ``iso2631_comfort`` (a band name).
        """
        return comfort_indices(self.rms, self.output, self.weighting, self.unit)

    def to_dict(self) -> dict:
        """JSON-ready dict with the keys of ``railride ride --json``.

        ``rms`` and the index keys of :attr:`indices`.
        """
        d = {"rms": self.rms, **self.indices}
        d.update({"method": self.method, "track": self.track, "speed_kmh": self.speed_kmh,
                  "output": self.output, "weighting": self.weighting, "unit": self.unit})
        if self.pade_relative_error is not None:
            d["pade_relative_error"] = self.pade_relative_error
        return plain(d)

    def __str__(self) -> str:
        from ..comfort.naming import index_label

        w = f" ({self.weighting}-weighted)" if self.weighting else ""
        ix = "".join(f", {index_label(k)} {v:.4f}" if isinstance(v, float) else f", {index_label(k)}: {v}"
                     for k, v in self.indices.items())
        return (f"RMS {self.output}{w} on {self.track} at {self.speed_kmh:g} km/h ({self.method}): "
                f"{self.rms:.6g} {self.unit}{ix}")

    def plot(self, ax=None):
        """The RMS as a bar labelled with the index (:func:`~railride.plotting.response_plots.plot_ride_metrics`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; default a new figure.

        Returns
        -------
        list of matplotlib.patches.Rectangle
        """
        from ..plotting.response_plots import plot_ride_metrics

        return plot_ride_metrics([self], ax=ax)



def ride_metric(system, output, track, speed_kmh, params=None, weighting=None,
                method: str = "frequency", pade_order: int = 6, **grid) -> RideMetric:
    """RMS and comfort indices (Eq. 1 where it applies) of an output on a track.

    For ``method="pade"`` the exact (covariance) result is computed too and
    the relative error of the approximation reported in
    ``pade_relative_error``.

    Parameters
    ----------
    system, output, track, speed_kmh, params, weighting, method, pade_order
        As in :func:`track_response_rms` (speed [km/h]).
    **grid
        The grid options of :func:`track_response_rms`.

    Returns
    -------
    RideMetric
    """
    spec = load_track(track)
    speed_ms(speed_kmh)
    plant = _Plant(system, output, params)
    wt = _resolve_weighting(weighting)
    res = _variance(plant, spec, speed_kmh, wt, method, pade_order, **grid)
    rms = math.sqrt(res.variance)
    err = _pade_error(plant, spec, speed_kmh, wt, rms) if method == "pade" else None
    unit = _weighted_unit(plant.unit, wt)
    return RideMetric(rms, ride_index(rms), method, spec.name, float(speed_kmh), output,
                      wt.label if wt is not None else None, unit, err, res.tail_fraction)



def _pade_error(plant, spec, speed_kmh, wt, rms) -> float:
    """Relative error of a Pade RMS ``rms`` against the exact (covariance) RMS at one speed. [-]"""
    exact = math.sqrt(_covariance_variance(plant, spec, speed_kmh, wt))
    return rms / exact - 1.0 if exact > 0 else 0.0


def _weighted_unit(unit, wt):
    return unit if wt is None or not unit else f"{unit} ({wt.label}-weighted)"



# -------------------------------------------------------------------- PSDs
@dataclass(frozen=True)
class OutputPSD:
    """One-sided PSD of an output under the random track at one speed.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        [Hz]
    psd : numpy.ndarray
        One-sided PSD of the weighted output (the unweighted one if no
        weighting). [unit^2/Hz]
    psd_unweighted : numpy.ndarray
        [unit^2/Hz]
    rms : float
        RMS of the (weighted) output, from :func:`track_response_rms` on its
        own integration grid (not from the plotting grid). [unit]
    output, track, unit : str
    speed_kmh : float
    weighting : str or None
    label : str
        Legend label.
    """

    frequency_hz: np.ndarray
    psd: np.ndarray
    psd_unweighted: np.ndarray
    rms: float
    output: str
    track: str
    speed_kmh: float
    weighting: str | None
    unit: str = ""
    label: str = ""

    def plot(self, ax=None, weighted=True, unweighted=True):
        """Plot the PSD(s) on log-log axes; returns the lines.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (default: a new figure).
        weighted, unweighted : bool
            Draw the weighted and/or the unweighted PSD.
        """
        from ..plotting.response_plots import plot_psd

        return plot_psd([self], ax=ax, weighted=weighted, unweighted=unweighted)

    @property
    def peaks(self) -> list:
        """Peaks of the PSD: interior local maxima, largest first (:func:`railride.analysis.peaks.resonance_peaks`).

        Returns
        -------
        list of Peak
            ``frequency_hz`` [Hz] and ``magnitude`` [(unit)^2/Hz]; empty on a
            grid of fewer than three frequencies or without an interior maximum.
        """
        from .peaks import resonance_peaks

        if np.size(self.frequency_hz) < 3:
            return []
        return resonance_peaks(self.frequency_hz, self.psd)

    @property
    def indices(self) -> dict:
        """The comfort indices that apply to :attr:`rms`, under their honest names (:func:`comfort_indices`)."""
        return comfort_indices(self.rms, self.output, self.weighting, self.unit)

    def to_dict(self) -> dict:
        return plain({"frequency_hz": self.frequency_hz, "psd": self.psd,
                      "psd_unweighted": self.psd_unweighted, "rms": self.rms, "output": self.output,
                      "track": self.track, "speed_kmh": self.speed_kmh, "weighting": self.weighting,
                      "unit": self.unit, "label": self.label})

    def __str__(self) -> str:
        f = np.asarray(self.frequency_hz)
        w = f" ({self.weighting}-weighted)" if self.weighting else ""
        lab = f" [{self.label}]" if self.label else ""
        return (f"PSD of {self.output}{w} on {self.track} at {self.speed_kmh:g} km/h{lab}: {f.size} frequencies "
                f"{f.min():g}-{f.max():g} Hz [({self.unit})^2/Hz], rms {self.rms:.6g} {self.unit}")



def output_psd(system, output, track, speed_kmh, frequency_hz=None, params=None, weighting=None,
               label: str = "") -> OutputPSD:
    """One-sided PSD of an output (weighted and unweighted) on a random track.

    ``S_y(f) = |W(f)|^2 |sum_i H_i(f) e^{-j 2 pi f tau_i}|^2 S_t(f)``.

    Parameters
    ----------
    system, output, track, speed_kmh, params, weighting
        As in :func:`track_response_rms`.
    frequency_hz : array_like, optional
        Frequencies > 0 (default 2000 log-spaced points, 0.05-50 Hz). [Hz]
    label : str
        Legend label.

    Returns
    -------
    OutputPSD
    """
    spec = load_track(track)
    plant = _Plant(system, output, params)
    wt = _resolve_weighting(weighting)
    f = default_frequency_grid() if frequency_hz is None else np.atleast_1d(np.asarray(frequency_hz, float))
    if not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise ParameterError("frequency_hz: expected finite frequencies > 0 Hz")
    Hc = coherent_sum(plant.response(f), f, plant.wheel_delays(speed_kmh))
    S = spec.temporal_psd(f, speed_kmh)
    unweighted = np.abs(Hc) ** 2 * S
    psd = unweighted * np.abs(wt.response(f)) ** 2 if wt is not None else unweighted
    rms = math.sqrt(_frequency_variance(plant, spec, speed_kmh, wt).variance)
    return OutputPSD(f, psd, unweighted, rms, output, spec.name, float(speed_kmh),
                     wt.label if wt is not None else None, plant.unit, label)



# ------------------------------------------------------------ speed sweep
@dataclass(frozen=True)
class SpeedSweep:
    """RMS against speed, and Eq. (1) on it.

    Attributes
    ----------
    speed_kmh, rms, ride_index : numpy.ndarray
        [km/h], [unit], [-]; ``ride_index`` is Eq. (1) on each RMS, a
        comfort index only where :attr:`index_key` names one.
    output, track, method, unit : str
    weighting : str or None
    label : str
    pade_relative_error : numpy.ndarray or None
        For ``method="pade"``: at each speed, the RMS over the exact
        (covariance) RMS minus 1, as :attr:`RideMetric.pade_relative_error`;
        else None. [-]
    """

    speed_kmh: np.ndarray
    rms: np.ndarray
    ride_index: np.ndarray
    output: str
    track: str
    method: str                 # the variance engine, one of RIDE_METHODS
    weighting: str | None
    unit: str = ""
    label: str = ""
    pade_relative_error: np.ndarray | None = None

    def plot(self, ax=None, quantity: str = "rms"):
        """Plot ``rms`` or ``ride_index`` against speed; returns the line.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (default: a new figure).
        quantity : {"rms", "ride_index"}
            What to plot.
        """
        from ..plotting.response_plots import plot_speed_sweep

        return plot_speed_sweep([self], ax=ax, quantity=quantity)[0]

    @property
    def index_key(self) -> str | None:
        """Name of the Eq. (1) index that applies: ``"sperling_wz"``, ``"paper_pitch_index"`` or None."""
        return index_key(self.output, self.weighting, self.unit)

    def to_dict(self) -> dict:
        """JSON-ready dict with the keys of ``railride ride --speeds --json``.

        ``ride_index`` (Eq. (1) on each RMS) appears under the name of the
        index that applies (``sperling_wz`` or ``paper_pitch_index``); for
        other signals it does not appear.
        For a Wb/Wk/Wd weighted acceleration ``iso2631_comfort`` lists the
        ISO 2631-1 band at each speed.
        """
        d = {"speed_kmh": self.speed_kmh, "rms": self.rms}
        key = self.index_key
        if key is not None:
            d[key] = self.ride_index
        elif "iso2631_comfort" in comfort_indices(1.0, self.output, self.weighting, self.unit):
            d["iso2631_comfort"] = [comfort_indices(float(r), self.output, self.weighting, self.unit)
                                    ["iso2631_comfort"] for r in np.asarray(self.rms)]
        if self.pade_relative_error is not None:
            d["pade_relative_error"] = self.pade_relative_error
        d.update({"output": self.output, "track": self.track, "method": self.method,
                  "weighting": self.weighting, "unit": self.unit})
        return plain(d)

    def __str__(self) -> str:
        v, r = np.asarray(self.speed_kmh, float), np.asarray(self.rms, float)
        w = f" ({self.weighting}-weighted)" if self.weighting else ""
        worst = int(np.nanargmax(r)) if np.any(np.isfinite(r)) else 0
        return (f"RMS {self.output}{w} on {self.track} over {v.size} speeds {v.min():g}-{v.max():g} km/h "
                f"({self.method}): {np.nanmin(r):.6g}..{np.nanmax(r):.6g} {self.unit}, "
                f"largest at {v[worst]:g} km/h")



def speed_sweep(system, output, track, speeds_kmh, params=None, weighting=None,
                method: str = "frequency", label: str = "", progress=None, **kw) -> SpeedSweep:
    """:func:`ride_metric` at each of several speeds.

    For ``method="pade"`` the exact (covariance) result is computed at each
    speed too, and the relative error of the approximation reported in
    ``pade_relative_error``, as :func:`ride_metric` does.

    Parameters
    ----------
    system, output, track, params, weighting, method
        As in :func:`track_response_rms`.
    speeds_kmh : array_like
        Speeds > 0. [km/h]
    label : str
        Legend label.
    progress : callable, optional
        Called once per speed (e.g. a CLI progress bar).
    **kw
        ``pade_order`` and the grid options of :func:`track_response_rms`.

    Returns
    -------
    SpeedSweep
    """
    speeds = np.atleast_1d(real_array("speeds_kmh", speeds_kmh, ndim=(0, 1), error=TrackError, finite=False,
                                      nonempty=False, unit="km/h"))
    if speeds.size == 0:
        raise TrackError("speeds_kmh: expected at least one speed")
    check_count("speeds_kmh", speeds.size, MAX_SPEEDS, "speeds")
    for s in speeds:
        speed_ms(s)
    spec = load_track(track)
    plant = _Plant(system, output, params)
    wt = _resolve_weighting(weighting)
    rms, err = [], []
    for s in speeds:
        rms.append(math.sqrt(_variance(plant, spec, s, wt, method, **kw).variance))
        if method == "pade":
            err.append(_pade_error(plant, spec, s, wt, rms[-1]))
        if progress is not None:
            progress()
    rms = np.array(rms)
    return SpeedSweep(speeds, rms, ride_index(rms), output, spec.name, method,
                      wt.label if wt is not None else None, _weighted_unit(plant.unit, wt), label,
                      np.array(err) if method == "pade" else None)
