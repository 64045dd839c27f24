"""State-space helpers every layer shares: realizations and structure tests.

One implementation each of

* the displacement-input realization of a second-order system with input
  derivative (:func:`second_order_realization`), batched over designs;
* the modal form of a state space with its one conditioning rule
  (:func:`modal_form`), batched over designs;
* the frequency response of a second-order system by a direct solve of the
  dynamic stiffness (:func:`second_order_response`), batched over designs
  and frequencies;
* a cascade of proper SISO sections as one state space
  (:func:`cascade_realization`, :func:`series`) and a proper SISO transfer
  function as a state space (:func:`tf_realization`);
* partial fractions of a cascade with simple poles
  (:class:`PartialFractions`);
* the reachable subspace by orthogonal Krylov iterations
  (:func:`reachable_basis`), the minimal part of ``(A, B, C)``
  (:func:`minimal_realization`), the Popov-Belevitch-Hautus rank test
  (:func:`pbh_deficient`), the marginal eigenvalues
  (:func:`marginal_eigenvalues`) and the block split of the marginal modes
  (:func:`marginal_split`).

The lowest layer: imports only numpy, scipy and :mod:`railride._errors`.
Matrices are plain ``numpy`` arrays ``(A, B, C, D)``; python-control
objects are made by the callers.
"""

from __future__ import annotations

import numpy as np

from ._defaults import DEFAULTS
from ._errors import ModelError

__all__ = [
    "KRYLOV_RTOL",
    "PartialFractions",
    "cascade_realization",
    "MARGINAL_RTOL",
    "MODAL_COND",
    "inverse_each",
    "modal_form",
    "marginal_eigenvalues",
    "marginal_modes",
    "system_scale",
    "marginal_split",
    "minimal_realization",
    "pbh_deficient",
    "pbh_marginal_mode",
    "reachable_basis",
    "second_order_realization",
    "second_order_response",
    "series",
    "sine_steady_state",
    "tf_realization",
]

#: Relative tolerance of the reachability and PBH rank decisions: a singular
#: value below ``KRYLOV_RTOL`` times the matrix's scale counts as zero. The
#: modes these tests remove (rigid-body modes of zero longitudinal weights)
#: are structurally unreachable, i.e. zero to roundoff (~1e-16), while the
#: weakest physical coupling of the vehicle is above ~1e-6 of the scale, so
#: any value between decides the same way. [-]
KRYLOV_RTOL = DEFAULTS["krylov_rtol"]

#: The one tolerance of the marginal-mode classifier :func:`marginal_modes`
#: (``DEFAULTS["marginal_rtol"]``; see :mod:`railride._defaults`). [-]
MARGINAL_RTOL = DEFAULTS["marginal_rtol"]

#: The one conditioning rule of :func:`modal_form`: above this estimate
#: ``||V||_F ||V^-1||_F`` of the balanced eigenvector matrix's condition
#: number the modal form is not used (``DEFAULTS["modal_cond"]``). [-]
MODAL_COND = DEFAULTS["modal_cond"]

#: The one tolerance of the null-space test :func:`null_space` (rigid-body
#: directions, the model's symmetry blocks; ``DEFAULTS["null_rtol"]``, see
#: :mod:`railride._defaults`). [-]
NULL_RTOL = DEFAULTS["null_rtol"]


# ------------------------------------------------------------ realizations
def second_order_realization(m_inv, K, C, K_u, C_u, C_q, C_v, C_a, D_u, D_v):
    """Displacement-input realization of ``M q'' + C q' + K q = K_u u + C_u u'``.

    States ``q`` and ``w = q' - P u`` with ``P = M^-1 C_u``, outputs
    ``y = C_q q + C_v q' + C_a q'' + D_u u + D_v u'``::

        x' = A x + B u,   y = C_s x + D u + E u'

    Every argument may carry leading batch dimensions (designs); the mass
    matrix is diagonal and given by its inverse diagonal.

    Parameters
    ----------
    m_inv : array_like
        Inverse masses ``1 / diag(M)``, shape (..., n). [1/kg, 1/(kg m^2)]
    K, C : array_like
        Stiffness and damping, shape (..., n, n). [N/m, N s/m]
    K_u, C_u : array_like
        Input stiffness and damping, shape (..., n, k). [N/m, N s/m]
    C_q, C_v, C_a : array_like
        Output coefficients of ``q``, ``q'`` and ``q''``, shape (..., p, n).
        [output unit per m, per m/s, per m/s^2]
    D_u, D_v : array_like
        Output coefficients of ``u`` and ``u'``, shape (..., p, k).
        [output unit per m, per m/s]

    Returns
    -------
    A, B, C_s, D, E : numpy.ndarray
        Shapes (..., 2n, 2n), (..., 2n, k), (..., p, 2n), (..., p, k) and
        (..., p, k). ``E`` is zero exactly for the outputs that are proper
        from ``u``; ``H(s) = C_s (s I - A)^-1 B + D + E s``.

    Examples
    --------
    One mass on a spring to ground excited through it (``m = 2``, ``k = 8``),
    displacement output: ``H(s) = 4 / (s^2 + 4)``.

    >>> A, B, Cs, D, E = second_order_realization([0.5], [[8.0]], [[0.0]], [[8.0]], [[0.0]],
    ...                                           [[1.0]], [[0.0]], [[0.0]], [[0.0]], [[0.0]])
    >>> A.tolist(), B.ravel().tolist()
    ([[0.0, 1.0], [-4.0, -0.0]], [0.0, 4.0])
    """
    m_inv = np.asarray(m_inv, dtype=float)
    K, C, K_u, C_u, C_q, C_v, C_a, D_u, D_v = (np.asarray(x, dtype=float)
                                               for x in (K, C, K_u, C_u, C_q, C_v, C_a, D_u, D_v))
    n = K.shape[-1]
    MK, MC = m_inv[..., :, None] * K, m_inv[..., :, None] * C
    P = m_inv[..., :, None] * C_u
    Bw = m_inv[..., :, None] * K_u - MC @ P
    batch = MK.shape[:-2]
    A = np.zeros(batch + (2 * n, 2 * n))
    A[..., :n, n:] = np.eye(n)
    A[..., n:, :n] = -MK
    A[..., n:, n:] = -MC
    B = np.concatenate([np.broadcast_to(P, Bw.shape), Bw], axis=-2)
    # q' = w + P u ; q'' = -MK q - MC w + Bw u + P u'
    Cs = np.concatenate([C_q - C_a @ MK, C_v - C_a @ MC], axis=-1)
    D = C_v @ P + C_a @ Bw + D_u
    E = C_a @ P + D_v
    return A, B, Cs, D, E


def second_order_response(s, M, K, C, K_u, C_u, C_q, C_v, C_a, D_u, D_v, M_u=None, solve=np.linalg.solve):
    """Frequency response of ``M q'' + C q' + K q = K_u u + C_u u' + M_u u''`` by a direct solve.

    ``Z = K + s C + s^2 M``, ``Q = Z^-1 (K_u + s C_u + s^2 M_u)`` and
    ``Y = (C_q + s C_v + s^2 C_a) Q + D_u + s D_v``: exact for every output,
    proper or not, and for a singular ``M`` (massless coordinates) as long
    as ``Z`` is regular. The one implementation of this solve: the model's
    exact frequency response and the batched evaluators call it.

    Every matrix may carry leading batch dimensions (designs or
    frequencies); ``s`` broadcasts against them as a scalar per batch entry.

    Parameters
    ----------
    s : complex or array_like
        Laplace variable ``j 2 pi f``, shape broadcastable to the batch
        dimensions. [1/s]
    M, K, C : array_like
        Mass, stiffness and damping, shape (..., n, n). [kg, N/m, N s/m]
    K_u, C_u : array_like
        Input stiffness and damping, shape (..., n, k). [N/m, N s/m]
    C_q, C_v, C_a : array_like
        Output coefficients of ``q``, ``q'`` and ``q''``, shape (..., p, n).
    D_u, D_v : array_like
        Output coefficients of ``u`` and ``u'``, shape (..., p, k).
    M_u : array_like, optional
        Input mass (inerters to the input), shape (..., n, k); None: zero.
        [kg]
    solve : callable
        ``solve(Z, F)``, batched; default :func:`numpy.linalg.solve` (raises
        ``LinAlgError`` on a singular ``Z``; a batch caller passes one that
        marks the design instead).

    Returns
    -------
    numpy.ndarray
        ``Y``, shape (..., p, k), complex. [output unit per input unit]

    Examples
    --------
    One mass on a spring to ground excited through it (``m = 2``, ``k = 8``),
    displacement output, at ``s = j 1``: ``H = 8 / (8 - 2) = 4/3``.

    >>> Y = second_order_response(1j, [[2.0]], [[8.0]], [[0.0]], [[8.0]], [[0.0]],
    ...                           [[1.0]], [[0.0]], [[0.0]], [[0.0]], [[0.0]])
    >>> complex(Y[0, 0])
    (1.3333333333333333+0j)
    """
    s = np.asarray(s)
    s = s.reshape(s.shape + (1, 1))
    s2 = s ** 2
    Z = s2 * M + s * C + K
    F = K_u + s * C_u
    if M_u is not None:
        F = F + s2 * M_u
    Q = solve(Z, F)
    return (C_q + s * C_v + s2 * C_a) @ Q + (D_u + s * D_v)


def inverse_each(V):
    """Batched inverse; a singular matrix gives NaN for its entry instead of stopping the batch.

    Parameters
    ----------
    V : array_like
        Matrices, shape (G, n, n).

    Returns
    -------
    numpy.ndarray
        ``V^-1``, shape (G, n, n); NaN for a singular ``V[g]``.
    """
    try:
        return np.linalg.inv(V)
    except np.linalg.LinAlgError:
        out = np.full_like(V, np.nan)
        for i in range(V.shape[0]):
            try:
                out[i] = np.linalg.inv(V[i])
            except np.linalg.LinAlgError:
                pass
        return out


def modal_form(A, B, C, cond_limit: float = MODAL_COND):
    """Modal form ``H(s) = C V (s - Lambda)^-1 V^-1 B (+ D)`` with one conditioning rule.

    ``A`` is balanced first (a diagonal similarity ``A = T A_b T^-1``,
    :func:`scipy.linalg.matrix_balance` without permutation: states in
    different units, e.g. of a weighting filter, a controller and the plant,
    give eigenvectors 100-1000x better conditioned), then ``A_b = V Lambda
    V^-1``. The form is usable where ``cond(V) = ||V||_F ||V^-1||_F <=
    cond_limit``: its relative roundoff is about ``eps cond(V)`` times the
    cancellation of its terms; elsewhere (defective or nearly defective
    ``A``, non-finite entries) the caller solves directly. The one modal
    evaluation: the random-response plant and the batched grid engine
    call it.

    Parameters
    ----------
    A : array_like
        State matrices, shape (..., n, n), batched over leading axes. [1/s]
    B : array_like
        Input matrices, shape (..., n, k).
    C : array_like
        Output matrices, shape (..., p, n).
    cond_limit : float
        Largest usable ``cond(V)`` (default :data:`MODAL_COND`; 0: never). [-]

    Returns
    -------
    lam : numpy.ndarray
        Eigenvalues, shape (..., n). [1/s]
    CV : numpy.ndarray
        ``C T V``, shape (..., p, n).
    VB : numpy.ndarray
        ``V^-1 T^-1 B``, shape (..., n, k); NaN where not usable.
    usable : numpy.ndarray of bool
        Shape (...): where the modal form meets the conditioning rule.

    Examples
    --------
    ``1 / (s + 1) + 2 / (s + 3)`` in modal form, evaluated at ``s = 1``:

    >>> lam, CV, VB, ok = modal_form([[-1.0, 0.0], [0.0, -3.0]], [[1.0], [1.0]], [[1.0, 2.0]])
    >>> bool(ok), round(((CV / (1.0 - lam)) @ VB).item().real, 12)
    (True, 1.0)
    """
    A, B, C = (np.asarray(x, dtype=float) for x in (A, B, C))
    batch, n = A.shape[:-2], A.shape[-1]
    A2 = A.reshape((-1, n, n))
    B2 = np.broadcast_to(B, batch + B.shape[-2:]).reshape((-1,) + B.shape[-2:])
    C2 = np.broadcast_to(C, batch + C.shape[-2:]).reshape((-1,) + C.shape[-2:])
    g = A2.shape[0]
    finite = np.isfinite(A2).all(axis=(1, 2))
    Ab, sc = np.zeros_like(A2), np.ones((g, n))
    import scipy.linalg                    # here: scipy costs ~0.3 s to import, which a sweep does not need

    for i in np.flatnonzero(finite):
        Ab[i], (sc[i], _) = scipy.linalg.matrix_balance(A2[i], permute=False, separate=True)
    lam, V = np.linalg.eig(Ab)
    Vi = inverse_each(V)
    with np.errstate(over="ignore", invalid="ignore"):
        cond = np.linalg.norm(V, axis=(1, 2)) * np.linalg.norm(Vi, axis=(1, 2))
    usable = finite & np.isfinite(cond) & (cond <= cond_limit)
    CV = (C2 * sc[:, None, :]) @ V
    VB = np.full(V.shape[:2] + B2.shape[-1:], np.nan, dtype=complex)
    Bs = (B2 / sc[:, :, None]).astype(complex)
    if usable.any():                         # a solve, not V^-1 B: one rounding less
        VB[usable] = np.linalg.solve(V[usable], Bs[usable])
    return (lam.reshape(batch + (n,)), CV.reshape(batch + CV.shape[1:]), VB.reshape(batch + VB.shape[1:]),
            usable.reshape(batch))


def series(first, second):
    """``(A, B, C, D)`` of ``second(first(u))``.

    Parameters
    ----------
    first, second : tuple of numpy.ndarray
        ``(A, B, C, D)`` of the two systems; ``first`` has as many outputs
        as ``second`` has inputs.

    Returns
    -------
    tuple of numpy.ndarray
        ``(A, B, C, D)``, states of ``first`` then of ``second``.
    """
    A1, B1, C1, D1 = first
    A2, B2, C2, D2 = second
    n1, n2 = A1.shape[0], A2.shape[0]
    A = np.block([[A1, np.zeros((n1, n2))], [B2 @ C1, A2]])
    B = np.vstack([B1, B2 @ D1])
    C = np.hstack([D2 @ C1, C2])
    return A, B, C, D2 @ D1


def tf_realization(num, den, what: str = "filter", error: type = ModelError):
    """A proper SISO transfer function ``num(s) / den(s)`` as ``(A, B, C, D)``.

    Parameters
    ----------
    num, den : array_like
        Polynomial coefficients, highest power first (leading zeros are
        dropped). [s in rad/s]
    what : str
        Name used in the error message.
    error : type
        Exception class raised for an improper function (a railride error).

    Returns
    -------
    tuple of numpy.ndarray
        The controllable canonical form that :func:`scipy.signal.tf2ss`
        returns, computed the same way: with ``a = den / den[0]`` and ``b =
        num / den[0]`` padded to its length, ``A``'s first row is
        ``-a[1:]``, with ones below the diagonal, ``B = e_1``, ``C = b[1:] -
        b[0] a[1:]``, ``D = b[0]``. Unlike ``tf2ss``, a tiny but nonzero
        leading numerator coefficient is kept, and a zero numerator gives
        the zero system with ``len(den) - 1`` states (``tf2ss`` returns
        empty arrays). scipy.signal is not imported (it takes longer to
        import than a sweep's set-up). A constant gives zero states.

    Raises
    ------
    ModelError
        For an empty denominator or ``deg num > deg den``.
    """
    num = np.trim_zeros(np.atleast_1d(np.asarray(num, float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(den, float)), "f")
    if den.size == 0 or num.size > den.size:
        raise error(f"{what}: improper or empty transfer function; expected a proper SISO filter")
    if den.size == 1:
        gain = num[-1] / den[0] if num.size else 0.0
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[gain]])
    # The form scipy.signal.tf2ss returns, by its own arithmetic (the tests compare the two bit for
    # bit): importing scipy.signal (0.7 s, scipy.stats with it) would cost more than the rest of a
    # sweep's or a report worker's set-up, for the companion matrix of a section of order 1 to 4.
    num, den = num / den[0], den / den[0]
    b = np.concatenate([np.zeros(den.size - num.size), num])
    A = np.vstack([-den[None, 1:], np.eye(den.size - 2, den.size - 1)])
    B = np.eye(den.size - 1, 1)
    C = b[None, 1:] - np.outer(b[:1], den[1:])
    return A, B, C, b[:1].reshape(1, 1)


def cascade_realization(sections, what: str = "filter", error: type = ModelError):
    """A cascade of proper SISO sections ``b(s)/a(s)`` as one ``(A, B, C, D)``.

    The one path from a weighting's sections to a state space: each section
    by :func:`tf_realization`, in series (:func:`series`); no polynomial of
    the whole filter is formed (better conditioned than its companion form).

    Parameters
    ----------
    sections : iterable of (array_like, array_like)
        ``(b, a)`` per section, in the order the signal passes. [s in rad/s]
    what : str
        Name used in the error message.
    error : type
        Exception class raised for an improper section (a railride error).

    Returns
    -------
    tuple of numpy.ndarray
        ``(A, B, C, D)``; zero states for an empty cascade (unit gain).
    """
    sys = (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1)))
    for b, a in sections:
        sys = series(sys, tf_realization(b, a, what, error))
    return sys


class PartialFractions:
    """A proper cascade ``F(z) = prod b_k(z)/a_k(z)`` with simple poles.

    ``F(z) = d + sum_k c_k / (z - p_k)``: :attr:`poles` holds the ``p_k``
    and :attr:`residues` the ``c_k``. The sum is not used for evaluation (it
    cancels badly far from the poles); calling the object evaluates the
    product of the sections.

    Parameters
    ----------
    sections : sequence of (numpy.ndarray, numpy.ndarray)
        ``(b, a)`` per section. [s in rad/s]
    poles : array_like of complex
        ``p_k``. [rad/s]
    residues : array_like of complex
        ``c_k``. [unit rad/s]
    """

    def __init__(self, sections, poles, residues):
        self.sections = tuple(sections)
        self.poles = np.asarray(poles, dtype=complex)
        self.residues = np.asarray(residues, dtype=complex)

    def __call__(self, z):
        z = np.asarray(z, dtype=complex)
        out = np.ones_like(z)
        for b, a in self.sections:
            out = out * (np.polyval(b, z) / np.polyval(a, z))
        return out

    @classmethod
    def from_sections(cls, sections, what: str = "filter"):
        """Poles and residues of a cascade of proper sections.

        Parameters
        ----------
        sections : iterable of (array_like, array_like)
            ``(b, a)`` per section, ``deg b <= deg a``. [s in rad/s]
        what : str
            Name used in the error messages.

        Returns
        -------
        PartialFractions

        Raises
        ------
        ModelError
            For an improper section or repeated poles (relative separation
            below 1e-6).
        """
        secs = [(np.atleast_1d(np.asarray(b, float)), np.atleast_1d(np.asarray(a, float)))
                for b, a in sections]
        poles, owner = [], []
        for k, (b, a) in enumerate(secs):
            a_t = np.trim_zeros(a, "f")
            if a_t.size == 0 or np.trim_zeros(b, "f").size > a_t.size:
                raise ModelError(f"{what}: improper section b={b.tolist()}, a={a.tolist()}; "
                                 f"expected deg b <= deg a")
            for pole in np.roots(a_t):
                poles.append(complex(pole))
                owner.append(k)
        poles = np.array(poles, dtype=complex)
        if poles.size > 1:
            sep = np.abs(poles[:, None] - poles[None, :]) + np.diag(np.full(poles.size, np.inf))
            scale = np.maximum(np.abs(poles)[:, None], np.abs(poles)[None, :])
            if np.any(sep < 1e-6 * np.maximum(scale, 1e-300)):
                raise ModelError(f"{what}: repeated poles {poles.tolist()}; expected simple poles")
        res = np.empty(poles.size, dtype=complex)
        for i, (pole, k) in enumerate(zip(poles, owner)):
            b, a = secs[k]
            val = np.polyval(b, pole) / np.polyval(np.polyder(np.trim_zeros(a, "f")), pole)
            for j, (bj, aj) in enumerate(secs):
                if j != k:
                    val *= np.polyval(bj, pole) / np.polyval(aj, pole)
            res[i] = val
        return cls(secs, poles, res)


def sine_steady_state(response, amplitude, gain=1.0):
    """Peak and RMS of the steady-state response to a sine input.

    For an input ``A sin(2 pi f t)`` and a stable system with frequency
    response ``H`` at ``f``, followed by a weighting of gain ``|W(f)|``,
    the output is a sinusoid of amplitude ``A |W| |H|`` and RMS
    ``A |W| |H| / sqrt(2)``.

    Parameters
    ----------
    response : complex or array_like
        ``H(j 2 pi f)``. [output unit per input unit]
    amplitude : float or array_like
        Input amplitude ``A``. [input unit]
    gain : float or array_like
        Weighting gain ``|W(j 2 pi f)|`` (1: unweighted). [-]

    Returns
    -------
    peak, rms : float or numpy.ndarray
        ``A |W| |H|`` and ``A |W| |H| / sqrt(2)``, broadcast. [output unit]

    Examples
    --------
    >>> peak, rms = sine_steady_state(3 + 4j, 0.01)
    >>> float(peak), round(float(rms), 12)
    (0.05, 0.035355339059)
    """
    peak = amplitude * gain * np.abs(response)
    return peak, peak / np.sqrt(2.0)


# ------------------------------------------------------------- structure
def reachable_basis(A, B, rtol: float = KRYLOV_RTOL) -> np.ndarray:
    """Orthonormal basis of the reachable (controllable) subspace of ``(A, B)``.

    Block Krylov iteration ``B, A B, A^2 B, ...``, each new block
    orthogonalised twice against the basis so far and truncated by its
    singular values: below ``rtol`` times ``||B||_2`` for the first block and
    ``rtol max(||A||_2, 1)`` for the later ones (their columns are unit
    vectors times ``A``).

    Parameters
    ----------
    A : array_like
        State matrix, shape (n, n).
    B : array_like
        Input matrix, shape (n, m).
    rtol : float
        Relative rank tolerance (:data:`KRYLOV_RTOL`). [-]

    Returns
    -------
    numpy.ndarray
        Shape (n, r), orthonormal columns, ``r`` the dimension of the
        reachable subspace.

    Examples
    --------
    >>> reachable_basis([[-1.0, 0.0], [0.0, -2.0]], [[1.0], [0.0]]).shape
    (2, 1)
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n = A.shape[0]
    if n == 0 or B.size == 0:
        return np.zeros((n, 0))
    scale = max(np.linalg.norm(A, 2), 1.0)
    bscale = max(np.linalg.norm(B, 2), np.finfo(float).tiny)

    def _new(W, V, ref):
        if V.shape[1]:
            W = W - V @ (V.T @ W)
            W = W - V @ (V.T @ W)
        if W.size == 0:
            return np.zeros((n, 0))
        U, s, _ = np.linalg.svd(W, full_matrices=False)
        return U[:, s > rtol * ref]

    V = _new(B, np.zeros((n, 0)), bscale)
    new = V
    while new.shape[1] and V.shape[1] < n:
        new = _new(A @ new, V, scale)
        V = np.hstack([V, new])
    return V


def minimal_realization(A, B, C, rtol: float = KRYLOV_RTOL):
    """The reachable and observable part of ``(A, B, C)`` by orthogonal projections.

    Parameters
    ----------
    A, B, C : array_like
        State, input and output matrices, shapes (n, n), (n, m), (p, n).
    rtol : float
        Relative rank tolerance of :func:`reachable_basis`. [-]

    Returns
    -------
    tuple of numpy.ndarray
        ``(A_r, B_r, C_r)`` of the minimal part (the feedthrough is
        unchanged); same transfer function.

    Examples
    --------
    A mode the input cannot reach is dropped:

    >>> Ar, Br, Cr = minimal_realization([[-1.0, 0.0], [0.0, -2.0]], [[1.0], [0.0]], [[1.0, 1.0]])
    >>> Ar.shape
    (1, 1)
    """
    A, B, C = (np.asarray(x, dtype=float) for x in (A, B, C))
    T = reachable_basis(A, B, rtol)
    A1, B1, C1 = T.T @ A @ T, T.T @ B, C @ T
    S = reachable_basis(A1.T, C1.T, rtol)
    return S.T @ A1 @ S, S.T @ B1, C1 @ S


def system_scale(A) -> np.ndarray:
    """The scale of a state matrix for the marginal-mode classifier: ``max(1, ||A||_1)``.

    Parameters
    ----------
    A : array_like
        State matrix, shape (..., n, n), batched over leading axes. [1/s]

    Returns
    -------
    numpy.ndarray or float
        Shape (...). [1/s]

    Examples
    --------
    >>> float(system_scale([[0.0, 1.0], [-4.0, -3.0]]))
    4.0
    """
    A = np.asarray(A, dtype=float)
    if A.shape[-1] == 0:
        return np.ones(A.shape[:-2])
    return np.maximum(1.0, np.abs(A).sum(axis=-2).max(axis=-1))


def marginal_modes(lam):
    """The one marginal-mode classifier: which eigenvalues are marginal, which unstable.

    An eigenvalue is *marginal* where ``Re(lambda) >= -MARGINAL_RTOL *
    rho`` (this includes the unstable ones) and *unstable* where
    ``Re(lambda) > MARGINAL_RTOL * rho``, with ``rho = max(1, max |lambda|)``
    the spectral radius of the eigenvalues given together (one system, or
    one design along the last axis) and the one tolerance
    :data:`MARGINAL_RTOL` (why its value: :mod:`railride._defaults`). The
    scale is the spectral radius, not ``||A||``: a badly scaled realization
    (a closed loop with large gains, ``||A||_1`` 5e8 beside eigenvalues
    below 1.2e3) must not make a slow, well-damped mode marginal.

    Parameters
    ----------
    lam : array_like
        Eigenvalues, shape (..., m); the scale is taken over the last axis. [1/s]

    Returns
    -------
    marginal, unstable : numpy.ndarray of bool
        Shape of ``lam``.

    Examples
    --------
    >>> marginal, unstable = marginal_modes([-1.0, -1e-12, 1e-3])
    >>> marginal.tolist(), unstable.tolist()
    ([False, True, True], [False, False, True])
    >>> marginal_modes([-0.135 + 0.132j, -1.19e3])[0].tolist()     # slow but damped: not marginal
    [False, False]
    """
    lam = np.asarray(lam)
    if lam.shape[-1] == 0:
        return np.zeros(lam.shape, dtype=bool), np.zeros(lam.shape, dtype=bool)
    rho = np.maximum(1.0, np.abs(lam).max(axis=-1, keepdims=True))
    tol = MARGINAL_RTOL * rho
    return lam.real >= -tol, lam.real > tol


def null_space(S, rtol: float = NULL_RTOL):
    """The one null-space test: the right null space of a dimensionless matrix (or a stack).

    A singular value of ``S`` at most ``rtol * max(sigma_max, 1)`` counts as
    zero, ``sigma_max`` the largest singular value of the same matrix and
    ``rtol`` the one tolerance :data:`NULL_RTOL` (why its value:
    :mod:`railride._defaults`). ``S`` must be dimensionless and scaled so that
    its live entries are of order one, so that the test does not depend on
    units; each caller states its scaling: the modal analysis equilibrates
    the mass-normalised stiffness (``vehicle/modes.py``), the residue engine
    scales ``K~`` and ``C~`` to unit largest entry and stacks them
    (rigid-body directions: ``K n = C n = 0``), the affine model's block
    split normalises every matrix of the commutant equations.

    Parameters
    ----------
    S : array_like
        Real or complex matrix, shape (..., m, n). [-]
    rtol : float
        Relative tolerance (default :data:`NULL_RTOL`). [-]

    Returns
    -------
    count : numpy.ndarray of int
        Dimension of the null space, shape (...).
    Vh : numpy.ndarray
        Right singular vectors (rows), shape (..., n, n), as from
        ``numpy.linalg.svd``: the last ``count`` rows span the null space,
        the others its orthogonal complement.

    Examples
    --------
    >>> k = 1e6                                  # a free-free two-mass chain (N/m per kg)
    >>> count, Vh = null_space(np.array([[k, -k], [-k, k]]) / k)
    >>> int(count), np.round(np.abs(Vh[-1]) * np.sqrt(2), 12).tolist()
    (1, [1.0, 1.0])
    >>> int(null_space(np.array([[2.0, -1.0], [-1.0, 1.0]]))[0])       # grounded: none
    0
    """
    S = np.asarray(S)
    n = S.shape[-1]
    if S.shape[-2] == 0 or n == 0:
        return np.full(S.shape[:-2], n, dtype=int), np.broadcast_to(np.eye(n), S.shape[:-2] + (n, n)).copy()
    _, sv, Vh = np.linalg.svd(S)
    thr = rtol * np.maximum(sv[..., :1], 1.0)
    return n - (sv > thr).sum(axis=-1), Vh


def marginal_eigenvalues(A, rtol: float = KRYLOV_RTOL) -> np.ndarray:
    """Eigenvalues that are marginal or unstable: ``Re(lambda) >= -max(rtol |lambda|, delta)``.

    The test is relative to each eigenvalue, so that a stable, well-damped
    mode is never marginal however large ``||A||`` is (a 500 Hz bending mode
    beside a 0.7 Hz body mode spans seven decades). ``delta = 10
    sqrt(eps max(1, ||A||_1))`` is the rounding error of a computed zero
    eigenvalue, also of a 2x2 Jordan block (a rigid-body position and
    velocity), which therefore still counts as marginal. This is the PBH
    tests' selection of the modes to check (:func:`pbh_marginal_mode`); the
    engines classify with :func:`marginal_modes`.

    Parameters
    ----------
    A : array_like
        State matrix, shape (n, n). [1/s]
    rtol : float
        Relative tolerance (:data:`KRYLOV_RTOL`). [-]

    Returns
    -------
    numpy.ndarray
        The marginal and unstable eigenvalues, complex. [1/s]

    Examples
    --------
    >>> marginal_eigenvalues([[0.0, 1.0], [0.0, -3.0]]).real.tolist()
    [0.0]
    """
    A = np.asarray(A, dtype=float)
    ev = np.linalg.eigvals(A)
    delta = 10.0 * np.sqrt(np.finfo(float).eps * max(1.0, np.linalg.norm(A, 1)))
    return ev[ev.real >= -np.maximum(rtol * np.abs(ev), delta)]


def pbh_deficient(A, M, lam, side: str, rtol: float = KRYLOV_RTOL) -> bool:
    """Popov-Belevitch-Hautus test at one eigenvalue.

    Parameters
    ----------
    A : array_like
        State matrix, shape (n, n).
    M : array_like
        Input matrix (n, m) for ``side="right"`` (reachability), output
        matrix (p, n) for ``side="left"`` (observability).
    lam : complex
        The eigenvalue tested. [1/s]
    side : {"right", "left"}
        ``[A - lam I, M]`` or ``[A - lam I; M]``.
    rtol : float
        Rank tolerance relative to ``max(||A||_2, ||M||_2)``. [-]

    Returns
    -------
    bool
        True if the block matrix has rank below n: the mode at ``lam`` is
        not reachable (``"right"``) or not observable (``"left"``).

    Examples
    --------
    >>> pbh_deficient([[0.0, 0.0], [0.0, -1.0]], [[0.0], [1.0]], 0.0, "right")
    True
    """
    A, M = np.asarray(A, dtype=float), np.asarray(M, dtype=float)
    n = A.shape[0]
    E = A - lam * np.eye(n)
    blk = np.hstack([E, M]) if side == "right" else np.vstack([E, M])
    s = np.linalg.svd(blk, compute_uv=False)
    scale = max(np.linalg.norm(A, 2), np.linalg.norm(M, 2), 1e-300)
    return bool(s[n - 1] <= rtol * scale) if len(s) >= n else True


def pbh_marginal_mode(A, M, side: str, rtol: float = KRYLOV_RTOL):
    """The first marginal or unstable mode that fails the PBH test, or None.

    Stabilizability (``side="right"``, ``M = B``) or detectability
    (``side="left"``, ``M = C``) of ``(A, M)``: every eigenvalue of
    :func:`marginal_eigenvalues` is tested on its eigenspace: the mode fails
    when an eigenvector is invisible to ``M`` (``||M v|| <= rtol ||M||``), a
    test relative to ``M`` and to the mode itself, not to ``||A||``.

    Parameters
    ----------
    A : array_like
        State matrix, shape (n, n).
    M : array_like
        Input (n, m) or output (p, n) matrix.
    side : {"right", "left"}
        As in :func:`pbh_deficient`.
    rtol : float
        Relative tolerance of the PBH test and of the marginal modes it
        checks (those of :func:`marginal_eigenvalues`). [-]

    Returns
    -------
    complex or None
        The eigenvalue of the first failing mode [1/s]; None if every
        marginal mode passes.

    Examples
    --------
    >>> pbh_marginal_mode([[0.0, 0.0], [0.0, -1.0]], [[0.0], [1.0]], "right")
    0j
    >>> pbh_marginal_mode([[0.0, 0.0], [0.0, -1.0]], [[1.0], [0.0]], "right") is None
    True
    """
    A, M = np.asarray(A, dtype=float), np.asarray(M, dtype=float)
    for lam in marginal_eigenvalues(A, rtol):
        if _eigenspace_unseen(A, M, lam, side, rtol):
            return complex(lam)
    return None


def _eigenspace_unseen(A, M, lam, side: str, rtol: float) -> bool:
    """PBH through the eigenspace: is some eigenvector of ``lam`` invisible to ``M``?

    The eigenspace is the (left, for ``side="right"``) null space of ``A - lam I`` to rounding
    (``n eps ||A||``, at least one vector); an eigenvector ``v`` is unseen when ``||M v||`` is below
    ``rtol ||M||``. Unlike a tolerance relative to ``||A||``, this does not call a slow mode unseen
    because the model also holds a stiff one (a 500 Hz bending mode beside a body mode at 0.007 Hz).
    """
    n = A.shape[0]
    U, sv, Vh = np.linalg.svd(A - lam * np.eye(n))
    k = max(1, int(np.sum(sv <= n * np.finfo(float).eps * max(1.0, sv[0]))))
    if side == "right":
        seen = U[:, n - k:].conj().T @ M            # left eigenvectors against the inputs
    else:
        seen = M @ Vh[n - k:].conj().T              # outputs of the right eigenvectors
    norm = np.linalg.norm(M, 2)
    if norm == 0.0:
        return True
    s = np.linalg.svd(seen, compute_uv=False)     # the k eigenvectors' least visible combination
    return bool((s[k - 1] if s.size >= k else 0.0) <= rtol * norm)


def marginal_split(A, tol: float | None = None):
    """Orthogonal Schur + Sylvester block diagonalization, marginal modes first.

    Parameters
    ----------
    A : array_like
        State matrix, shape (n, n). [1/s]
    tol : float, optional
        Eigenvalues with ``Re >= -tol`` count as marginal; default that of
        :func:`marginal_modes`, ``MARGINAL_RTOL * system_scale(A)``. [1/s]

    Returns
    -------
    m : int
        Number of marginal eigenvalues.
    L, R : numpy.ndarray
        Shapes (m, n) and (n, m): ``xi_m = L x`` are the marginal modal
        coordinates and ``x = R xi_m + (stable part)``; ``L A = A_m L`` and
        ``A R = R A_m`` with ``A_m = L A R``.
    """
    A = np.asarray(A, dtype=float)
    if tol is None:
        tol = MARGINAL_RTOL * float(system_scale(A))
    import scipy.linalg

    T, Z, m = scipy.linalg.schur(A, output="real", sort=lambda re, im: re >= -tol)
    n = A.shape[0]
    if m == 0 or m == n:
        return m, Z[:, :m].T.copy(), Z[:, :m].copy()
    T11, T12, T22 = T[:m, :m], T[:m, m:], T[m:, m:]
    X = scipy.linalg.solve_sylvester(T11, -T22, -T12)
    L = np.hstack([np.eye(m), -X]) @ Z.T
    R = Z[:, :m]
    return m, L, R
