"""The linear-model interface: what the analysis, design, active and study layers
consume of a vehicle model.

A linear model is a second-order system in named coordinates ``q`` driven by
named wheel inputs ``u`` (SI units)::

    M q_ddot + C q_dot + K q = K_u u + C_u u_dot + M_u u_ddot

with named outputs ``y = Cq q + Cv q_dot + Ca q_ddot + Du u + Dv u_dot``
(:meth:`LinearModel.output_matrices`) and a state-space form
(:meth:`LinearModel.statespace`). The coordinates are of three kinds
(:data:`COORDINATE_KINDS`):

``"rigid"``
    a rigid-body degree of freedom (the nine of the half-vehicle);
``"bending"``
    a modal coordinate of a flexible car body (``bending_1..N``);
``"internal"``
    an internal coordinate of a suspension element network (e.g. the node
    between a spring and a damper in series). It may be massless: its row of
    ``M`` is then zero and ``M`` is singular, so code that needs ``M^-1``
    must go through the model (:meth:`LinearModel.statespace`) or solve the
    dynamic stiffness ``K + s C + s^2 M`` directly (which stays regular).

``M_u`` is the input acceleration term an inerter between a wheel and the
model would add; a model without one has ``M_u = None`` (and the analysis
code skips the term, so no number changes for it).

Wheel geometry: :attr:`LinearModel.track_inputs` are the inputs a vertical
track profile drives, leading wheel first, and
:meth:`LinearModel.wheel_offsets` their distances behind the leading wheel,
from which the time delays at a speed ``V`` are ``offsets / V``.

:class:`~railride.vehicle.model.HalfVehicle` implements the interface. A
second vehicle model (another car, a full vehicle, a model with suspension
networks) plugs in by providing the same attributes and methods; the
analysis layer checks a model with ``isinstance(model, LinearModel)`` and
uses nothing else of it.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ["LinearModel", "COORDINATE_KINDS"]

#: The kinds of a model coordinate, in the order a model lists them.
COORDINATE_KINDS = ("rigid", "bending", "internal")


@runtime_checkable
class LinearModel(Protocol):
    """The interface of a linear vehicle model (a typing Protocol).

    Attributes
    ----------
    params : VehicleParameters
        The vehicle's parameters (masses, geometry, suspension).
    dofs : tuple of str
        The coordinates ``q``, in matrix order: the rigid-body DOFs, then
        bending coordinates, then internal element coordinates.
    coordinate_kinds : tuple of str
        The kind of each coordinate of :attr:`dofs`, one of
        :data:`COORDINATE_KINDS`.
    inputs : tuple of str
        The wheel inputs ``u`` (displacements), in column order of
        :attr:`K_u`, :attr:`C_u`. [m]
    track_inputs : tuple of str
        The inputs a vertical track profile drives, leading wheel first (a
        subset of :attr:`inputs`). [m]
    M, C, K : numpy.ndarray
        Mass [kg, kg m^2], damping [N s/m, ...] and stiffness [N/m, ...]
        matrices, shape (n, n), n = len(dofs). ``M`` may be singular
        (massless internal coordinates).
    K_u, C_u : numpy.ndarray
        Input stiffness and damping matrices, shape (n, len(inputs)).
    M_u : numpy.ndarray or None
        Input mass matrix (inerters to a wheel), shape (n, len(inputs)), or
        None when the model has none.
    outputs : tuple of str
        The named outputs (a model may accept more, see :meth:`has_output`).
    """

    params: object
    dofs: tuple
    coordinate_kinds: tuple
    inputs: tuple
    track_inputs: tuple
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    K_u: np.ndarray
    C_u: np.ndarray
    M_u: np.ndarray | None

    def __init__(self):      # a Protocol is never instantiated; a model class defines its own
        raise TypeError("LinearModel is an interface; expected a model class implementing it, e.g. HalfVehicle")

    @property
    def outputs(self) -> tuple:
        """Names of the named outputs."""

    def has_output(self, output) -> bool:
        """True if ``output`` names an output of the model.

        Parameters
        ----------
        output : str
            Output name.
        """

    def output_unit(self, output: str) -> str:
        """SI unit of an output.

        Parameters
        ----------
        output : str
            Output name.
        """

    def output_matrices(self, outputs, inputs=None):
        """``(Cq, Cv, Ca, Du, Dv)`` of ``y = Cq q + Cv q_dot + Ca q_ddot + Du u + Dv u_dot``.

        Parameters
        ----------
        outputs : sequence of str
            Output names.
        inputs : sequence of str, optional
            Inputs for the columns of Du and Dv (default all).
        """

    def wheel_offsets(self):
        """Distances of the :attr:`track_inputs` behind the leading wheel, shape (n_track,). [m]"""

    def statespace(self, inputs=None, outputs=None, input_form: str = "displacement"):
        """The model as a python-control ``StateSpace`` with named signals.

        Parameters
        ----------
        inputs : sequence of str, optional
            Inputs to keep (default all).
        outputs : sequence of str, optional
            Outputs (default every proper one).
        input_form : {"displacement", "velocity"}
            Wheel displacements, or wheel velocities with one integrator each.
        """

    def state_matrices(self, inputs=None, outputs=None, input_form: str = "displacement"):
        """The matrices and signal names of :meth:`statespace`, without python-control.

        Parameters
        ----------
        inputs : sequence of str, optional
            Inputs to keep (default all).
        outputs : sequence of str, optional
            Outputs (default every proper one).
        input_form : {"displacement", "velocity"}
            Wheel displacements, or wheel velocities with one integrator each.
        """

    def frequency_response(self, frequency_hz, inputs=None, outputs=None):
        """Exact frequency response by a direct solve at each frequency.

        Parameters
        ----------
        frequency_hz : array_like
            Frequencies, >= 0. [Hz]
        inputs, outputs : sequence of str, optional
            Signals (default all).
        """
