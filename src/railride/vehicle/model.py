"""The 9-DOF half-vehicle: mass, damping and stiffness matrices and systems.

Equations of motion (SI units)::

    M q_ddot + C q_dot + K q = K_u u + C_u u_dot

with ``q`` the nine DOFs of :data:`~railride.vehicle.suspension.DOFS` (then the car
body's bending modes ``bending_1..N`` when the vehicle has a
:class:`~railride.vehicle.car_body.CarBody`) and ``u`` the eight wheel
inputs of :data:`~railride.vehicle.suspension.WHEEL_INPUTS`.

Formulation ``"lagrange"`` (default) assembles every matrix from the
suspension elements with Lagrange's equations and Rayleigh dissipation;
``"paper"`` uses Eqs. (2)-(10) as printed (see
:mod:`railride.vehicle.printed_equations`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import math
import re
from typing import TYPE_CHECKING

import numpy as np

from .._errors import ArgumentTypeError, ImproperOutputError, ModelError, ParameterError
from .._results import plain
from .._lti import second_order_realization, second_order_response
from .._validate import real_array
from .parameters import VehicleParameters
from .printed_equations import paper_force_distribution
from .suspension import DOFS, TRACK_INPUTS, WHEEL_INPUTS, elements, model_dofs

if TYPE_CHECKING:  # python-control is imported by the methods that return its systems, not for modes
    import control

__all__ = ["HalfVehicle", "FORMULATIONS", "FrequencyResponse", "FLOOR_POINTS"]

FORMULATIONS = ("lagrange", "paper")

#: Car-body floor points: name -> position along the body from its centre,
#: as a multiple of l_c (positive towards bogie 1). Any other point is the
#: output ``floor@XI`` (XI in m from the centre, positive towards bogie 1).
FLOOR_POINTS = {"z_front_ddot": 1.0, "z_centre_ddot": 0.0, "z_rear_ddot": -1.0}

_DOF_UNIT = {"z": "m", "x": "m", "t": "rad", "b": "m"}

#: ``floor@XI``: XI a decimal number [m]; ``p`` may stand for the decimal
#: point (python-control rejects ``.`` in signal names).
_FLOOR_RE = re.compile(r"floor@([+-]?(?:\d+(?:[.p]\d*)?|[.p]\d+)(?:[eE][+-]?\d+)?)")


def signal_name(output: str) -> str:
    """An output's name as a python-control signal (``.`` written ``p``)."""
    return output.replace(".", "p")


@dataclass(frozen=True)
class _OutputRow:
    """y = Cq q + Cv q_dot + Ca q_ddot + Du u + Dv u_dot (one output)."""

    Cq: np.ndarray
    Cv: np.ndarray
    Ca: np.ndarray
    Du: np.ndarray
    Dv: np.ndarray
    unit: str
    description: str


@dataclass(frozen=True, repr=False)
class FrequencyResponse:
    """Complex frequency response of a model, from a direct solve.

    Indexed by output name: ``fr["theta_c_ddot"]`` is the response of that
    output alone (a FrequencyResponse, for printing and :meth:`plot`),
    ``fr["theta_c_ddot", "z_w1"]`` its complex values for one input, shape
    (n_f,) (as ``fr("theta_c_ddot", "z_w1")``).

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Frequencies, shape (n_f,). [Hz]
    response : numpy.ndarray
        Complex response, shape (n_outputs, n_inputs, n_f). [output unit
        per input unit]
    outputs, inputs : tuple of str
        Signal names.
    units : tuple of str
        Unit of each output (empty if not known).

    Examples
    --------
    >>> fr = HalfVehicle().frequency_response([0.5, 1.0, 2.0], inputs=["z_w1"])
    >>> fr["theta_c_ddot"].outputs
    ('theta_c_ddot',)
    >>> fr["theta_c_ddot", "z_w1"].shape
    (3,)
    """

    frequency_hz: np.ndarray
    response: np.ndarray
    outputs: tuple
    inputs: tuple
    units: tuple = field(default=())

    @property
    def magnitude(self) -> np.ndarray:
        """Magnitude |H|, shape (n_outputs, n_inputs, n_f)."""
        return np.abs(self.response)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase of H, unwrapped along frequency. [deg]"""
        return np.degrees(np.unwrap(np.angle(self.response), axis=-1))

    def to_dict(self) -> dict:
        """Plain data (JSON-ready): magnitude and unwrapped phase [deg], indexed ``[output][input][f]``."""
        return plain({"frequency_hz": self.frequency_hz, "outputs": list(self.outputs),
                      "inputs": list(self.inputs), "units": list(self.units),
                      "magnitude": self.magnitude, "phase_deg": self.phase_deg})

    #: Most outputs :meth:`__str__` lists; the rest are counted. [-]
    _SHOWN = 12

    def __str__(self) -> str:
        f = np.asarray(self.frequency_hz)
        band = f"{f.min():g}-{f.max():g} Hz" if f.size else "no frequencies"
        lines = [f"Frequency response: {len(self.outputs)} output(s) x {len(self.inputs)} input(s), "
                 f"{f.size} frequencies {band}",
                 f"  {'output':<24} {'unit':<10} {'largest |H| [per m]':>20}  at [Hz]  input"]
        mag = self.magnitude
        for i, o in enumerate(self.outputs[:self._SHOWN]):
            j, k = np.unravel_index(int(np.argmax(mag[i])), mag[i].shape) if f.size else (0, 0)
            unit = self.units[i] if i < len(self.units) else ""
            peak = f"{mag[i][j, k]:>20.4g}  {f[k]:<7g}  {self.inputs[j]}" if f.size else ""
            lines.append(f"  {o:<24} {unit:<10} {peak}")
        if len(self.outputs) > self._SHOWN:
            lines.append(f"  ... and {len(self.outputs) - self._SHOWN} more; index one by name, "
                         f"e.g. fr[{self.outputs[-1]!r}]")
        return "\n".join(lines)

    def __repr__(self) -> str:
        f = np.asarray(self.frequency_hz)
        more = ", ..." if len(self.outputs) > 4 else ""
        return (f"FrequencyResponse(outputs=({', '.join(map(repr, self.outputs[:4]))}{more}) "
                f"[{len(self.outputs)}], inputs={self.inputs!r}, {f.size} frequencies)")

    def __getitem__(self, key):
        """``fr[output]``: a FrequencyResponse of one output; ``fr[output, input]``: complex values."""
        if isinstance(key, tuple) and len(key) == 2:
            return self(*key)
        if not isinstance(key, str):
            raise ArgumentTypeError(f"key: expected an output name or (output, input), got "
                                    f"{type(key).__name__} {key!r:.60}")
        i = self._output_index(key)
        units = self.units[i:i + 1] if i < len(self.units) else ()
        return FrequencyResponse(self.frequency_hz, self.response[i:i + 1], (key,), self.inputs, units)

    def _output_index(self, output) -> int:
        try:
            return self.outputs.index(output)
        except ValueError:
            raise ModelError(f"output {output!r}: not in this response; expected one of {', '.join(self.outputs)}") from None

    def plot(self, axes=None, inputs=None):
        """Bode plot (magnitude and phase) of every output-input pair; returns what it drew.

        Delegates to :func:`railride.plotting.response_plots.plot_frequency_response`.

        Parameters
        ----------
        axes : (Axes, Axes), optional
            Magnitude and phase axes; default a new figure.
        inputs : sequence of str, optional
            Inputs to draw (default all of this response).

        Returns
        -------
        dict
            ``figure``, ``axes`` (magnitude, phase), ``lines`` (one pair per curve).
        """
        from ..plotting.response_plots import plot_frequency_response

        return plot_frequency_response(self, axes=axes, inputs=inputs)

    def __call__(self, output: str, input: str) -> np.ndarray:
        """Return the complex response of one output to one input, shape (n_f,)."""
        i = self._output_index(output)
        try:
            j = self.inputs.index(input)
        except ValueError:
            raise ModelError(f"input {input!r}: not in this response; expected one of {', '.join(self.inputs)}") from None
        return self.response[i, j]


def _names(field: str, value, what: str) -> list:
    """A name or a sequence of names, as a list; anything else names ``field`` (ArgumentTypeError)."""
    if isinstance(value, str):
        return [value]
    if isinstance(value, (bytes, dict)) or not hasattr(value, "__iter__"):
        raise ArgumentTypeError(f"{field}: expected {what} name or a list of them, got "
                                f"{type(value).__name__} {value!r:.60}")
    out = list(value)
    for i, v in enumerate(out):
        if not isinstance(v, str):
            raise ArgumentTypeError(f"{field}[{i}]: expected {what} name (a string), got "
                                    f"{type(v).__name__} {v!r:.60}")
    return out


def _check_formulation(formulation):
    if not isinstance(formulation, str) or formulation not in FORMULATIONS:
        raise ParameterError(
            f"formulation: expected one of {', '.join(FORMULATIONS)}, got {formulation!r}")
    return formulation


class HalfVehicle:
    """Linear 9-DOF half-vehicle model (car body and two bogies).

    Parameters
    ----------
    params : VehicleParameters, optional
        Vehicle parameters; default Table 2 of the paper. With a
        ``car_body`` the model has 9 + N DOFs, the last N the bending modes.
    formulation : {"lagrange", "paper"}
        ``"lagrange"``: matrices assembled from the suspension elements
        (symmetric by construction). ``"paper"``: Eqs. (2)-(10) as printed,
        typos resolved as in :mod:`railride.vehicle.printed_equations` (rigid body
        only: refused with a ``car_body``).

    Attributes
    ----------
    dofs : tuple of str
        DOF names: :data:`~railride.vehicle.suspension.DOFS`, then ``bending_1..N``.
    M, C, K : numpy.ndarray
        Mass [kg, kg m^2], damping [N s/m ...] and stiffness [N/m ...]
        matrices, shape (n, n) with n = 9 + N, rows and columns in
        :attr:`dofs` order. A bending coordinate ``q_n`` [m] has modal mass
        ``m_c``, stiffness ``m_c (2 pi f_n)^2`` and damping
        ``2 zeta_n (2 pi f_n) m_c`` (shapes scaled to modal mass m_c).
    K_u, C_u : numpy.ndarray
        Input stiffness and damping matrices, shape (n, 8), columns in
        :attr:`inputs` order.
    M_u : None
        No input mass term (no inerter to a wheel).
    coordinate_kinds : tuple of str
        ``"rigid"`` for the nine DOFs, ``"bending"`` for the car body's
        modes (see :data:`~railride.vehicle.linear_model.COORDINATE_KINDS`).
    inputs : tuple of str
        The eight wheel inputs :data:`~railride.vehicle.suspension.WHEEL_INPUTS`. [m]
    track_inputs : tuple of str
        The four vertical wheel inputs a track drives,
        :data:`~railride.vehicle.suspension.TRACK_INPUTS`. [m]

    Notes
    -----
    Implements :class:`~railride.vehicle.linear_model.LinearModel`, the
    interface the analysis layers consume.

    Examples
    --------
    >>> m = HalfVehicle()
    >>> m.dofs[:3]
    ('z_c', 'x_c', 'theta_c')
    >>> sys = m.statespace(inputs=["z_w1"], outputs=["theta_c_ddot"])
    >>> sys.nstates
    18
    """

    dofs = DOFS
    inputs = WHEEL_INPUTS
    track_inputs = TRACK_INPUTS
    M_u = None

    def __init__(self, params: VehicleParameters | None = None, formulation: str = "lagrange"):
        if params is None:
            params = VehicleParameters()
        if not isinstance(params, VehicleParameters):
            raise ParameterError(
                f"params: expected a VehicleParameters, got {type(params).__name__}")
        self.params = params
        self.formulation = _check_formulation(formulation)
        if params.car_body is not None and formulation == "paper":
            raise ParameterError(
                "formulation 'paper': the printed Eqs. (2)-(10) have no car-body bending; expected "
                "formulation 'lagrange' for a vehicle with a car_body (bending modes)")
        self.dofs = model_dofs(params)
        self.coordinate_kinds = ("rigid",) * len(DOFS) + ("bending",) * (len(self.dofs) - len(DOFS))
        self.elements = elements(params)
        p = params
        m_q = c_q = k_q = np.zeros(0)
        if p.car_body is not None:
            m_q, c_q, k_q = p.car_body.modal_matrices(p.m_c)
        self.M = np.diag(np.concatenate([[p.m_c, p.m_c, p.I_c, p.m_b, p.m_b, p.I_b, p.m_b, p.m_b, p.I_b], m_q]))
        Dq = np.array([e.a for e in self.elements])            # (12, 9)
        Du = np.array([e.b for e in self.elements])            # (12, 8)
        kd = np.array([e.k for e in self.elements])
        cd = np.array([e.c for e in self.elements])
        if formulation == "lagrange":
            S = -Dq.T
        else:
            S = paper_force_distribution(p)
        self.force_distribution = S
        self.K = -(S * kd) @ Dq
        self.C = -(S * cd) @ Dq
        if p.car_body is not None:                  # the body's own bending stiffness and damping
            nb = len(DOFS)
            self.K[nb:, nb:] += np.diag(k_q)
            self.C[nb:, nb:] += np.diag(c_q)
        self.K_u = (S * kd) @ Du
        self.C_u = (S * cd) @ Du
        self.internal_coordinates = ()
        self._local = None
        if p.networks is not None:
            self._with_networks(p, Dq, Du)
        for arr in (self.M, self.K, self.C, self.K_u, self.C_u):
            arr.setflags(write=False)
        self._Dq, self._Du = Dq, Du

    def _with_networks(self, p, Dq, Du):
        """Reassemble M, C, K, K_u, C_u from the element networks, internal coordinates appended."""
        from .networks import element_group

        if self.formulation == "paper":
            raise ParameterError("formulation 'paper': the printed Eqs. (2)-(10) have springs and dampers only; "
                                 "expected formulation 'lagrange' for a vehicle with networks")
        n0 = len(self.dofs)
        local = [p.networks[element_group(e.stage, e.direction)].realization(p) for e in self.elements]
        names = list(self.dofs)
        for e, (Ke, _, _) in zip(self.elements, local):
            names += [f"{e.name}_n{i}" for i in range(1, Ke.shape[0])]
        N, k = len(names), Du.shape[1]
        M, C, K = (np.zeros((N, N)) for _ in range(3))
        M[:n0, :n0] = self.M
        if p.car_body is not None:
            m_q, c_q, k_q = p.car_body.modal_matrices(p.m_c)
            nb = len(DOFS)
            K[nb:n0, nb:n0] += np.diag(k_q)
            C[nb:n0, nb:n0] += np.diag(c_q)
        K_u, C_u, M_u = (np.zeros((N, k)) for _ in range(3))
        rows, at = [], n0
        for e, a, b, (Ke, Ce, Be) in zip(self.elements, Dq, Du, local):
            m = Ke.shape[0] - 1
            P = np.zeros((m + 1, N))
            P[0, :n0] = a
            P[1:, at:at + m] = np.eye(m)
            Q = np.zeros((m + 1, k))
            Q[0] = b
            at += m
            for G, Gu, L in ((K, K_u, Ke), (C, C_u, Ce), (M, M_u, Be)):
                G += P.T @ L @ P
                Gu -= P.T @ L @ Q
            if np.any(M_u != 0):
                raise ParameterError(
                    f"network {element_group(e.stage, e.direction)}: an inerter across the wheel terminal of "
                    f"{e.name} (force on the wheel acceleration) is not realized; expected an inerter behind a "
                    f"spring or damper, e.g. series(spring(5e6), inerter(100.0))")
            rows.append((P, Q, Ke, Ce, Be))
        self.dofs = tuple(names)
        self.internal_coordinates = tuple(names[n0:])
        self.coordinate_kinds = self.coordinate_kinds + ("internal",) * (N - n0)
        self.M, self.C, self.K, self.K_u, self.C_u = M, C, K, K_u, C_u
        self._local = rows

    def __repr__(self):
        return f"HalfVehicle(formulation={self.formulation!r}, params={self.params!r})"

    # ----------------------------------------------------------------- outputs
    @cached_property
    def _output_rows(self) -> dict[str, _OutputRow]:
        dofs = self.dofs
        n, m = len(dofs), len(WHEEL_INPUTS)
        z9, z8 = np.zeros(n), np.zeros(m)
        rows: dict[str, _OutputRow] = {}
        eye = np.eye(n)
        for i, d in enumerate(dofs):
            u = _DOF_UNIT[d[0]]
            rows[d] = _OutputRow(eye[i], z9, z9, z8, z8, u, f"{d} displacement")
        for i, d in enumerate(dofs):
            u = _DOF_UNIT[d[0]]
            rows[f"{d}_dot"] = _OutputRow(z9, eye[i], z9, z8, z8, f"{u}/s", f"{d} velocity")
        massless = set(self.internal_coordinates) if self._local is None else {
            d for i, d in enumerate(dofs) if not np.any(self.M[i] != 0)}
        for i, d in enumerate(dofs):
            if d in massless:
                continue
            u = _DOF_UNIT[d[0]]
            rows[f"{d}_ddot"] = _OutputRow(z9, z9, eye[i], z8, z8, f"{u}/s^2", f"{d} acceleration")
        lc = self.params.l_c
        for name, frac in FLOOR_POINTS.items():
            rows[name] = self._floor_row(frac * lc, name)
        n0 = self._Dq.shape[1]
        for e, a, b in zip(self.elements, self._Dq, self._Du):
            a = np.concatenate([a, np.zeros(n - n0)])
            rows[f"deflection_{e.name}"] = _OutputRow(a, z9, z9, b, z8, "m", f"deflection {e.deflection}")
        if self._local is not None:
            for e, (P, Q, Ke, Ce, Be) in zip(self.elements, self._local):
                rows[f"force_{e.name}"] = _OutputRow((Ke @ P)[0], (Ce @ P)[0], (Be @ P)[0], (Ke @ Q)[0],
                                                     (Ce @ Q)[0], "N", f"network force of {e.name}")
            for e, (P, Q, Ke, Ce, _) in zip(self.elements, self._local):
                if Ke.shape[0] == 1:
                    rows[f"damper_force_{e.name}"] = _OutputRow(z9, Ce[0, 0] * P[0], z9, z8, Ce[0, 0] * Q[0], "N",
                                                                f"damper force of {e.name}")
            return rows
        for e, a, b in zip(self.elements, self._Dq, self._Du):
            rows[f"force_{e.name}"] = _OutputRow(e.k * a, e.c * a, z9, e.k * b, e.c * b, "N",
                                                 f"spring+damper force of {e.name}")
        for e, a, b in zip(self.elements, self._Dq, self._Du):
            rows[f"damper_force_{e.name}"] = _OutputRow(z9, e.c * a, z9, z8, e.c * b, "N",
                                                        f"damper force of {e.name}")
        return rows

    def wheel_offsets(self) -> np.ndarray:
        """Distances of the four wheels (:attr:`track_inputs`) behind wheel 1.

        Returns
        -------
        numpy.ndarray
            ``[0, 2 l_b, 2 l_c, 2 l_c + 2 l_b]``, shape (4,). [m]
        """
        p = self.params
        return np.array([0.0, 2 * p.l_b, 2 * p.l_c, 2 * p.l_c + 2 * p.l_b])

    def body_extent(self) -> tuple[float, float]:
        """Positions of the car body's ends from its centre (towards bogie 1 positive). [m]

        The mode-shape table's range, or +/- L/2 of the beam (default ``L``
        the larger of ``sqrt(12 I_c / m_c)`` and ``2 l_c``). A rigid body
        needs no length: its floor moves as ``z_c + xi theta_c`` at any
        ``xi``, so its extent is unbounded.
        """
        p = self.params
        if p.car_body is not None:
            return p.car_body.extent(p.m_c, p.I_c, p.l_c)
        return -math.inf, math.inf

    def _floor_row(self, xi: float, name: str | None = None) -> _OutputRow:
        """Vertical acceleration of the body floor at xi: z_c + xi theta_c + sum phi_n(xi) q_n."""
        p, n = self.params, len(self.dofs)
        lo, hi = self.body_extent()
        if not (math.isfinite(xi) and lo - 1e-9 <= xi <= hi + 1e-9):
            raise ModelError(f"output {name or 'floor'!r}: xi = {xi:.8g} m is outside the car body; "
                             f"expected {lo:.8g} m <= xi <= {hi:.8g} m")
        ca = np.zeros(n)
        ca[0], ca[2] = 1.0, xi
        if p.car_body is not None:
            ca[len(DOFS):len(DOFS) + p.car_body.n_modes] = p.car_body.shapes([min(max(xi, lo), hi)], p.m_c, p.I_c,
                                                                             l_c=p.l_c)[:, 0]
        z, z8 = np.zeros(n), np.zeros(len(WHEEL_INPUTS))
        return _OutputRow(z, z, ca, z8, z8, "m/s^2", f"body floor vertical acceleration at xi = {xi:g} m")

    @property
    def outputs(self) -> tuple[str, ...]:
        """Names of the named outputs; ``floor@XI`` (any XI on the body) comes on top."""
        return tuple(self._output_rows)

    def has_output(self, output) -> bool:
        """True if ``output`` is a named output or a ``floor@XI`` on the body.

        Parameters
        ----------
        output : str
            Output name, e.g. ``"theta_c_ddot"`` or ``"floor@-9.5"``.

        Returns
        -------
        bool
            False (not an error) for any other name.
        """
        try:
            self._row(output)
        except ModelError:
            return False
        return True

    def output_unit(self, output: str) -> str:
        """Unit of an output, e.g. ``"rad/s^2"``.

        Parameters
        ----------
        output : str
            Output name (see :attr:`outputs`).

        Returns
        -------
        str
            Its SI unit.
        """
        return self._row(output).unit

    def _row(self, output: str) -> _OutputRow:
        try:
            return self._output_rows[output]
        except (KeyError, TypeError):
            pass
        match = _FLOOR_RE.fullmatch(output) if isinstance(output, str) else None
        if match:
            row = self._floor_row(float(match.group(1).replace("p", ".")), output)
            self._output_rows[output] = row
            return row
        raise ModelError(
            f"output {output!r}: unknown; expected one of {', '.join(self.outputs)}, "
            f"or floor@XI (XI in m from the body centre, positive towards bogie 1)") from None

    def _input_indices(self, inputs) -> list[int]:
        if inputs is None:
            return list(range(len(WHEEL_INPUTS)))
        inputs = _names("inputs", inputs, "a wheel input")
        idx = []
        for name in inputs:
            if name not in WHEEL_INPUTS:
                raise ModelError(
                    f"input {name!r}: unknown; expected one of {', '.join(WHEEL_INPUTS)}")
            idx.append(WHEEL_INPUTS.index(name))
        if not idx:
            raise ModelError("inputs: expected at least one wheel input, got none")
        return idx

    def _output_list(self, outputs) -> list[str]:
        outputs = _names("outputs", outputs, "an output")
        for o in outputs:
            self._row(o)
        if not outputs:
            raise ModelError("outputs: expected at least one output, got none")
        return outputs

    # ------------------------------------------------------- output matrices
    def _output_matrices(self, outputs, jidx):
        rows = [self._row(o) for o in outputs]
        Cq = np.array([r.Cq for r in rows])
        Cv = np.array([r.Cv for r in rows])
        Ca = np.array([r.Ca for r in rows])
        Du = np.array([r.Du[jidx] for r in rows])
        Dv = np.array([r.Dv[jidx] for r in rows])
        return Cq, Cv, Ca, Du, Dv

    def output_matrices(self, outputs, inputs=None):
        """Coefficients of the outputs on q, q_dot, q_ddot, u and u_dot.

        ``y = Cq q + Cv q_dot + Ca q_ddot + Du u + Dv u_dot``.

        Parameters
        ----------
        outputs : sequence of str
            Output names (see :attr:`outputs`).
        inputs : sequence of str, optional
            Wheel inputs for the columns of Du and Dv (default all).

        Returns
        -------
        Cq, Cv, Ca : numpy.ndarray
            Shape (n_outputs, n_dofs). [output unit per m or rad, per m/s ...]
        Du, Dv : numpy.ndarray
            Shape (n_outputs, n_inputs). [output unit per m, per m/s]
        """
        outputs = self._output_list(outputs)
        return self._output_matrices(outputs, self._input_indices(inputs))

    def improper_term(self, outputs, inputs=None) -> np.ndarray:
        """Coefficient E of ``u_dot`` in the outputs, displacement input form.

        An output is proper from a wheel displacement exactly when its row of
        E is zero; otherwise its transfer function contains ``E s``.

        Parameters
        ----------
        outputs : str or sequence of str
            Outputs (see :attr:`outputs`).
        inputs : str or sequence of str, optional
            Wheel displacement inputs (default all eight). [m]

        Returns
        -------
        numpy.ndarray
            E, shape (len(outputs), len(inputs)), in output units per
            (m/s) of wheel velocity.
        """
        return self._displacement_realization(self._input_indices(inputs), self._output_list(outputs))[4]

    def is_proper(self, output: str, input: str | None = None) -> bool:
        """True if ``output`` is proper from wheel displacement ``input`` (all if None).

        Parameters
        ----------
        output : str
            Output name (see :attr:`outputs`).
        input : str, optional
            One wheel displacement input; default every input.

        Returns
        -------
        bool
            Whether the row of :meth:`improper_term` is zero.
        """
        return not np.any(self.improper_term([output], input) != 0.0)  # the test statespace() applies

    def proper_outputs(self, inputs=None) -> tuple[str, ...]:
        """Outputs that are proper from the given wheel displacements.

        Parameters
        ----------
        inputs : str or sequence of str, optional
            Wheel displacement inputs (default all eight). [m]

        Returns
        -------
        tuple of str
            The outputs, in :attr:`outputs` order, whose improper term is zero.
        """
        E = self.improper_term(self.outputs, inputs)
        return tuple(o for o, row in zip(self.outputs, E) if not np.any(row != 0.0))

    # ---------------------------------------------------------- state space
    def _displacement_realization(self, jidx, outputs):
        """(A, B, C, D, E) of the displacement input form; E multiplies u_dot (zero if proper)."""
        Cq, Cv, Ca, Du, Dv = self._output_matrices(outputs, jidx)
        if self._local is not None:
            return self._network_realization(jidx, Cq, Cv, Ca, Du, Dv)[:5]
        return second_order_realization(1.0 / np.diag(self.M), self.K, self.C, self.K_u[:, jidx],
                                        self.C_u[:, jidx], Cq, Cv, Ca, Du, Dv)

    def _network_realization(self, jidx, Cq, Cv, Ca, Du, Dv):
        """(A, B, C, D, E, states) with internal element coordinates (massless ones first-order)."""
        from .networks import descriptor_realization

        return descriptor_realization(self.M, self.C, self.K, self.K_u[:, jidx], self.C_u[:, jidx],
                                      Cq, Cv, Ca, Du, Dv, self.dofs)

    def state_matrices(self, inputs=None, outputs=None, input_form: str = "displacement"):
        """The matrices and signal names of :meth:`statespace`, without python-control.

        Parameters
        ----------
        inputs : sequence of str, optional
            Wheel inputs to keep (default all eight). [m]
        outputs : sequence of str, optional
            Outputs (default: every output that is proper for the chosen
            inputs and form).
        input_form : {"displacement", "velocity"}
            As in :meth:`statespace`.

        Returns
        -------
        A, B, C, D : numpy.ndarray
            ``x' = A x + B u``, ``y = C x + D u``. [SI]
        states, inputs, outputs : list of str
            Their names (outputs as given, not python-control's labels).

        Raises
        ------
        ImproperOutputError
            An output improper from wheel displacements (``input_form="displacement"``).
        """
        jidx = self._input_indices(inputs)
        in_names = [WHEEL_INPUTS[j] for j in jidx]
        if outputs is None:
            outputs = self.proper_outputs(in_names) if input_form == "displacement" else self.outputs
        outputs = self._output_list(outputs)
        n = len(self.dofs)
        Ku, Cu = self.K_u[:, jidx], self.C_u[:, jidx]
        Cq, Cv, Ca, Du, Dv = self._output_matrices(outputs, jidx)
        if self._local is None:
            Minv = np.diag(1.0 / np.diag(self.M))
            MK, MC = Minv @ self.K, Minv @ self.C
        if self._local is not None and input_form in ("displacement", "velocity"):
            A, B, C, D, E, states = self._network_realization(jidx, Cq, Cv, Ca, Du, Dv)
            if input_form == "velocity":    # the wheel displacements become states: y = C x + D u + E u'
                k, ns = len(jidx), A.shape[0]
                A = np.block([[A, B], [np.zeros((k, ns + k))]])
                B = np.vstack([np.zeros((ns, k)), np.eye(k)])
                C, D = np.hstack([C, D]), E
                return A, B, C, D, states + in_names, [f"{u}_dot" for u in in_names], outputs
            E_rows = E
        if input_form == "displacement":
            if self._local is None:
                A, B, C, D, E = self._displacement_realization(jidx, outputs)
                states = list(self.dofs) + [f"v_{d}" for d in self.dofs]
            else:
                E = E_rows
            bad = [o for o, row in zip(outputs, E) if np.any(row != 0.0)]
            if bad:
                raise ImproperOutputError(
                    f"output {bad[0]!r}: improper from wheel displacement input(s) "
                    f"{', '.join(in_names)} (it contains the derivative of the input through "
                    f"the primary dampers); use input_form='velocity', or "
                    f"transfer_function()/frequency_response(), which hold improper outputs")
            ins = in_names
        elif input_form == "velocity":
            k = len(jidx)
            A = np.block([
                [np.zeros((n, n)), np.eye(n), np.zeros((n, k))],
                [-MK, -MC, Minv @ Ku],
                [np.zeros((k, n)), np.zeros((k, n)), np.zeros((k, k))],
            ])
            B = np.vstack([np.zeros((n, k)), Minv @ Cu, np.eye(k)])
            C = np.hstack([Cq - Ca @ MK, Cv - Ca @ MC, Ca @ Minv @ Ku + Du])
            D = Ca @ Minv @ Cu + Dv
            states = list(self.dofs) + [f"{d}_dot" for d in self.dofs] + in_names
            ins = [f"{u}_dot" for u in in_names]
        else:
            raise ParameterError(
                f"input_form: expected 'displacement' or 'velocity', got {input_form!r}")
        return A, B, C, D, states, ins, outputs

    def statespace(self, inputs=None, outputs=None, input_form: str = "displacement") -> control.StateSpace:
        """Return the model as a python-control state-space system.

        Parameters
        ----------
        inputs : sequence of str, optional
            Wheel inputs to keep (default all eight, ``z_w1..z_w4,
            x_w1..x_w4``). [m]
        outputs : sequence of str, optional
            Outputs (see :attr:`outputs`). Default: every output that is
            proper for the chosen inputs and form.
        input_form : {"displacement", "velocity"}
            ``"displacement"``: inputs are wheel displacements [m]; states
            are the nine displacements and ``v_<dof> = q_dot - M^-1 C_u u``
            (equal to the velocity for the body DOFs). The realization is
            exact for every proper output; an improper output (bogie
            accelerations, primary damper forces) raises
            :class:`~railride.ImproperOutputError`.
            ``"velocity"``: inputs are wheel velocities ``<input>_dot``
            [m/s]; states add one integrator per input (the wheel
            displacement), and every output is proper.

        Returns
        -------
        control.StateSpace
            With named states, inputs and outputs (python-control rejects
            ``.`` in a name: ``floor@-8.75`` is labelled ``floor@-8p75``).
        """
        import control

        A, B, C, D, states, ins, outs = self.state_matrices(inputs, outputs, input_form)
        outs = [signal_name(o) for o in outs]
        return control.ss(A, B, C, D, states=states, inputs=ins, outputs=outs,
                          name=f"half_vehicle_{self.formulation}")

    def transfer_function(self, input: str, output: str) -> control.TransferFunction:
        """Return the transfer function from one wheel displacement to one output.

        Improper outputs (e.g. bogie accelerations through the primary
        dampers) are returned as an improper TransferFunction, exact:
        the proper part from the state-space form plus ``E s``.

        Parameters
        ----------
        input : str
            Wheel displacement input, e.g. ``"z_w1"``. [m]
        output : str
            Output name, e.g. ``"theta_c_ddot"``.
        """
        import control

        A, B, C, D, E = self._displacement_realization(self._input_indices([input]), self._output_list([output]))
        E = E[0, 0]
        proper = control.ss2tf(control.ss(A, B, C, D))
        num = np.atleast_1d(np.squeeze(proper.num[0][0]))
        den = np.atleast_1d(np.squeeze(proper.den[0][0]))
        if E != 0.0:
            # proper + E s  ->  (num + E s den) / den
            num = np.polyadd(num, E * np.polymul([1.0, 0.0], den))
        return control.tf(num, den, inputs=[input], outputs=[signal_name(output)],
                          name=f"{input}_to_{signal_name(output)}")

    # ------------------------------------------------------- direct solve
    def frequency_response(self, frequency_hz, inputs=None, outputs=None) -> FrequencyResponse:
        """Exact frequency response by a direct solve at each frequency.

        Solves ``(-w^2 M + j w C + K) Q = K_u + j w C_u`` and forms every
        requested output; proper and improper outputs alike.

        Parameters
        ----------
        frequency_hz : array_like
            Frequencies, >= 0. [Hz]
        inputs : sequence of str, optional
            Wheel inputs (default all). [m]
        outputs : sequence of str, optional
            Outputs (default all).

        Returns
        -------
        FrequencyResponse
        """
        f = np.atleast_1d(real_array("frequency_hz", frequency_hz, finite=False, nonempty=False, unit="Hz"))
        if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f < 0):
            bad = f[~np.isfinite(f) | (f < 0)] if f.ndim == 1 else f.ravel()
            raise ParameterError(
                f"frequency_hz: expected finite frequencies >= 0 Hz, got {', '.join(f'{v:g}' for v in bad[:5])}")
        jidx = self._input_indices(inputs)
        outputs = self._output_list(self.outputs if outputs is None else outputs)
        Cq, Cv, Ca, Du, Dv = self._output_matrices(outputs, jidx)
        s = 2j * np.pi * f
        M_u = None if self.M_u is None else self.M_u[:, jidx]
        try:
            Y = second_order_response(s, self.M, self.K, self.C, self.K_u[:, jidx], self.C_u[:, jidx],
                                      Cq, Cv, Ca, Du, Dv, M_u)              # (n_f, n_out, n_in)
        except np.linalg.LinAlgError:
            raise ModelError(
                f"frequency_hz: the dynamic stiffness is singular at one of the frequencies (the lowest is "
                f"{float(np.min(f)):g} Hz; at or numerically near 0 Hz the rigid-body modes, e.g. of zero "
                f"longitudinal weights, have no stiffness); expected frequencies clearly above 0 Hz") from None
        units = tuple(self.output_unit(o) for o in outputs)
        return FrequencyResponse(f, np.moveaxis(Y, 0, -1), tuple(outputs),
                                 tuple(WHEEL_INPUTS[j] for j in jidx), units)

    # ---------------------------------------------------------------- modes
    def modes(self):
        """Modal analysis; see :func:`railride.modal_analysis`."""
        from .modes import modal_analysis

        return modal_analysis(self)
