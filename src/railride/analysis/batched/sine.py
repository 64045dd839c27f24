"""The sine engine of the batched sweeps: :class:`SineEvaluator`."""

from __future__ import annotations
import numpy as np
from ..._errors import ParameterError
from ..._lti import second_order_response, sine_steady_state
from ._linalg import solve_each as _solve_each
from .evaluator import ResponseEvaluator
from .partial_fractions import weighting_gain

__all__ = ['SineEvaluator']


class SineEvaluator(ResponseEvaluator):
    """The sine engine: one batched n x n complex solve per design at the excitation frequency.

    The steady-state RMS of a sine of amplitude ``A`` is ``|W| |H| A / sqrt(2)``
    (:func:`railride._lti.sine_steady_state`), ``H`` by
    :func:`railride._lti.second_order_response`. Built by
    :class:`ResponseEvaluator` for a :class:`SineCase`.
    """

    def _setup(self, frequency_hz):
        case = self.case
        f = np.array([case.frequency_hz])
        if case.wheel not in self.model.inputs:
            raise ParameterError(
                f"wheel {case.wheel!r}: unknown; expected one of {', '.join(self.model.inputs)}")
        self._jin = self.model.inputs.index(case.wheel)
        self._sine_gain = np.array([weighting_gain(w, f)[0] if w else 1.0 for _, w in self.signals])

    def default_chunk(self) -> int:
        """Designs per chunk of :meth:`rms` when none is given."""
        return 4096

    def _rms_chunk(self, theta):
        m = self.model
        K, C, Ku, Cu = m.matrices(theta)
        Cq, Cv, Ca, Du, Dv = m.output_matrices(self.outputs, theta)
        j = slice(self._jin, self._jin + 1)
        M = m.mass(theta) if m.has_networks else m.M
        Y = second_order_response(2j * np.pi * self.case.frequency_hz, M, K, C, Ku[:, :, j], Cu[:, :, j],
                                  Cq, Cv, Ca, Du[:, :, j], Dv[:, :, j], solve=_solve_each)[:, :, 0]  # (N, n_out)
        return sine_steady_state(Y.T[self._sig_out], self.case.amplitude, self._sine_gain[:, None])[1]
