"""Exact variance of a coherent four-wheel response to a rational track spectrum
by residues (no frequency grid).
"""

from __future__ import annotations
import numpy as np
from ..._errors import ModelError, ParameterError
from ..._validate import complex_array, real_array
from ..._lti import PartialFractions

#: The building blocks (residue_terms, branch_residues, filter_fractions, weighting_fractions,
#: weighting_gain, conjugate_closed) are the residue engine's (analysis/batched/residue.py), not exported.
__all__ = ['residue_variance']



def weighting_gain(name, frequency_hz) -> np.ndarray:
    """Gain ``|W(j 2 pi f)|`` of the weighting ``name``.

    Parameters
    ----------
    name : str
        Weighting name.
    frequency_hz : array_like
        Frequencies. [Hz]

    Returns
    -------
    numpy.ndarray
        Gains, shape of ``frequency_hz``. [-]
    """
    from ...comfort.filters import weighting_response

    return np.abs(np.asarray(weighting_response(name, frequency_hz), dtype=complex))



# ------------------------------------------------------ residue machinery
def weighting_fractions(name) -> PartialFractions:
    """The weighting ``name`` (:func:`railride.comfort.filters.analog_sections`) in partial fractions.

    Parameters
    ----------
    name : str
        Weighting name.

    Returns
    -------
    PartialFractions
        Raises ModelError for repeated poles.
    """
    from ...comfort.filters import analog_sections

    return PartialFractions.from_sections([(sec.b, sec.a) for sec in analog_sections(name)],
                                           f"weighting {name!r}")



def filter_fractions(spectrum, speed_kmh) -> PartialFractions:
    """The track's shaping filter from white noise to ``z_track`` (relative degree 2).

    ``G(s) = C A B / det(s I - A)`` for the 2-state filter of
    :meth:`railride.track.TrackSpectrum.shaping_filter` with ``C B = 0``.

    Parameters
    ----------
    spectrum : TrackSpectrum
        A rational spectrum.
    speed_kmh : float
        Speed, > 0. [km/h]

    Returns
    -------
    PartialFractions
    """
    A, B, C, _ = spectrum.shaping_matrices(speed_kmh)
    c = C[0]
    if A.shape != (2, 2) or abs(float(c @ B[:, 0])) > 1e-12 * np.abs(c).max() * np.abs(B).max():
        raise ModelError(f"track {spectrum.name!r}: expected a 2-state shaping filter of relative "
                         f"degree 2 (C B = 0)")
    gain = float(c @ A @ B[:, 0])
    den = np.array([1.0, -np.trace(A), np.linalg.det(A)])
    return PartialFractions.from_sections([(np.array([gain]), den)], f"track {spectrum.name!r} filter")



def _lag_groups(tau):
    """The wheel pairs ``a <= b`` (delays sorted) grouped by their lag ``tau_b - tau_a``.

    Returns ``(lags, weight)``: the distinct lags, shape (D,), ``lags[0] =
    0``, and ``weight`` (D, n, n) with ``weight[d, a, b]`` the pair's
    multiplicity (1 for ``a = b``, 2 otherwise) where its lag is ``lags[d]``.
    Lags that differ by roundoff only (4 eps of the largest delay) share one
    group (their mean); ``e^(lambda d)`` then changes by ``|lambda| 4 eps
    tau``, far below the roundoff of the variance.
    """
    n = tau.size
    order = np.argsort(tau, kind="stable")
    tol = 4 * np.finfo(float).eps * max(float(np.abs(tau).max()), 1e-300)
    lags, members = [0.0], [[]]
    for a_pos, a in enumerate(order):
        for b in order[a_pos:]:
            d = float(tau[b] - tau[a])
            w = 1.0 if a == b else 2.0
            for g, lag in enumerate(lags):
                if abs(d - lag) <= tol:
                    members[g].append((a, b, w, d))
                    break
            else:
                lags.append(d)
                members.append([(a, b, w, d)])
    weight = np.zeros((len(lags), n, n))
    for g, mem in enumerate(members):
        for a, b, w, _ in mem:
            weight[g, a, b] = w
        if g:
            lags[g] = float(np.mean([d for *_, d in mem]))
    return np.array(lags), weight



def conjugate_closed(fractions) -> bool:
    """True if the poles of ``fractions`` come in exactly conjugate pairs with conjugate residues.

    Parameters
    ----------
    fractions : PartialFractions
        Poles and residues.

    Returns
    -------
    bool
        Conjugate pairs with conjugate residues (relative 1e-12), real
        poles with real residues.
    """
    p, c = fractions.poles, fractions.residues
    scale = max(float(np.abs(c).max()), 1e-300) if c.size else 1.0
    for k in range(p.size):
        partner = np.flatnonzero(p == np.conj(p[k]))
        if partner.size != 1 or abs(c[partner[0]] - np.conj(c[k])) > 1e-12 * scale:
            return False
    return True



def residue_terms(poles, residues, delays, conjugate=False):
    """Variance by residues and the sum of the magnitudes of its terms.

    See :func:`residue_variance`; returns ``(variance, bound)``, both shape
    (N,), where ``bound = sum_kl (sum_i |r_ik|)(sum_j |r_jl|) / |lambda_k +
    lambda_l|`` bounds every term (the roundoff of the variance is about
    ``eps`` times it).

    With ``conjugate=True`` the caller guarantees that every design's poles
    are closed under conjugation (complex poles in exactly conjugate pairs,
    as LAPACK returns the eigenvalues of a real matrix) with conjugate
    residues (to roundoff). The term of pole ``conj(lambda_k)`` is then the
    conjugate of that of ``lambda_k``: the outer sum runs over the poles
    with ``Im >= 0`` only, those with ``Im > 0`` counted twice (real part),
    which halves the work; the inner sum (``T_j(-lambda_k)``) still runs
    over all poles.

    Parameters
    ----------
    poles : array_like
        Shape (N, L). [1/s]
    residues : array_like
        Shape (N, n_wheels, L).
    delays : array_like
        Wheel delays, shape (n_wheels,). [s]
    conjugate : bool
        The poles are closed under conjugation (see above).

    Returns
    -------
    variance, bound : numpy.ndarray
        Shape (N,).
    """
    lam = np.asarray(poles, dtype=complex)
    r = np.asarray(residues, dtype=complex)
    tau = np.asarray(delays, dtype=float)
    lags, weight = _lag_groups(tau)
    if not conjugate:
        return _residue_sum(lam, r, lam, r, np.ones(lam.shape), lags, weight)
    lower = lam.imag < 0
    order = np.argsort(lower, axis=1, kind="stable")                          # Im >= 0 first
    n_half = (~lower).sum(axis=1)
    var, bound = np.empty(lam.shape[0]), np.empty(lam.shape[0])
    # designs with many real poles (overdamped modes) have more poles with Im >= 0: group the
    # designs by that count so that none pays for another's
    for k in sorted(set(n_half.tolist())):          # (np.unique would import numpy.ma: ~10 ms)
        idx = np.flatnonzero(n_half == k)
        sub = order[idx, :k]
        lam_i, r_i = lam[idx], r[idx]
        lam_k = np.take_along_axis(lam_i, sub, axis=1)                        # (G, K)
        r_k = np.take_along_axis(r_i, sub[:, None, :], axis=2)                # (G, n, K)
        mult = np.where(lam_k.imag > 0, 2.0, 1.0)
        var[idx], bound[idx] = _residue_sum(lam_i, r_i, lam_k, r_k, mult, lags, weight)
    return var, bound



def _residue_sum(lam, r, lam_k, r_k, mult, lags, weight):
    """:func:`residue_terms` over the outer poles ``lam_k`` (multiplicities ``mult``)."""
    inv = 1.0 / (lam_k[:, :, None] + lam[:, None, :])                         # (N, K, L)
    Q = r @ np.swapaxes(inv, 1, 2)                                            # (N, n, K); T_j(-lambda_k) = -Q
    # sum over the wheel pairs of each lag first, then one exponential per lag and pole
    total = np.zeros(lam_k.shape, dtype=complex)
    for g in range(lags.size):
        acc = np.zeros(lam_k.shape, dtype=complex)
        for a, b in zip(*np.nonzero(weight[g])):
            prod = r_k[:, a] * Q[:, b]
            acc += prod if weight[g, a, b] == 1.0 else weight[g, a, b] * prod
        if g == 0:
            total += acc                                                       # lag 0: e^0 = 1
        else:
            with np.errstate(under="ignore"):
                total += np.exp(lam_k * lags[g]) * acc
    var = -(total.real * mult).sum(axis=1)
    ra = np.abs(r).sum(axis=1)                                                # (N, L)
    ra_k = np.abs(r_k).sum(axis=1) * mult                                     # (N, K)
    bound = np.einsum("nk,nk->n", ra_k, (np.abs(inv) @ ra[:, :, None])[:, :, 0])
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
    return residue_terms(lam, r, tau)[0]



def branch_residues(lam, rho, D, E, filt, wt):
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
