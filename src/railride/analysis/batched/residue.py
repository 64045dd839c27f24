"""The residue engine of the batched track case: :class:`ResidueEvaluator`."""

from __future__ import annotations
import math
import numpy as np
from ..._lti import NULL_RTOL, marginal_modes, null_space, second_order_realization, system_scale
from ._linalg import exceeds as _exceeds, modal_inputs as _modal_inputs
from .evaluator import ResponseEvaluator
from .grid import GridEvaluator
from .partial_fractions import branch_residues, residue_terms

__all__ = ['ResidueEvaluator']


#: Residue engine: the rigid-body directions are the null space of the
#: mass-normalised ``[K~; C~]`` (each scaled to unit largest entry) by the one
#: test :func:`railride._lti.null_space`, tolerance :data:`railride._lti.NULL_RTOL`.
_RIGID_TOL = NULL_RTOL


#: Residue engine: a pole the classifier :func:`railride._lti.marginal_modes`
#: calls marginal is dropped if its residues are below
#: ``_MARGINAL_RESIDUE`` of the largest, else the design falls back.

_MARGINAL_RESIDUE = 1e-10


#: Residue engine: a block whose output columns are below this fraction of
#: the output row's largest entry is not seen by that output (roundoff of
#: the block rotation; see ``ResponseEvaluator._seen_blocks``). [-]
_UNSEEN_TOL = 1e-12


#: Residue engine: designs per chunk.
_RESIDUE_CHUNK = 1024


class ResidueEvaluator(ResponseEvaluator):
    """The residue engine of the track case: exact variances without a grid.

    See :mod:`railride.analysis.batched` (``method="residue"``); a design
    whose residues are not accurate falls back to the grid engine,
    :meth:`grid_engine` (a :class:`~railride.analysis.batched.grid.GridEvaluator`
    of the same signals, case, model and ``cond_limit``, built on first
    use). Built by :class:`~railride.analysis.batched.evaluator.ResponseEvaluator`
    for a :class:`~railride.analysis.cases.TrackCase` with a rational
    spectrum (``method="residue"``, or ``"auto"``).
    """

    def _setup(self, frequency_hz):
        from ...track.spectra import speed_ms

        case = self.case
        self.delays = np.asarray(self.model.wheel_offsets() / speed_ms(case.speed_kmh), dtype=float)
        self._grid = None
        self._filter, self._fractions, self._conjugate = self._residue_setup
        self.method = "residue"

    def grid_engine(self) -> GridEvaluator:
        """The grid engine the designs fall back to, built on first use.

        Returns
        -------
        GridEvaluator
            The ``"frequency"`` engine of the same signals, case, model and
            ``cond_limit`` (its grid: that of the base design).
        """
        if self._grid is None:
            self._grid = GridEvaluator(self.signals, self.case, self.model, cond_limit=self.cond_limit)
        return self._grid

    @property
    def frequency_hz(self) -> np.ndarray:
        """The grid of the fallback engine (:meth:`grid_engine`). [Hz]"""
        return self.grid_engine().frequency_hz

    def default_chunk(self) -> int:
        """Designs per chunk of :meth:`rms` when none is given."""
        return _RESIDUE_CHUNK

    def _rms_chunk(self, theta):
        return self._track_chunk_residue(theta)

    def _track_systems(self, theta, blocks=None):
        """Displacement-input realizations of the designs, block by block, rigid-body modes removed.

        In mass-normalised coordinates ``p = M^(1/2) q``, rotated by the
        model's :meth:`~railride.analysis.batched.affine.AffineHalfVehicle.modal_blocks`
        ``Q`` (``p = Q r``), ``K~`` and ``C~`` are block diagonal for every
        design: each block is an independent subsystem driven by the wheels,
        and the response is the sum of the blocks' (the symmetric vehicle:
        three blocks of 5, 2 and 2 degrees of freedom instead of one of 9).
        In each block the common right null space of ``K~`` and ``C~``
        (:func:`railride._lti.null_space` of ``[K~; C~]``, each scaled to unit
        largest entry) holds the
        rigid-body motions of zero longitudinal weights. Where it is also a
        left null space and the wheel forces do not act on it (both hold for
        the Lagrange assembly: every element with a coefficient > 0 sees no
        deflection there), its coordinate obeys ``xi'' = 0``:
        uncontrollable, zero in the stationary state. The rest, ``r = U
        eta`` with ``U`` the orthonormal complement, is exact with unit
        mass: ``eta'' + U'C~U eta' + U'K~U eta = U'Q'M^-1/2 (K_u u + C_u u')``.

        ``blocks`` (indices into the model's blocks; default: all) limits
        the realizations to those blocks (:meth:`_seen_blocks`).

        Yields
        ------
        index, A, B, Cs, D, E
            Designs of one block and one reduced order ``n`` and their state
            matrix (G, 2n, 2n), inputs (G, 2n, 4), outputs (G, n_out, 2n),
            and the block's share of the feedthrough D and of the improper
            term E (G, n_out, 4) for the four vertical wheels; the response
            of a design is ``H(s) = sum over its blocks of Cs (s - A)^-1 B + D
            + E s``, plus the direct terms of :meth:`_direct_terms`.
        """
        theta = np.asarray(theta, dtype=float)
        zero = np.zeros((theta.shape[0], len(self.outputs), len(self.model.track_columns)))
        every = self._block_parts()
        for b in (range(len(every)) if blocks is None else blocks):
            parts = every[b]
            Kt, Ct, Kut, Cut, Cqt, Cvt, Cat = (x0[None] + np.tensordot(theta, dx, axes=(1, 0))
                                               for x0, dx in parts)
            yield from self._block_systems(Kt, Ct, Kut, Cut, Cqt, Cvt, Cat, zero)

    def _block_parts(self):
        """The affine parts ``(x0, dx)`` of ``K~, C~, K~_u, C~_u, C~_q, C~_v, C~_a`` of every block.

        Rotated once per evaluator (``x~ = hQ' x hQ`` etc., ``hQ = M^-1/2
        Q``): a design's block matrices are then ``x0 + sum_i theta_i dx_i``,
        the same affine combination as :meth:`AffineHalfVehicle.matrices`
        followed by the rotation, without the rotation per design.
        """
        if getattr(self, "_parts_cache", None) is None:
            m = self.model
            Q, blocks = m.modal_blocks()
            hQ = (1.0 / np.sqrt(m.m_diag))[:, None] * Q                 # q = M^-1/2 Q r
            sel = [m.output_index(o) for o in self.outputs]

            def rot(parts, f):
                x0, dx = parts
                return f(x0), np.array([f(d) for d in dx])

            K = rot(m.parts["K"], lambda x: hQ.T @ x @ hQ)
            C = rot(m.parts["C"], lambda x: hQ.T @ x @ hQ)
            v = m.track_columns
            Ku = rot(m.parts["K_u"], lambda x: hQ.T @ x[:, v])
            Cu = rot(m.parts["C_u"], lambda x: hQ.T @ x[:, v])
            Cq, Cv, Ca = (rot(m.parts[k], lambda x: x[sel] @ hQ) for k in ("C_q", "C_v", "C_a"))
            cache = []
            for blk in blocks:
                cache.append(((K[0][blk, blk], K[1][:, blk, blk]), (C[0][blk, blk], C[1][:, blk, blk]),
                              (Ku[0][blk], Ku[1][:, blk]), (Cu[0][blk], Cu[1][:, blk]),
                              (Cq[0][:, blk], Cq[1][:, :, blk]), (Cv[0][:, blk], Cv[1][:, :, blk]),
                              (Ca[0][:, blk], Ca[1][:, :, blk])))
            self._parts_cache = [tuple((np.ascontiguousarray(a), np.ascontiguousarray(b)) for a, b in c)
                                 for c in cache]
        return self._parts_cache

    def _seen_blocks(self):
        """Indices of the blocks of :meth:`_block_parts` that some output of the evaluator sees.

        A block contributes ``C~_s (s - A)^-1 B + D + E s`` with ``C~_s``,
        ``D`` and ``E`` linear in the block's columns of the output rows
        ``C~_q, C~_v, C~_a`` (:func:`railride._lti.second_order_realization`):
        where those columns are zero for every design (``x0`` and every
        ``dx_i``), the block adds nothing to any output and needs no
        eigendecomposition. By the model's symmetry such a column is zero
        exactly (e.g. the body's pitch does not see the bounce-like
        blocks); the rotation ``hQ`` leaves roundoff there (~1e-15 of the
        row), so "zero" means at most :data:`_UNSEEN_TOL` of the largest
        entry of the same output row and part over all blocks. A coupling of
        that size would change a variance by about that fraction (a cross
        term, linear in it), far below the residue engine's accuracy.
        """
        if getattr(self, "_seen_cache", None) is None:
            parts = self._block_parts()
            n_out = len(self.outputs)
            seen = np.zeros((len(parts), n_out), dtype=bool)
            for p in range(4, 7):                                    # C~_q, C~_v, C~_a
                mags = [np.maximum(np.abs(c[p][0]), np.abs(c[p][1]).max(axis=0)).max(axis=1)
                        for c in parts]                                # (n_out,) per block
                scale = np.max(mags, axis=0)
                for b, mag in enumerate(mags):
                    seen[b] |= mag > _UNSEEN_TOL * scale
            # no block seen (an output of feedthrough only): keep the first, as before
            self._seen_cache = [b for b in range(len(parts)) if seen[b].any()] or [0]
        return self._seen_cache

    def _constant_blocks(self):
        """Indices of the blocks of :meth:`_block_parts` that no design changes.

        A block is constant where every ``dx_i`` of its parts (``K~, C~,
        K~_u, C~_u`` and the output columns) is at most :data:`_UNSEEN_TOL`
        of the largest ``dx_i`` of the same part over all blocks (roundoff
        of the rotation; e.g. the body's bounce, which the longitudinal
        elements do not reach). Its eigendecomposition is done once per
        evaluator (:meth:`_block_modes`).
        """
        if getattr(self, "_constant_cache", None) is None:
            parts = self._block_parts()
            const = np.ones(len(parts), dtype=bool)
            for p in range(7):
                mags = [float(np.abs(c[p][1]).max()) if c[p][1].size else 0.0 for c in parts]
                const &= np.array(mags) <= _UNSEEN_TOL * max(mags)
            self._constant_cache = [b for b in range(len(parts)) if const[b]]
        return self._constant_cache

    def _block_modes(self, theta, blocks):
        """Modal form of the designs' blocks: ``(index, lambda, R, |V|_F^2, |V^-1|_F^2, D, E, scale)``.

        For each realization of :meth:`_track_systems` (designs ``index``
        of one block and reduced order, ``m`` states): the poles ``lambda``
        (G, m), the residues ``R = (C_s V)_o (V^-1 B)_(i, m)`` (G, n_out, 4,
        m) of ``C_s (s - A)^-1 B``, the squared Frobenius norms of ``V`` and
        ``V^-1``, the block's ``D``, ``E`` and the
        :func:`~railride._lti.system_scale` of its state matrix. A block of
        :meth:`_constant_blocks` is decomposed once (the base design) and
        broadcast to every design.
        """
        n = theta.shape[0]
        const = self._constant_blocks()
        if getattr(self, "_modes_cache", None) is None:
            self._modes_cache = {}
        for b in blocks:
            if b in const:
                if b not in self._modes_cache:
                    self._modes_cache[b] = [m[1:] for m in self._modes_of_block(self.model.base[None, :], b)]
                for arrays in self._modes_cache[b]:
                    yield (np.arange(n),) + tuple(np.broadcast_to(a, (n,) + a.shape[1:]) for a in arrays)
            else:
                yield from self._modes_of_block(theta, b)

    def _modes_of_block(self, theta, b):
        """The modal forms of block ``b`` for designs ``theta``: one per realization of :meth:`_track_systems`."""
        return [self._modes(*sys) for sys in self._track_systems(theta, [b])]

    @staticmethod
    def _modes(idx, A, B, Cs, Db, Eb):
        """:meth:`_block_modes` of one realization (one batched eigendecomposition)."""
        lb, V = np.linalg.eig(A)
        VB, nvi = _modal_inputs(A, B, lb, V)                                  # (G, 4, m), (G,)
        nv = np.full(idx.size, float(A.shape[1]))          # |V|_F^2: LAPACK's eigenvectors have unit 2-norm
        CV = Cs @ V                                                           # (G, n_out, m)
        return idx, lb, CV[:, :, None, :] * VB[:, None, :, :], nv, nvi, Db, Eb, system_scale(A)

    def _state_count(self, seen):
        """States of the seen blocks' realizations (the rows of the pole arrays)."""
        return 2 * sum(self._block_parts()[b][0][0].shape[0] for b in seen)

    def _direct_terms(self, theta):
        """The output's own feedthrough ``D_u`` and ``D_v`` (G, n_out, 4), vertical wheels."""
        m = self.model
        sel = [m.output_index(o) for o in self.outputs]
        Du, Dv = (m.combine(m.parts[k], np.asarray(theta, dtype=float), sel) for k in ("D_u", "D_v"))
        v = m.track_columns
        return Du[:, :, v], Dv[:, :, v]

    @staticmethod
    def _block_systems(Kt, Ct, Kut, Cut, Cqt, Cvt, Cat, zero):
        nk = np.abs(Kt).max(axis=(1, 2))
        nc = np.abs(Ct).max(axis=(1, 2))
        nk[nk == 0], nc[nc == 0] = 1.0, 1.0
        Kn, Cn = Kt / nk[:, None, None], Ct / nc[:, None, None]
        n_dof = Kt.shape[1]
        g = Kt.shape[0]
        # Cheap exclusion first: sigma_min([K; C]) >= sigma_min(K + C) / sqrt(2) (triangle
        # inequality), and for a symmetric K + C that is at least its smallest eigenvalue;
        # the null-space test's threshold is _RIGID_TOL sigma_max([K; C]) <= _RIGID_TOL 2 n
        # (entries at most 1). A Cholesky factor of K + C - 8 sqrt(2) n _RIGID_TOL I
        # (roundoff ~1e-15 against the margin) clears a design (sigma_min >= 4 n _RIGID_TOL:
        # no rigid direction). Designs it does not clear (zero weights, or an unsymmetric K,
        # C) get the null-space test, so the classification is the test's.
        S = Kn + Cn
        sym = np.abs(S - np.swapaxes(S, 1, 2)).max(axis=(1, 2)) <= 1e-14 * np.abs(S).max(axis=(1, 2))
        cleared = np.zeros(g, dtype=bool)
        shift = 8 * math.sqrt(2) * n_dof * _RIGID_TOL
        if sym.all():
            cleared = _exceeds(S, shift)
        elif sym.any():
            cleared[sym] = _exceeds(S[sym], shift)
        rigid = np.zeros(g, dtype=int)
        check = np.flatnonzero(~cleared)
        Vh = np.empty((g, n_dof, n_dof))
        if check.size:
            rigid[check], Vh[check] = null_space(np.concatenate([Kn[check], Cn[check]], axis=1), _RIGID_TOL)
        for i in np.flatnonzero(rigid):                     # is the deflation exact for this design?
            Un = Vh[i, n_dof - rigid[i]:]                     # (r, n), orthonormal rows
            ok = (np.abs(Un @ Kt[i]).max() <= 1e3 * _RIGID_TOL * nk[i]
                  and np.abs(Un @ Ct[i]).max() <= 1e3 * _RIGID_TOL * nc[i]
                  and np.abs(Un @ Kut[i]).max() <= 1e3 * _RIGID_TOL * max(np.abs(Kut[i]).max(), 1e-300)
                  and np.abs(Un @ Cut[i]).max() <= 1e3 * _RIGID_TOL * max(np.abs(Cut[i]).max(), 1e-300))
            if not ok:
                rigid[i] = 0                                  # keep it whole (the fallback handles it)
        for r in sorted(set(rigid.tolist())):           # (np.unique would import numpy.ma: ~10 ms)
            idx = np.flatnonzero(rigid == r)
            if r == n_dof:
                continue                                      # the whole block is rigid: no response
            if r == 0 and idx.size == g:                      # every design whole: no copies
                Kr, Cr, Kur, Cur, Cqr, Cvr, Car = Kt, Ct, Kut, Cut, Cqt, Cvt, Cat
            elif r == 0:
                Kr, Cr, Kur, Cur, Cqr, Cvr, Car = (x[idx] for x in (Kt, Ct, Kut, Cut, Cqt, Cvt, Cat))
            else:
                U = Vh[idx, :n_dof - r]                       # (G, n, n_dof): U' of the docstring
                Ut = np.swapaxes(U, 1, 2)
                Kr, Cr = U @ Kt[idx] @ Ut, U @ Ct[idx] @ Ut
                Kur, Cur = U @ Kut[idx], U @ Cut[idx]
                Cqr, Cvr, Car = Cqt[idx] @ Ut, Cvt[idx] @ Ut, Cat[idx] @ Ut
            # unit masses in eta: states eta and w = eta' - C~_u u
            z = zero if idx.size == g else zero[idx]
            A, B, Cs, D, E = second_order_realization(np.ones(Kr.shape[1]), Kr, Cr, Kur, Cur,
                                                      Cqr, Cvr, Car, z, z)
            yield idx, A, B, Cs, D, E

    def _track_chunk_residue(self, theta):
        """Exact variances by residues (:func:`residue_variance`), no grid.

        Per design ``H_i(s) = sum_m rho_im / (s - mu_m) + D_i + E_i s`` from
        one eigendecomposition per block of :meth:`_track_systems` that an
        output sees (:meth:`_seen_blocks`, :meth:`_block_modes`); the
        residues of ``T_i = W H_i G`` are ``rho_im W(mu_m) G(mu_m)`` at the
        plant poles, ``W(phi) H_i(phi) Res G`` at the filter poles and ``Res
        W H_i(nu) G(nu)`` at the weighting poles. A design falls back to the
        ``"frequency"`` engine if its eigenvectors are singular, a marginal
        pole carries residue, or ``eps cond(V) sum|terms|`` exceeds
        ``residue_rtol`` of its variance (``cond(V) = |V|_F |V^-1|_F`` of the
        block-diagonal eigenvector matrix); an unstable pole that carries
        residue gives ``inf``.
        """
        n = theta.shape[0]
        out = np.empty((self.n_signals, n))
        redo = np.zeros((self.n_signals, n), dtype=bool)
        eps = np.finfo(float).eps
        filt = self._filter
        n_out = len(self.outputs)
        D, E = self._direct_terms(theta)
        D, E = D.copy(), E.copy()
        seen = self._seen_blocks()
        size = self._state_count(seen)                               # states of the seen blocks
        lam = np.full((n, size), -1.0 + 0j)          # unused slots: a stable pole without residue
        nw = len(self.model.track_columns)
        rho = np.zeros((n, n_out, nw, size), dtype=complex)
        nv, nvi = np.zeros(n), np.zeros(n)
        scale = np.ones(n)                  # system_scale of the block-diagonal realization: max over blocks
        fill = np.zeros(n, dtype=int)
        for idx, lb, R, nv_b, nvi_b, Db, Eb, scale_b in self._block_modes(theta, seen):
            whole = idx.size == n                       # every design: slices, no fancy indexing
            at = slice(None) if whole else idx
            D[at] += Db
            E[at] += Eb
            m = lb.shape[1]
            nv[at] += nv_b
            nvi[at] += nvi_b
            scale[at] = np.maximum(scale[at], scale_b)
            f0 = fill[idx]
            if whole and (f0 == f0[0]).all():
                lam[:, f0[0]:f0[0] + m] = lb
                rho[:, :, :, f0[0]:f0[0] + m] = R
            else:
                cols = f0[:, None] + np.arange(m)[None, :]                    # (G, m)
                lam[idx[:, None], cols] = lb
                rho[idx[:, None, None, None], np.arange(n_out)[None, :, None, None],
                    np.arange(nw)[None, None, :, None], cols[:, None, None, :]] = R
            fill[at] += m
        with np.errstate(over="ignore", invalid="ignore"):
            cond = np.sqrt(nv * nvi)
        usable = np.isfinite(cond)
        # marginal poles (rigid-body modes the projection kept) are harmless
        # where they carry no residue; an unstable pole that does means no
        # stationary response (inf)
        marginal, unstable = marginal_modes(lam)                       # (N, L_p)
        lam = np.where(marginal | ~usable[:, None], -1.0, lam)               # any stable value: no residue
        for k, (o, w) in enumerate(self.signals):
            j = self.outputs.index(o)
            rj = np.where(usable[:, None, None], rho[:, j], 0.0)              # (N, 4, L_p)
            seen = np.abs(rj).max(axis=1) > _MARGINAL_RESIDUE * np.abs(rj).max(axis=(1, 2))[:, None]
            unbounded = np.any(unstable & seen, axis=1)
            ok = usable & ~np.any(marginal & seen, axis=1)
            rj = np.where(marginal[:, None, :], 0.0, rj)
            wt = self._fractions[w] if w else None
            poles, res = branch_residues(lam, rj, D[:, j], E[:, j], filt, wt)
            var, bound = residue_terms(poles, res, self.delays, self._conjugate[w])
            with np.errstate(invalid="ignore"):
                good = ok & np.isfinite(var) & (var > 0) & (eps * cond * bound <= self.residue_rtol * var)
                # an output the track does not reach at all (e.g. the force of a damper of zero
                # weight): every residue is exactly zero, and so is the variance
                good |= ok & (bound == 0) & (self.residue_rtol >= 0)
            out[k] = np.where(unbounded, np.inf, np.sqrt(np.where(good, var, 0.0)))
            redo[k] = ~good & ~unbounded
        designs = np.flatnonzero(redo.any(axis=0))
        if designs.size:
            grid = self.grid_engine()._rms_chunk(theta[designs])
            sub = redo[:, designs]
            out[:, designs] = np.where(sub, grid, out[:, designs])
        return out
