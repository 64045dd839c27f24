"""Exact variance of a coherent four-wheel response to a rational track spectrum
by residues (no frequency grid).
"""

from __future__ import annotations
import numpy as np
from .._errors import ModelError, ParameterError
from .._validate import complex_array, real_array
from .._lti import PartialFractions

__all__ = ['residue_variance']



def _weighting_gain(name, frequency_hz) -> np.ndarray:
    from ..comfort.filters import weighting_response

    return np.abs(np.asarray(weighting_response(name, frequency_hz), dtype=complex))



# ------------------------------------------------------ residue machinery
def _weighting_fractions(name) -> PartialFractions:
    """The weighting ``name`` (:func:`railride.comfort.filters.analog_sections`) in partial fractions."""
    from ..comfort.filters import analog_sections

    return PartialFractions.from_sections([(sec.b, sec.a) for sec in analog_sections(name)],
                                           f"weighting {name!r}")



def _filter_fractions(spectrum, speed_kmh) -> PartialFractions:
    """The track's shaping filter from white noise to ``z_track`` (relative degree 2).

    ``G(s) = C A B / det(s I - A)`` for the 2-state filter of
    :meth:`railride.track.TrackSpectrum.shaping_filter` with ``C B = 0``.
    """
    filt = spectrum.shaping_filter(speed_kmh)
    A, B, C = (np.asarray(m, float) for m in (filt.A, filt.B, filt.C))
    c = C[0]
    if A.shape != (2, 2) or abs(float(c @ B[:, 0])) > 1e-12 * np.abs(c).max() * np.abs(B).max():
        raise ModelError(f"track {spectrum.name!r}: expected a 2-state shaping filter of relative "
                         f"degree 2 (C B = 0)")
    gain = float(c @ A @ B[:, 0])
    den = np.array([1.0, -np.trace(A), np.linalg.det(A)])
    return PartialFractions.from_sections([(np.array([gain]), den)], f"track {spectrum.name!r} filter")



def _residue_terms(poles, residues, delays):
    """Variance by residues and the sum of the magnitudes of its terms.

    See :func:`residue_variance`; returns ``(variance, bound)``, both shape
    (N,), where ``bound = sum_kl (sum_i |r_ik|)(sum_j |r_jl|) / |lambda_k +
    lambda_l|`` bounds every term (the roundoff of the variance is about
    ``eps`` times it).
    """
    lam = np.asarray(poles, dtype=complex)
    r = np.asarray(residues, dtype=complex)
    tau = np.asarray(delays, dtype=float)
    inv = 1.0 / (lam[:, :, None] + lam[:, None, :])                           # (N, L, L)
    Q = np.einsum("njl,nkl->njk", r, inv)                                     # T_j(-lambda_k) = -Q
    order = np.argsort(tau, kind="stable")
    first, second, weight, lag = [], [], [], []
    for a_pos, a in enumerate(order):
        for b in order[a_pos:]:
            first.append(a)
            second.append(b)
            weight.append(1.0 if a == b else 2.0)
            lag.append(tau[b] - tau[a])
    lag = np.array(lag)
    with np.errstate(under="ignore"):
        decay = np.exp(lam[:, None, :] * lag[None, :, None])                  # (N, pairs, L)
    terms = -np.sum(r[:, first, :] * Q[:, second, :] * decay, axis=2)        # (N, pairs)
    var = terms.real @ np.array(weight)
    ra = np.abs(r).sum(axis=1)                                                # (N, L)
    bound = np.einsum("nk,nkl,nl->n", ra, np.abs(inv), ra)
    return var, bound



def residue_variance(poles, residues, delays) -> np.ndarray:
    """Variance of ``y = sum_i T_i(s) e^(-s tau_i) w`` by residues (no grid).

    ``w`` is unit-intensity white noise (``E[w(t) w(t+tau)] = delta(tau)``)
    and ``T_i(s) = sum_k r_ik / (s - lambda_k)`` is strictly proper and
    stable with simple poles. For ``d = tau_j - tau_i >= 0``, closing the
    contour in the left half-plane::

        R_ij = (1/2 pi) int T_i(jw) conj(T_j(jw)) e^(jwd) dw
             = - sum_k sum_l r_ik r_jl e^(lambda_k d) / (lambda_k + lambda_l)

    and ``var = sum_i R_ii + 2 Re sum_(i<j) R_ij``.

    Parameters
    ----------
    poles : array_like of complex
        ``lambda_k``, ``Re < 0``, shape (N, L). [1/s]
    residues : array_like of complex
        ``r_ik``, shape (N, n_wheels, L). [output unit / s^0.5]
    delays : array_like
        ``tau_i``, shape (n_wheels,). [s]

    Returns
    -------
    numpy.ndarray
        The variances, shape (N,). [output unit^2]

    Examples
    --------
    One first-order branch ``1/(s + 2)``: ``var = 1/(2 a) = 0.25``.

    >>> float(residue_variance([[-2.0]], [[[1.0]]], [0.0])[0])
    0.25
    """
    lam = complex_array("poles", poles)
    r = complex_array("residues", residues)
    tau = np.atleast_1d(real_array("delays", delays, finite=False, nonempty=False, unit="s"))
    if lam.ndim != 2 or r.ndim != 3 or r.shape[0] != lam.shape[0] or r.shape[2] != lam.shape[1] \
            or r.shape[1] != tau.size:
        raise ParameterError(f"residues: expected shape (N, {tau.size}, L) with poles (N, L), got "
                             f"residues {r.shape} and poles {lam.shape}")
    if not np.all(lam.real < 0):
        raise ParameterError(f"poles: expected Re(lambda) < 0 (stable), got {lam[lam.real >= 0][0]!r}")
    if not np.all(np.isfinite(tau)):
        raise ParameterError(f"delays: expected finite delays [s], got {tau!r}")
    return _residue_terms(lam, r, tau)[0]



def _branch_residues(lam, rho, D, E, filt, wt):
    """Poles and residues of ``T_i = W H_i G`` for each design and wheel.

    Parameters
    ----------
    lam : numpy.ndarray
        Plant poles ``mu_m``, shape (G, L_p). [1/s]
    rho : numpy.ndarray
        Plant residues of ``H_i``, shape (G, 4, L_p).
    D, E : numpy.ndarray
        Feedthrough and improper term of ``H_i``, shape (G, 4).
    filt, wt : PartialFractions
        Track shaping filter ``G`` and weighting ``W`` (None: ``W = 1``).

    Returns
    -------
    poles : numpy.ndarray
        Shape (G, L), ``L = L_p + 2 + n_w``. [1/s]
    residues : numpy.ndarray
        Shape (G, 4, L).
    """
    g = lam.shape[0]

    def H(z):                                                # H_i at points z (G, P) -> (G, 4, P)
        return np.einsum("gim,gmp->gip", rho, 1.0 / (z[:, None, :] - lam[:, :, None])) \
            + D[:, :, None] + E[:, :, None] * z[:, None, :]

    # a pole of W or G on a plant pole gives inf/nan: the caller's accuracy
    # test then sends that design to the grid engine
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        gain = filt(lam) * (wt(lam) if wt is not None else 1.0)
        parts = [rho * gain[:, None, :]]
        phi = np.broadcast_to(filt.poles, (g, filt.poles.size))
        wphi = wt(filt.poles) if wt is not None else 1.0
        parts.append(H(phi) * (filt.residues * wphi)[None, None, :])
        poles = [lam, phi]
        if wt is not None and wt.poles.size:
            nu = np.broadcast_to(wt.poles, (g, wt.poles.size))
            parts.append(H(nu) * (wt.residues * filt(wt.poles))[None, None, :])
            poles.append(nu)
    return np.concatenate(poles, axis=1), np.concatenate(parts, axis=2)
