"""Batched linear algebra of the damper-design evaluator (:mod:`railride.analysis.batched.evaluator`).

Every function works on a stack of G designs at once (leading axis) and
never stops the batch at one bad design: a singular matrix gives NaN or
``inf`` for that design only, which the evaluator's checks then send to its
fallback. The state matrices are ``A = [[0, I], [-K, -C]]`` with unit
masses (mass-normalised coordinates).
"""

from __future__ import annotations

import numpy as np

from ..._lti import inverse_each

__all__ = ["exceeds", "modal_inputs", "solve_each", "symmetric_pair"]


def exceeds(S, shift):
    """Boolean mask (G,) of the designs whose symmetric ``S`` (G, n, n) has ``lambda_min(S) > shift``.

    Shown by a Cholesky factorisation of ``S - shift I``.

    Vectorised over the designs (one column step per degree of freedom; no
    LAPACK call, which would stop the batch at the first failure). The
    factorisation is backward stable: a success means ``lambda_min(S) >=
    shift - c n eps |S|`` with a small constant ``c``; a failure (or a
    design that is not positive definite) means only "not shown".
    """
    g, n = S.shape[:2]
    L = np.zeros_like(S)
    ok = np.ones(g, dtype=bool)
    for j in range(n):
        row = L[:, j, :j]
        d = S[:, j, j] - shift - np.einsum("gi,gi->g", row, row)
        ok &= d > 0
        ljj = np.sqrt(np.where(d > 0, d, 1.0))
        L[:, j, j] = ljj
        if j + 1 < n:
            L[:, j + 1:, j] = (S[:, j + 1:, j] - np.einsum("gki,gi->gk", L[:, j + 1:, :j], row)) / ljj[:, None]
    return ok


def symmetric_pair(K, C) -> bool:
    """True if every design's ``K`` and ``C`` (G, m, m) are symmetric to 1e-13 of their largest entry."""
    scale = np.maximum(np.abs(K).max(axis=(1, 2)), np.abs(C).max(axis=(1, 2)))
    asym = np.maximum(np.abs(K - np.swapaxes(K, 1, 2)).max(axis=(1, 2)),
                      np.abs(C - np.swapaxes(C, 1, 2)).max(axis=(1, 2)))
    return bool(np.all(asym <= 1e-13 * scale))


def modal_inputs(A, B, lam, V):
    """The modal input matrix ``(V^-1 B)^T`` and ``|V^-1|_F^2`` of ``A = [[0, I], [-K, -C]]``.

    Where ``K`` and ``C`` are symmetric (every design of the Lagrange
    assembly, mass-normalised), ``P(lambda) = lambda^2 + lambda C + K`` is
    symmetric, so with ``v_k = [x_k; lambda_k x_k]`` the left eigenvector is
    ``y_k = [(lambda_k + C) x_k; x_k]`` and row ``k`` of ``V^-1`` is
    ``y_k^T / d_k``, ``d_k = y_k^T v_k = x_k^T C x_k + 2 lambda_k x_k^T x_k``.
    So, without forming ``V^-1``, with ``Z`` the matrix of columns ``y_k``:
    ``(V^-1 B)^T = (B^T Z) / d`` and ``|V^-1|_F^2 = sum_k |y_k|^2 / |d_k|^2``.
    A (nearly) defective eigenvalue makes ``d_k`` (nearly) zero: the norm
    becomes huge or infinite and the caller's ``cond(V)`` estimate sends
    the design to its fallback. Unsymmetric blocks (formulation
    ``"paper"``) are inverted (:func:`inverse_each`).

    Returns
    -------
    VB : numpy.ndarray
        Shape (G, k, 2m) for ``B`` of shape (G, 2m, k); non-finite entries
        (a defective eigenvalue) replaced by finite ones.
    nvi : numpy.ndarray
        ``|V^-1|_F^2``, shape (G,); ``inf`` or ``nan`` for a defective eigenvalue.
    """
    m = A.shape[1] // 2
    K, C = -A[:, m:, :m], -A[:, m:, m:]
    if not symmetric_pair(K, C):
        Vi = inverse_each(V)
        with np.errstate(over="ignore", invalid="ignore"):
            nvi = np.einsum("gij,gij->g", Vi, Vi.conj()).real
        return np.swapaxes(np.nan_to_num(Vi) @ B, 1, 2), nvi
    X = V[:, :m, :]                                                   # (G, m, 2m)
    CX = C @ X
    Z = np.concatenate([CX + X * lam[:, None, :], X], axis=1)        # column k: y_k
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        d = np.einsum("gik,gik->gk", X, CX) + 2 * lam * np.einsum("gik,gik->gk", X, X)
        VB = (np.swapaxes(B, 1, 2) @ Z) / d[:, None, :]
        nvi = ((Z.real ** 2 + Z.imag ** 2).sum(axis=1) / (d.real ** 2 + d.imag ** 2)).sum(axis=1)
    return np.nan_to_num(VB), nvi


def solve_each(Z, B):
    """Batched solve; a singular system gives inf instead of stopping the batch."""
    try:
        return np.linalg.solve(Z, B)
    except np.linalg.LinAlgError:
        out = np.empty(np.broadcast_shapes(Z.shape[:-1], B.shape[:-2] + (Z.shape[-1],)) + B.shape[-1:],
                       dtype=np.result_type(Z, B))
        for i in range(Z.shape[0]):
            try:
                out[i] = np.linalg.solve(Z[i], B[i])
            except np.linalg.LinAlgError:
                out[i] = np.inf
        return out
