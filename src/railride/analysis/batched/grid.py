"""The grid engine of the batched track case: :class:`GridEvaluator`."""

from __future__ import annotations
import math
import numpy as np
from ..._lti import modal_form, second_order_realization, second_order_response
from .._spectral import check_grid, psd_variance
from ._linalg import solve_each as _solve_each
from .evaluator import ResponseEvaluator
from .partial_fractions import weighting_gain

__all__ = ['GridEvaluator']


#: Memory budget for one chunk's modal arrays. [bytes]
_CHUNK_BYTES = 32e6


class GridEvaluator(ResponseEvaluator):
    """The grid engine of the track case: a shared frequency grid in modal form.

    Per design one modal form of the 2n x 2n state matrix
    (:func:`railride._lti.modal_form`), then ``H(s) = C V (s - Lambda)^-1
    V^-1 B + D + E s`` on the grid of the base design, the coherent sum
    (:func:`~railride.analysis.random_response.coherent_sum`) and the
    quadrature of :mod:`railride.analysis._spectral`; a design whose modal
    form is not usable gets a direct solve
    (:func:`railride._lti.second_order_response`) at every frequency. Built
    by :class:`ResponseEvaluator` for a :class:`TrackCase` with
    ``method="frequency"`` (any spectrum).
    """

    def _setup(self, frequency_hz):
        from ...track.spectra import speed_ms

        case = self.case
        self._spectrum = case.spectrum
        self.delays = np.asarray(self.model.wheel_offsets() / speed_ms(case.speed_kmh), dtype=float)
        self._grid_override = None if frequency_hz is None else np.asarray(frequency_hz, dtype=float)
        self._grid_ready = False
        self.method = "frequency"
        self._setup_grid()

    def default_chunk(self) -> int:
        """Designs per chunk of :meth:`rms` when none is given (a memory budget of ~32 MB)."""
        self._setup_grid()
        n_f = self._s.size
        per_design = 16.0 * n_f * (2 * self.model.M.shape[0] + 10 * len(self.outputs))
        return int(max(8, min(512, _CHUNK_BYTES // per_design)))

    def _rms_chunk(self, theta):
        return self._track_chunk(theta)

    @property
    def frequency_hz(self) -> np.ndarray:
        """The grid of the ``"frequency"`` engine (the residue engine's fallback). [Hz]"""
        self._setup_grid()
        return self._f

    def _setup_grid(self):
        """The shared grid, its ripple band and the weighted spectrum (built once, on first use)."""
        if self._grid_ready:
            return
        case, spectrum = self.case, self._spectrum
        self._band_lo, band_hi = spectrum.band_hz(case.speed_kmh)
        if self._grid_override is None:
            f, self._lin_hi = self._track_grid(spectrum, case.speed_kmh)
            self._tail_to = band_hi
        else:
            f = check_grid(self._grid_override)
            self._lin_hi, self._tail_to = math.inf, None       # coherent PSD everywhere, no tail
        psd = np.asarray(spectrum.temporal_psd(f, case.speed_kmh), dtype=float)
        self._f = f
        self._s = 2j * np.pi * f
        w2 = np.array([weighting_gain(w, f) ** 2 if w else np.ones_like(f) for _, w in self.signals])
        self._w2psd = w2 * psd[None, :]                                          # (n_sig, n_f)
        self._grid_ready = True

    def _track_grid(self, spectrum, speed_kmh):
        """One grid for every design, and its ripple band ``lin_hi`` [Hz].

        :func:`railride.analysis.random_response.shared_track_grid` of the
        base design: the grid of ``track_response_rms`` with the poles of the
        base design and of every weighting, the ripple resolved up to the
        largest ``lin_hi`` of the signals. For one signal the base design's
        RMS is the one ``track_response_rms`` gives."""
        from ..random_response import shared_track_grid

        return shared_track_grid(self.model.model(self.model.base), self.signals, spectrum, speed_kmh,
                                 self.model.params)

    def _vertical_matrices(self, theta):
        """K, C, K_u, C_u and the output rows of the designs, vertical wheel inputs only."""
        m = self.model
        K, C, Ku, Cu = m.matrices(theta)
        Cq, Cv, Ca, Du, Dv = m.output_matrices(self.outputs, theta)
        v = self.model.track_columns
        return (K, C, Ku[:, :, v], Cu[:, :, v], Cq, Cv, Ca, Du[:, :, v], Dv[:, :, v])


    def _track_chunk(self, theta):
        """Residue form ``H(s) = C V (s - Lambda)^-1 V^-1 B + D + E s`` per design.

        (A, B, C, D, E) is the displacement-input realization of
        :meth:`railride.vehicle.model.HalfVehicle.statespace` (states q and
        ``w = q' - M^-1 C_u u``) with the improper term E of
        :meth:`~railride.vehicle.model.HalfVehicle.improper_term`, for the four
        vertical wheel inputs; batched over the designs.
        """
        n = theta.shape[0]
        K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv = self._vertical_matrices(theta)
        if self.model.has_networks:                # the descriptor realization, batched
            from ._networks import network_realization

            A, B, Cs, D, E, regular = network_realization(self.model, theta, K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv)
        else:
            A, B, Cs, D, E = second_order_realization(1.0 / self.model.m_diag, K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv)
        s = self._s
        k = len(self.outputs)
        nw = len(self.model.track_columns)
        H = np.empty((n, k, nw, s.size), dtype=complex)                         # per-wheel responses
        lam, CV, VB, good = modal_form(A, B, Cs, self.cond_limit)      # (N, 2n), (N, n_out, 2n), (N, 2n, 4)
        if self.model.has_networks:
            good &= regular
        gi = np.flatnonzero(good)
        if gi.size:
            CV, VB = CV[gi], VB[gi]
            R = (CV[:, :, None, :] * np.swapaxes(VB, 1, 2)[:, None, :, :]).reshape(gi.size, nw * k, lam.shape[1])
            Phi = 1.0 / (s[None, None, :] - lam[gi][:, :, None])               # (G, 2 n_dof, n_f)
            # einsum, not matmul: numpy's stacked complex matmul is several times slower here
            H[gi] = np.einsum("gik,gkf->gif", R, Phi).reshape(gi.size, k, nw, s.size) \
                + D[gi][..., None] + E[gi][..., None] * s
        Mt = self.model.mass(theta) if self.model.has_networks else None
        for i in np.flatnonzero(~good):
            H[i] = self._track_direct(K[i], C[i], Ku[i], Cu[i], Cq[i], Cv[i], Ca[i], Du[i], Dv[i],
                                      None if Mt is None else Mt[i])
        from ..random_response import coherent_sum

        Y = coherent_sum(H, self._f, self.delays)                               # (N, k, n_f)
        coh = (Y.real ** 2 + Y.imag ** 2)[:, self._sig_out, :] * self._w2psd[None]    # (N, n_sig, n_f)
        env = (H.real ** 2 + H.imag ** 2).sum(axis=2)[:, self._sig_out, :] * self._w2psd[None]
        with np.errstate(invalid="ignore"):
            var, _ = psd_variance(self._f, coh, env, self._lin_hi, self._band_lo, self._tail_to)
        return np.sqrt(var).T

    def _track_direct(self, K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv, M=None):
        """Direct solve at every frequency, one design (rigid-body modes); ``M`` default the model's."""
        out = second_order_response(self._s, self.model.M if M is None else M, K, C, Ku, Cu, Cq, Cv, Ca, Du, Dv,
                                    solve=_solve_each)                          # (n_f, n_out, 4)
        return np.moveaxis(out, 0, -1)
