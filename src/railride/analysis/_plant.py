"""A model's system with an optional weighting filter in series, reduced to its
minimal part, as the random-response and frequency-response functions use it.
"""

from __future__ import annotations
import math
from dataclasses import dataclass
import sys

import numpy as np
from .._errors import ModelError, ParameterError, TrackError, WeightingError
from .._lti import MARGINAL_RTOL, marginal_modes, modal_form, tf_realization
from .._validate import real_array
from ..track.spectra import speed_ms
from ..vehicle.linear_model import LinearModel
from ..vehicle.model import HalfVehicle
from ..vehicle.parameters import VehicleParameters

__all__ = []


_TWO_PI = 2.0 * math.pi

_CHUNK = 4096            # frequencies per batched solve

#: Modal evaluation: ``1 / (s - lambda)`` of this many recent grids is kept.
_PHI_CACHE = 8



def _is_control(obj, kind: str) -> bool:
    """True if ``obj`` is a python-control ``kind`` (``"StateSpace"``, ``"TransferFunction"``).

    Without importing python-control: an object of its classes exists only
    once it is imported (a sweep's worker needs no python-control)."""
    control = sys.modules.get("control")
    return control is not None and isinstance(obj, getattr(control, kind))


# ================================================================ weightings
@dataclass(frozen=True)
class _Weighting:
    label: str | None
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    response: object        # f_hz -> complex array

    @property
    def poles(self):
        return np.linalg.eigvals(self.A) if self.A.size else np.zeros(0)



def _resolve_weighting(weighting) -> _Weighting | None:
    if weighting is None:
        return None
    if isinstance(weighting, str):
        from ..comfort.filters import weighting_matrices, weighting_parameters, weighting_response

        weighting_parameters(weighting)               # validates the name (WeightingError), no python-control
        return _Weighting(weighting, *weighting_matrices(weighting),
                          response=lambda f, n=weighting: weighting_response(n, f))
    if _is_control(weighting, "TransferFunction"):
        if weighting.ninputs != 1 or weighting.noutputs != 1:
            raise WeightingError("weighting: expected a SISO transfer function")
        if weighting.isdtime(strict=True):
            raise WeightingError("weighting: expected a continuous-time transfer function")
        num, den = weighting.num[0][0], weighting.den[0][0]
        A, B, C, D = tf_realization(num, den, "weighting 'custom'", WeightingError)
        return _Weighting(weighting.name or "custom", A, B, C, D,
                          response=lambda f: np.polyval(num, 1j * _TWO_PI * np.asarray(f, float))
                          / np.polyval(den, 1j * _TWO_PI * np.asarray(f, float)))
    if _is_control(weighting, "StateSpace"):
        if weighting.ninputs != 1 or weighting.noutputs != 1 or weighting.isdtime(strict=True):
            raise WeightingError("weighting: expected a SISO continuous-time system")
        A, B, C, D = (np.asarray(m, float) for m in (weighting.A, weighting.B, weighting.C, weighting.D))
        return _Weighting(weighting.name or "custom", A, B, C, D,
                          response=lambda f: _ss_response(A, B, C, D, f)[0, 0])
    raise WeightingError(f"weighting: expected a name, a TransferFunction or a StateSpace, "
                         f"got {type(weighting).__name__}")



def _ss_response(A, B, C, D, frequency_hz) -> np.ndarray:
    """C (j w I - A)^-1 B + D, shape (n_out, n_in, n_f), batched solve."""
    f = np.atleast_1d(np.asarray(frequency_hz, float))
    n = A.shape[0]
    out = np.empty((C.shape[0], B.shape[1], f.size), complex)
    if n == 0:
        out[:] = D[:, :, None]
        return out
    eye = np.eye(n)
    for k in range(0, f.size, _CHUNK):
        jw = 1j * _TWO_PI * f[k:k + _CHUNK]
        X = np.linalg.solve(jw[:, None, None] * eye - A, np.broadcast_to(B, (jw.size,) + B.shape))
        out[:, :, k:k + _CHUNK] = np.moveaxis(C @ X, 0, -1) + D[:, :, None]
    return out



# ================================================================== plants
class _Responses:
    """Frequency responses of every output of one StateSpace, shared by the outputs.

    One eigendecomposition ``A = V Lambda V^-1``; then ``H(s) = C V (s -
    Lambda)^-1 V^-1 B + D`` at ``O(n)`` per output, input and frequency,
    with ``(s - Lambda)^-1`` kept for the last :data:`_PHI_CACHE` grids (the
    outputs of a closed loop mostly share their grids). The modal form and
    its conditioning rule are :func:`railride._lti.modal_form`'s; where it
    is not usable, the direct solve of :func:`_ss_response` instead.
    """

    def __init__(self, system):
        self.A, self.B, self.C, self.D = (np.asarray(m, float) for m in
                                          (system.A, system.B, system.C, system.D))
        n = self.A.shape[0]
        self.poles = np.linalg.eigvals(self.A) if n else np.zeros(0, complex)
        self._modal = None
        self._phi = {}

    def _setup(self):
        if self._modal is not None:
            return self._modal
        self._modal = False
        if self.A.shape[0]:
            lam, CV, VB, usable = modal_form(self.A, self.B, self.C)
            if usable:
                self._modal = (lam, CV, VB)
        return self._modal

    def _resolvent(self, lam, f):
        key = (f.size, f[0], f[-1], hash(f.tobytes())) if f.size else (0,)
        phi = self._phi.get(key)
        if phi is None:
            phi = 1.0 / (1j * _TWO_PI * f[None, :] - lam[:, None])             # (n, n_f)
            if len(self._phi) >= _PHI_CACHE:
                self._phi.pop(next(iter(self._phi)))
            self._phi[key] = phi
        return phi

    def response(self, rows, cols, frequency_hz) -> np.ndarray:
        """``H`` from inputs ``cols`` to outputs ``rows``, shape (n_rows, n_cols, n_f)."""
        f = np.atleast_1d(np.asarray(frequency_hz, float))
        modal = self._setup()
        D = self.D[np.ix_(rows, cols)]
        if not modal:
            return _ss_response(self.A, self.B[:, cols], self.C[rows], D, f)
        lam, CV, VB = modal
        R = CV[rows][:, None, :] * VB[:, cols].T[None, :, :]                    # (n_rows, n_cols, n)
        phi = self._resolvent(lam, f)
        # einsum, not matmul: a complex matmul with few rows goes to a multithreaded BLAS that is
        # up to 80x slower on a loaded machine (measured: 12 ms against 0.15 ms for 4 x 18 x 3069)
        with np.errstate(over="ignore", invalid="ignore"):
            H = np.einsum("ik,kf->if", R.reshape(-1, lam.size), phi).reshape(len(rows), len(cols), f.size)
        return H + D[:, :, None]



class _Plant:
    """A linear model or a StateSpace with the model's track inputs, for one output.

    ``system``: a :class:`~railride.vehicle.linear_model.LinearModel`, or a
    StateSpace whose inputs include the track inputs of the half-vehicle of
    ``params`` (its wheel geometry) and, optionally, all their derivatives
    ``<input>_dot`` (a closed loop on a plant with a wheel-velocity
    feedthrough: ``x' = A x + B u + B_d u'``, ``y = C x + D u + D_d u'``,
    each velocity driven as the derivative of its wheel's displacement).
    ``shared``: a :class:`_Responses` of the same StateSpace, to share one
    eigendecomposition and the grids' resolvents between its outputs.
    """

    def __init__(self, system, output, params=None, shared=None):
        if _is_control(system, "StateSpace"):
            self.kind = "statespace"
            if system.isdtime(strict=True):
                raise ModelError("system: expected a continuous-time StateSpace")
            labels = list(system.output_labels)
            if not isinstance(output, str) or output not in labels:
                raise ModelError(f"output {output!r}: not an output of the system; expected one of "
                                 f"{', '.join(labels)}")
            ins = list(system.input_labels)
            self.params = VehicleParameters() if params is None else params
            if not isinstance(self.params, VehicleParameters):
                raise ParameterError(f"params: expected a VehicleParameters, got {type(self.params).__name__}")
            self._geometry = HalfVehicle(self.params)
            self.track_inputs = self._geometry.track_inputs
            missing = [u for u in self.track_inputs if u not in ins]
            if missing:
                raise ModelError(f"system inputs: expected {', '.join(self.track_inputs)} among "
                                 f"{', '.join(ins)}; missing {', '.join(missing)}")
            self._iout = labels.index(output)
            self._iin = [ins.index(u) for u in self.track_inputs]
            rates = [f"{u}_dot" for u in self.track_inputs]
            present = [u for u in rates if u in ins]
            if present and len(present) != len(rates):
                raise ModelError(f"system inputs: expected all of {', '.join(rates)} or none, got "
                                 f"{', '.join(present)}")
            self._irate = [ins.index(u) for u in present]
            self.unit = ""
        elif isinstance(system, LinearModel):
            self.kind = "model"
            self.unit = system.output_unit(output)   # ModelError naming the output if unknown
            self.params = system.params if params is None else params
            if not isinstance(self.params, VehicleParameters):
                raise ParameterError(f"params: expected a VehicleParameters, got {type(self.params).__name__}")
            self._geometry = system
            self.track_inputs = system.track_inputs
        else:
            raise ModelError(f"system: expected a HalfVehicle (a LinearModel) or a control.StateSpace, "
                             f"got {type(system).__name__}")
        self.system, self.output = system, output
        self._shared = shared if self.kind == "statespace" else None
        self._poles = None

    def wheel_delays(self, speed_kmh) -> np.ndarray:
        """Delays of the track inputs behind the leading wheel at ``speed_kmh``, shape (n_track,). [s]"""
        return self._geometry.wheel_offsets() / speed_ms(speed_kmh)

    def response(self, frequency_hz, inputs=None) -> np.ndarray:
        """Complex response to the given inputs (default the track inputs), shape (n_in, n_f)."""
        if inputs is None:
            inputs = self.track_inputs
        f = np.atleast_1d(real_array("frequency_hz", frequency_hz, unit="Hz"))
        if self.kind == "model":
            parts = [self.system.frequency_response(f[k:k + _CHUNK], inputs=list(inputs),
                                                    outputs=[self.output]).response[0]
                     for k in range(0, f.size, _CHUNK)]
            return np.concatenate(parts, axis=-1)
        s = self.system
        ins = list(s.input_labels)
        for u in inputs:
            if u not in ins:
                raise ModelError(f"input {u!r}: not an input of the system; expected one of {', '.join(ins)}")
        idx = [ins.index(u) for u in inputs]
        if self._shared is None:
            self._shared = _Responses(s)
        H = self._shared.response([self._iout], idx, f)[0]
        if self._irate:            # a track input drives its derivative input too: + j w H_dot
            rated = [(k, ins.index(f"{u}_dot")) for k, u in enumerate(inputs) if u in self.track_inputs]
            if rated:
                rows, cols = zip(*rated)
                H[list(rows)] += 1j * _TWO_PI * f * self._shared.response([self._iout], list(cols), f)[0]
        return H

    def branch(self):
        """(A, Bu, Bud, C, Du, Dud): y = C x + Du u + Dud u', x' = A x + Bu u + Bud u'."""
        if self.kind == "model":
            A, B, C, D = (np.asarray(m, float) for m in self.system.state_matrices(
                inputs=list(self.track_inputs), outputs=[self.output], input_form="velocity")[:4])
            n = A.shape[0] - len(self.track_inputs)
            return A[:n, :n], A[:n, n:], B[:n], C[:, :n], C[0, n:], D[0]
        s = self.system
        A, B, C, D = (np.asarray(m, float) for m in (s.A, s.B, s.C, s.D))
        Bu = B[:, self._iin]
        if self._irate:
            return A, Bu, B[:, self._irate], C[[self._iout]], D[self._iout, self._iin], D[self._iout, self._irate]
        return A, Bu, np.zeros_like(Bu), C[[self._iout]], D[self._iout, self._iin], np.zeros(len(self._iin))

    def poles(self) -> np.ndarray:
        if self._poles is None:
            if self.kind == "model":
                A = self.branch()[0]
                self._poles = np.linalg.eigvals(A)
            else:
                if self._shared is None:
                    self._shared = _Responses(self.system)
                A = self._shared.A
                self._poles = self._shared.poles
            self._scale = float(max(1.0, np.abs(self._poles).max(initial=0.0)))   # marginal_modes' scale
        return self._poles

    def clearly_stable(self) -> bool:
        """Every pole well inside the stable half-plane (1000 x the classifier's tolerance).

        Then every reduced realization (whose poles are a subset, and whose
        :func:`~railride._lti.system_scale` is not much smaller) passes
        :func:`_check_modes`, and that check can be skipped."""
        lam = self.poles()
        return bool(np.all(lam.real < -1e3 * MARGINAL_RTOL * self._scale))



# ======================================================== structural tools
def _check_modes(A, what):
    """Raise if a (reduced) system matrix has marginal or unstable modes."""
    if A.size == 0:
        return
    lam = np.linalg.eigvals(A)
    marginal, unstable = marginal_modes(lam)
    bad = lam[marginal]
    if bad.size:
        l = bad[np.argmax(bad.real)]
        if unstable[marginal][np.argmax(bad.real)]:
            raise ModelError(f"{what}: unstable mode (eigenvalue {l:.4g} 1/s) excited by the track and "
                             f"seen in the output; no stationary response")
        raise TrackError(f"{what}: unbounded variance - a marginal mode (eigenvalue {l:.3g} 1/s, e.g. "
                         f"a rigid-body mode at zero longitudinal weights) is excited by the track and "
                         f"seen in the output, and the spectrum extends to zero wavenumber; expected a "
                         f"bounded output (use a track with a long-wavelength cut-off, or another output)")
