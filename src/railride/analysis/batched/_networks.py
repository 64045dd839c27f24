"""The batched engines for vehicles with suspension networks.

With internal element coordinates (:mod:`railride.vehicle.networks`) the
matrices stay affine in each element parameter: a spring ``k`` enters ``K``,
a damper ``c`` enters ``C`` and an inerter ``b`` enters ``M``, each by a
fixed stamp. So a vehicle with networks is affine in the four longitudinal
coefficients and in any named constant, as long as the simplified network
keeps its structure (no coefficient of the design combined with another leaf
in series, e.g. ``series(spring(k_2x), spring(5e6))``, which is refused by a
check at a third design). But ``M`` may be singular (massless nodes) and is
not diagonal (an inerter between two bodies), so the batched realization is
the descriptor realization of :func:`railride.vehicle.networks.descriptor_realization`
written for a stack of designs (:func:`network_realization`): the partition
of the coordinates (with inertance / massless with damping / spring-only) is
that of the structure, the same for every design; a design for which it is
not regular (a zero damper leaves a massless node undamped, a zero inertance
leaves a node without mass) is flagged and the engines solve it directly
(``K + s C + s^2 M``, regular there).

The engines (:mod:`railride.analysis.batched.evaluator`) use it as follows: the sine
engine solves ``K + s C + s^2 M`` with the designs' ``M``; the grid engine
takes the modal form of the batched realization; the residue engine
(:class:`NetworkResidueEvaluator`) takes its poles and residues in one
eigendecomposition per design (no symmetry blocks), falling back to the grid
engine design by design as for today's model.
"""

from __future__ import annotations

import numpy as np

from ..._errors import ModelError, ParameterError
from ..._lti import system_scale
from ...vehicle.linear_model import LinearModel
from ..._lti import inverse_each
from ._linalg import solve_each

__all__ = ["network_parts", "network_realization", "realize", "network_blocks", "block_parts", "block_modes", "Partition"]


#: Affinity check of a network vehicle: the affine matrices at a third design
#: agree with the model built there to this relative tolerance (stamps are
#: exact sums, so the residue is roundoff of the differencing). [-]
_AFFINE_RTOL = 1e-9

#: A design's massless-node damping matrix above this condition number is not
#: regular (the rule of :func:`railride.vehicle.networks.descriptor_realization`). [-]
_DAMPING_COND = 1e12


class Partition:
    """The coordinates of a network vehicle by what they carry (the same for every design).

    Parameters
    ----------
    mass_rows, damping_rows : numpy.ndarray
        Boolean (n,): the rows of ``M`` and ``C`` that some design makes non-zero.

    Attributes
    ----------
    static, rest : numpy.ndarray
        Spring-only junctions (condensed statically) and the others (indices).
    massive, damped : numpy.ndarray
        Of :attr:`rest`: the coordinates with inertance, the massless ones with damping.
    n_states : int
        ``2 len(massive) + len(damped)``.
    """

    def __init__(self, mass_rows, damping_rows):
        massless, undamped = ~np.asarray(mass_rows), ~np.asarray(damping_rows)
        self.static = np.flatnonzero(massless & undamped)
        self.rest = np.flatnonzero(~(massless & undamped))
        ml = massless[self.rest]
        self.massive, self.damped = np.flatnonzero(~ml), np.flatnonzero(ml)
        self.n_states = 2 * self.massive.size + self.damped.size


def network_parts(affine) -> None:
    """Fill an :class:`~railride.analysis.batched.affine.AffineHalfVehicle` of a vehicle with networks.

    The affine parts ``x = x0 + sum_i theta_i dx_i`` of ``M, K, C, K_u, C_u``
    and the output rows, differenced at the base design and at each
    coefficient doubled (or set to 1e6 where the base is zero), then checked
    at a third design (every coefficient x0.6, then +0.3 of the reference).

    Parameters
    ----------
    affine : AffineHalfVehicle
        With ``params``, ``formulation``, ``model_class`` and ``coefficients`` set.

    Raises
    ------
    ParameterError
        For a network that is not affine in a coefficient, or whose
        structure changes with it.
    """
    params, cls, form = affine.params, affine.model_class, affine.formulation
    names = affine.coefficients
    base = np.array([_get(params, c) for c in names], dtype=float)
    affine.base = base
    ref = np.where(base > 0, base, 1e6)
    step = np.where(base > 0, base, 1e6)           # probe at base + step: 2 base, or 1e6 from zero
    m0 = cls(params, form)
    if not isinstance(m0, LinearModel):
        raise ParameterError(f"model_class: expected a LinearModel class such as HalfVehicle, got "
                             f"{getattr(cls, '__name__', type(cls).__name__)}")
    probes = [cls(affine.parameters(base + step[i] * np.eye(len(names))[i]), form) for i in range(len(names))]
    for c, m in zip(names, probes):
        if m.dofs != m0.dofs or m.outputs != m0.outputs:
            raise ParameterError(f"networks: the network structure changes with {c} (coordinates "
                                 f"{len(m0.dofs)} -> {len(m.dofs)}); expected a vehicle whose networks keep "
                                 f"their nodes when {c} varies (give {c} a non-zero base value)")
    affine.outputs = m0.outputs
    affine.dofs, affine.inputs, affine.track_inputs = m0.dofs, m0.inputs, m0.track_inputs
    affine.track_columns = [m0.inputs.index(u) for u in m0.track_inputs]
    affine._geometry = m0
    affine.M = np.array(m0.M)
    affine.m_diag = np.diag(affine.M).copy()
    getters = {"M": lambda m: m.M, "K": lambda m: m.K, "C": lambda m: m.C, "K_u": lambda m: m.K_u,
               "C_u": lambda m: m.C_u}
    from .affine import OUTPUT_PARTS

    for i, key in enumerate(OUTPUT_PARTS):
        getters[key] = lambda m, i=i: m.output_matrices(m0.outputs)[i]
    affine.parts = {}
    for key, get in getters.items():
        xb = np.array(get(m0), dtype=float)
        dx = np.array([(np.array(get(m), dtype=float) - xb) / st for m, st in zip(probes, step)])
        affine.parts[key] = (xb - np.tensordot(base, dx, axes=(0, 0)), dx)
    affine._out_index = {o: i for i, o in enumerate(affine.outputs)}
    affine.partition = Partition(_rows(affine.parts["M"]), _rows(affine.parts["C"]))
    third = 0.6 * base + 0.3 * ref
    m3 = cls(affine.parameters(third), form)
    for key, get in getters.items():
        a, b = affine.combine(affine.parts[key], third[None])[0], np.array(get(m3), dtype=float)
        scale = max(np.abs(b).max(), np.abs(affine.parts[key][0]).max(), 1e-300)
        if m3.dofs != m0.dofs or not np.allclose(a, b, rtol=_AFFINE_RTOL, atol=_AFFINE_RTOL * scale):
            raise ParameterError(
                f"networks: the vehicle is not affine in {', '.join(names)} ({key} differs at a third design); "
                f"expected each coefficient in one element of its network, not combined in series with another "
                f"element of the same kind (e.g. series(spring(k_2x), spring(5e6)))")


def _get(params, name):
    if hasattr(params, name) and not name.startswith("_"):
        return float(getattr(params, name))
    return float(params.networks.constants[name])


def _rows(parts):
    x0, dx = parts
    return np.any(x0 != 0, axis=1) | np.any(dx != 0, axis=(0, 2))


def _sub(x, rows, cols):
    return x[:, rows][:, :, cols]


def network_realization(affine, theta, K, C, K_u, C_u, C_q, C_v, C_a, D_u, D_v):
    """The displacement-input realizations of a stack of network designs.

    :func:`railride.vehicle.networks.descriptor_realization` for every
    design at once, on the partition of :attr:`AffineHalfVehicle.partition`.

    Parameters
    ----------
    affine : AffineHalfVehicle
        A vehicle with networks.
    theta : numpy.ndarray
        Designs, shape (N, n_coefficients). [SI]
    K, C : numpy.ndarray
        Stiffness and damping of the designs, shape (N, n, n). [N/m, N s/m]
    K_u, C_u : numpy.ndarray
        Input stiffness and damping, shape (N, n, k).
    C_q, C_v, C_a : numpy.ndarray
        Output rows, shape (N, p, n).
    D_u, D_v : numpy.ndarray
        Output feedthrough, shape (N, p, k).

    Returns
    -------
    A, B, C_s, D, E : numpy.ndarray
        ``x' = A x + B u``, ``y = C_s x + D u + E u'``, batched.
    ok : numpy.ndarray
        Boolean (N,): the realization is regular for the design (elsewhere
        the arrays hold finite placeholders; solve the design directly).
    """
    return realize(affine.partition, affine.mass(theta), K, C, K_u, C_u, C_q, C_v, C_a, D_u, D_v)


def realize(part, M, K, C, K_u, C_u, C_q, C_v, C_a, D_u, D_v):
    """:func:`network_realization` on a given :class:`Partition` and mass matrices ``M`` (N, n, n)."""
    N = K.shape[0]
    ok = np.ones(N, dtype=bool)
    j0, rest = part.static, part.rest
    if np.any(C_a[:, :, j0] != 0) or np.any(C_a[:, :, rest[part.damped]] != 0):
        raise ModelError("output: the acceleration of a massless junction is not available")
    if j0.size:
        R = solve_each(_sub(K, j0, j0), np.concatenate([-_sub(K, j0, rest), K_u[:, j0]], axis=2))
        good = np.isfinite(R).all(axis=(1, 2))
        ok &= good
        R = np.where(good[:, None, None], R, 0.0)
        Rq, Ru = R[:, :, :rest.size], R[:, :, rest.size:]
        Kr0 = _sub(K, rest, j0)
        K_u = K_u[:, rest] - Kr0 @ Ru
        K = _sub(K, rest, rest) + Kr0 @ Rq
        M, C, C_u = _sub(M, rest, rest), _sub(C, rest, rest), C_u[:, rest]
        D_u = D_u + C_q[:, :, j0] @ Ru
        D_v = D_v + C_v[:, :, j0] @ Ru
        C_q = C_q[:, :, rest] + C_q[:, :, j0] @ Rq
        C_v = C_v[:, :, rest] + C_v[:, :, j0] @ Rq
        C_a = C_a[:, :, rest]
    I, J = part.massive, part.damped
    nI, nJ, k = I.size, J.size, K_u.shape[2]
    MI = _sub(M, I, I)
    if N > 1 and np.array_equal(MI, np.broadcast_to(MI[:1], MI.shape)):   # one mass matrix (no inertance varies)
        Minv = np.broadcast_to(solve_each(MI[:1], np.eye(nI)[None]), MI.shape)
    else:
        Minv = solve_each(MI, np.broadcast_to(np.eye(nI), (N, nI, nI)))
    good = np.isfinite(Minv).all(axis=(1, 2))
    ok &= good
    Minv = np.where(good[:, None, None], Minv, 0.0)
    if nJ:
        CJ = _sub(C, J, J)
        with np.errstate(divide="ignore", invalid="ignore"):
            # one massless damped node: cond = 1 for a finite non-zero damping (no SVD per design)
            good = (np.isfinite(CJ[:, 0, 0]) & (CJ[:, 0, 0] != 0) if nJ == 1
                    else np.linalg.cond(CJ) <= _DAMPING_COND)
        ok &= good
        CJ = np.where(good[:, None, None], CJ, np.eye(nJ))
        rhs = np.concatenate([_sub(C, J, I), _sub(K, J, I), _sub(K, J, J), K_u[:, J], C_u[:, J]], axis=2)
        # one node: the reciprocal times the rows, as LAPACK's solve computes it (bit for bit)
        X = rhs * (1.0 / CJ) if nJ == 1 else np.linalg.solve(CJ, rhs)
    else:
        X = np.zeros((N, 0, 2 * nI + 2 * k))
    XC, XK, XKJ, XKu, XCu = np.split(X, np.cumsum([nI, nI, nJ, k]), axis=2)
    C_IJ = _sub(C, I, J)
    Ce = _sub(C, I, I) - C_IJ @ XC
    Ke = _sub(K, I, I) - C_IJ @ XK
    Kr = _sub(K, I, J) - C_IJ @ XKJ
    Kue = K_u[:, I] - C_IJ @ XKu
    Cue = C_u[:, I] - C_IJ @ XCu
    P = Minv @ Cue                                  # q' = w + P u
    G = XCu                                         # r = s + G u
    A = np.zeros((N, 2 * nI + nJ, 2 * nI + nJ))
    A[:, :nI, nI:2 * nI] = np.eye(nI)
    A[:, nI:2 * nI, :nI] = -Minv @ Ke
    A[:, nI:2 * nI, nI:2 * nI] = -Minv @ Ce
    A[:, nI:2 * nI, 2 * nI:] = -Minv @ Kr
    A[:, 2 * nI:, :nI] = -XK
    A[:, 2 * nI:, nI:2 * nI] = -XC
    A[:, 2 * nI:, 2 * nI:] = -XKJ
    B = np.concatenate([P, Minv @ (Kue - Ce @ P - Kr @ G), XKu - XC @ P - XKJ @ G], axis=1)
    CqI, CqJ, CvI, CvJ, CaI = C_q[:, :, I], C_q[:, :, J], C_v[:, :, I], C_v[:, :, J], C_a[:, :, I]
    Cs = np.concatenate([CqI, CvI, CqJ], axis=2) + CvJ @ A[:, 2 * nI:] + CaI @ A[:, nI:2 * nI]
    D = CqJ @ G + CvI @ P + CvJ @ B[:, 2 * nI:] + CaI @ B[:, nI:2 * nI] + D_u
    E = CvJ @ G + CaI @ P + D_v
    return A, B, Cs, D, E, ok


def network_blocks(affine):
    """The symmetry blocks of a network vehicle and their affine parts and partitions.

    The orthogonal ``Q`` of :func:`railride.analysis.batched.affine._commutant_blocks`
    on the affine parts of ``M``, ``K`` and ``C`` (no mass normalisation: M
    may be singular), so ``Q' M Q``, ``Q' K Q`` and ``Q' C Q`` are block
    diagonal for every design; each block's columns are re-based on its
    massive, massless-damped and spring-only coordinates, so that its massless
    rows are exactly zero and it gets its own :class:`Partition`.

    Returns
    -------
    list of (slice, Partition)
        The blocks (columns of ``Q``) and their partitions.
    Q : numpy.ndarray
        Shape (n, n).
    """
    from .affine import _commutant_blocks

    n = affine.M.shape[0]
    # the indicators of the massless damped and the spring-only coordinates join the set, so that
    # Q never mixes a massless coordinate with a massive one (each block's partition stays exact)
    massless, undamped = ~_rows(affine.parts["M"]), ~_rows(affine.parts["C"])
    marks = [(np.diag((massless & ~undamped).astype(float)), np.zeros((0, n, n))),
             (np.diag((massless & undamped).astype(float)), np.zeros((0, n, n)))]
    Q, blocks = _commutant_blocks(np.eye(n), affine.parts["M"], affine.parts["K"], affine.parts["C"], *marks)
    # each block's span is invariant under the indicators (whole eigenspaces of an element of the
    # commutant); a basis of it may still mix them where eigenvalues nearly coincide: re-basis each
    # block on its massive, massless-damped and spring-only parts (orthonormal, the same span)
    kinds = [~massless, massless & ~undamped, massless & undamped]
    cols = []
    for blk in blocks:
        Qb, parts = Q[:, blk], []
        for sel in kinds:
            U, sv, _ = np.linalg.svd(np.where(sel[:, None], Qb, 0.0), full_matrices=False)
            U = U[:, sv > 0.5]                        # projections of an invariant span: sv 1 or 0
            U[~sel] = 0.0                             # exactly (LAPACK leaves ~1e-30 there)
            parts.append(U)
        Ub = np.hstack(parts)
        if Ub.shape[1] != Qb.shape[1]:               # not invariant after all: one block, unrotated
            return [(slice(0, n), affine.partition)], np.eye(n)
        cols.append(Ub)
    Q = np.hstack(cols)
    out = []
    for blk in blocks:
        rows = {}
        for key in ("M", "C"):
            rows[key] = _rows(_rotate(affine.parts[key], Q, blk))
        out.append((blk, Partition(rows["M"], rows["C"])))
    return out, Q


def _rotate(parts, Q, blk):
    """``(Q_b' x0 Q_b, Q_b' dx Q_b)``.

    No roundoff to clean where it matters: a massless column of ``Q`` is
    supported on massless coordinates only (:func:`network_blocks`), whose
    rows and columns of ``M`` are exactly zero, so the block's massless rows
    are exactly zero too (likewise ``C`` of the spring-only ones).
    """
    x0, dx = parts
    Qb = Q[:, blk]
    return Qb.T @ x0 @ Qb, np.einsum("ij,kjl,lm->kim", Qb.T, dx, Qb)


def block_parts(evaluator):
    """Affine parts ``(x0, dx)`` of every block: ``(K, C, K_u, C_u, C_q, C_v, C_a, M)`` rotated.

    Inputs on the track columns, outputs the evaluator's; the order of the
    first seven is that of the residue engine's blocks
    (:meth:`railride.analysis.batched.residue.ResidueEvaluator._block_parts`).
    """
    m = evaluator.model
    blocks, Q = network_blocks(m)
    sel = [m.output_index(o) for o in evaluator.outputs]
    v = m.track_columns
    out = []
    for blk, _ in blocks:
        Qb = Q[:, blk]

        def rotated(key, f):                   # rotated input / output columns
            x0, dx = m.parts[key]
            return f(x0), np.array([f(d) for d in dx])
        K, C, M = (_rotate(m.parts[k], Q, blk) for k in ("K", "C", "M"))
        Ku, Cu = (rotated(k, lambda x, Qb=Qb: Qb.T @ x[:, v]) for k in ("K_u", "C_u"))
        Cq, Cv, Ca = (rotated(k, lambda x, Qb=Qb: x[sel] @ Qb) for k in ("C_q", "C_v", "C_a"))
        out.append(tuple((np.ascontiguousarray(a), np.ascontiguousarray(b)) for a, b in
                         (K, C, Ku, Cu, Cq, Cv, Ca, M)))
    return out, [p for _, p in blocks]


def block_modes(evaluator, theta, b):
    """Poles and residues of block ``b`` for a stack of network designs (the residue engine).

    The block's realization (:func:`realize`) and one eigendecomposition per
    design; ``V^-1`` by a batched inverse. A design whose realization is not
    regular gets ``|V^-1| = inf`` (so the residue engine sends it to the grid
    engine, which solves it directly).

    Parameters
    ----------
    evaluator : NetworkResidueEvaluator
        The evaluator (its blocks and outputs).
    theta : numpy.ndarray
        Designs, shape (N, n_coefficients). [SI]
    b : int
        The block.

    Returns
    -------
    tuple
        ``(index, lambda, R, |V|_F^2, |V^-1|_F^2, D, E, scale)`` as
        :meth:`railride.analysis.batched.residue.ResidueEvaluator._block_modes`.
    """
    theta = np.asarray(theta, dtype=float)
    parts = evaluator._block_parts()[b]
    n = theta.shape[0]
    # a part no coefficient changes (M without a named inertance) is its base, broadcast
    K, C, Ku, Cu, Cq, Cv, Ca, M = (x0[None] + np.tensordot(theta, dx, axes=(1, 0)) if np.any(dx)
                                   else np.broadcast_to(x0, (n,) + x0.shape) for x0, dx in parts)
    zero = np.zeros((n, Cq.shape[1], Ku.shape[2]))
    A, B, Cs, D, E, ok = realize(evaluator._partitions[b], M, K, C, Ku, Cu, Cq, Cv, Ca, zero, zero)
    lam, V = np.linalg.eig(A)
    Vi = inverse_each(V)
    with np.errstate(over="ignore", invalid="ignore"):
        nvi = np.einsum("gij,gij->g", Vi, Vi.conj()).real
    nvi = np.where(ok, nvi, np.inf)
    if not np.isfinite(nvi).all():                                   # a singular V: NaN rows
        Vi = np.nan_to_num(Vi)
    VB = np.swapaxes(Vi @ B, 1, 2)                                   # (N, k, m)
    CV = Cs @ V
    nv = np.full(theta.shape[0], float(A.shape[1]))
    return (np.arange(theta.shape[0]), lam, CV[:, :, None, :] * VB[:, None, :, :], nv, nvi, D, E,
            system_scale(A))

