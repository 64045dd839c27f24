"""Modal analysis of the half-vehicle.

Eigenvalues come from the first-order form of ``M q'' + C q' + K q = 0`` in
mass-normalized coordinates ``y = L^T q`` (``M = L L^T``), so that every
coordinate carries the same kinetic energy per unit and no threshold has to
compare kilograms with kilogram-metres squared.

Three kinds of root are told apart, each by a test that does not depend on
the scale of the parameters:

* **rigid-body**: a null vector of K (frequency 0). The null space is found
  from the singular values of the *equilibrated* stiffness ``S^-1 K S^-1``
  (``S`` the square roots of the row scales), whose entries are at most 1
  whatever the parameters span, by the one null-space test
  :func:`railride._lti.null_space` (tolerance ``DEFAULTS["null_rtol"]``,
  1e-10). A null vector that C also annihilates is a free inertia
  (a double zero eigenvalue); it is deflated exactly before the eigenvalue
  problem is solved. One that C does not annihilate gives one zero
  eigenvalue and one real root ``-c/m``.
* **oscillatory**: a complex-conjugate pair, reported once, with natural
  frequency ``|lambda| / (2 pi)`` and damping ratio ``-Re(lambda)/|lambda|``.
* **real**: an overdamped real root, reported with its time constant
  ``-1 / lambda``; it has no frequency and no damping ratio. A pair whose
  imaginary part is within the rounding error of the eigenvalue (its
  condition number times the machine epsilon times its modulus) is a
  (numerically) repeated real root and reported as two real roots; a real
  part within the same bound is zero (an undamped mode).

The count is checked: 2 x (number of DOFs) eigenvalues are accounted for as
2 per oscillatory pair, 1 per real root, 2 per free-inertia rigid-body mode
and 1 per other rigid-body mode; otherwise :class:`~railride._errors.ModelError`.

The dominant DOF is the one with the largest share of modal kinetic energy;
DOFs whose shares are within :data:`TIE_TOLERANCE` of the largest are all
listed (``dominant_dofs``, ``label``), so that e.g. the in-phase bounce of
two identical bogies reads ``z_b1 = z_b2``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from .._errors import ArgumentTypeError, ModelError
from .._lti import null_space
from .._results import plain
from .._validate import describe
from .suspension import DOFS

__all__ = ["Mode", "ModalAnalysis", "modal_analysis"]

#: Energy shares within this of the largest count as a tie for the dominant DOF. [-]
TIE_TOLERANCE = 0.01
#: Largest accepted ratio of the fastest to the slowest characteristic rate of the DOFs
#: (sqrt(K_ii / M_ii) and C_ii / M_ii, mass-normalized): double precision resolves a slow
#: eigenvalue next to a fast one to about eps times this ratio (2e-4 relative at 1e12).
MAX_RATE_SPREAD = 1e12
#: The kinds of mode, in the order of the table.
MODE_KINDS = ("rigid-body", "oscillatory", "real", "element")

_EPS = np.finfo(float).eps


@dataclass(frozen=True)
class Mode:
    """One mode of the half-vehicle.

    Attributes
    ----------
    frequency_hz : float or None
        Natural frequency |lambda| / (2 pi) of an oscillatory mode; 0 for a
        rigid-body mode; None for a real (overdamped) root. [Hz]
    damping_ratio : float or None
        -Re(lambda) / |lambda| of an oscillatory mode [-]; None otherwise.
    dominant_dof : str
        DOF with the largest share of modal kinetic energy (``bending_n``
        for a car-body bending mode; of tied DOFs, the first in model order).
    kind : str
        ``"oscillatory"``, ``"real"`` (overdamped, one real eigenvalue) or
        ``"rigid-body"``.
    eigenvalue : complex
        lambda. [1/s]
    energy_share : dict
        Share of modal kinetic energy per DOF, sums to 1. [-]
    dominant_dofs : tuple of str
        Every DOF whose share is within :data:`TIE_TOLERANCE` of the largest.
    time_constant_s : float or None
        -1 / lambda of a real root; None otherwise. [s]
    """

    frequency_hz: float | None
    damping_ratio: float | None
    dominant_dof: str
    kind: str
    eigenvalue: complex
    energy_share: dict
    dominant_dofs: tuple = field(default=())
    time_constant_s: float | None = None

    @property
    def label(self) -> str:
        """The dominant DOF, or the tied DOFs joined by ``" = "``."""
        return " = ".join(self.dominant_dofs) if len(self.dominant_dofs) > 1 else self.dominant_dof

    def to_dict(self) -> dict:
        """Plain data (JSON-ready); the eigenvalue as its real and imaginary parts [1/s]."""
        return plain({
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "dominant_dof": self.dominant_dof,
            "dominant_dofs": list(self.dominant_dofs or (self.dominant_dof,)),
            "label": self.label,
            "kind": self.kind,
            "time_constant_s": self.time_constant_s,
            "eigenvalue_real": self.eigenvalue.real,
            "eigenvalue_imag": self.eigenvalue.imag,
            "energy_share": dict(self.energy_share),
        })

    def __str__(self) -> str:
        if self.kind == "oscillatory":
            what = f"{self.frequency_hz:.4g} Hz, damping ratio {self.damping_ratio:.3f}"
        elif self.kind == "real":
            what = f"real root, time constant {self.time_constant_s:.4g} s"
        elif self.kind == "element":     # a root of a suspension network's internal node
            what = (f"element root, {self.frequency_hz:.4g} Hz" if self.frequency_hz is not None else
                    f"element root, time constant {self.time_constant_s:.4g} s")
        else:
            what = "rigid-body mode (0 Hz)"
        return f"Mode: {what}, dominant {self.label}"


@dataclass(frozen=True)
class ModalAnalysis:
    """Modes: rigid-body, then oscillatory by frequency, then real roots by time constant.

    Attributes
    ----------
    modes : tuple of Mode
        The modes.
    formulation : str
        Formulation of the model.
    """

    modes: tuple
    formulation: str

    @property
    def max_real_part(self) -> float:
        """Largest real part of the nonzero eigenvalues. [1/s]"""
        vals = [m.eigenvalue.real for m in self.modes if m.kind != "rigid-body"]
        return max(vals) if vals else 0.0

    @property
    def stable(self) -> bool:
        """True if every nonzero eigenvalue has a negative real part."""
        return self.max_real_part < 0

    def to_dict(self) -> dict:
        return plain({"formulation": self.formulation, "modes": [m.to_dict() for m in self.modes],
                      "max_real_part": self.max_real_part, "stable": self.stable})

    def __str__(self) -> str:
        count = {k: sum(m.kind == k for m in self.modes) for k in MODE_KINDS}
        kinds = ", ".join(f"{n} {k}" for k, n in count.items() if n)
        f = [m.frequency_hz for m in self.modes if m.kind == "oscillatory"]
        band = f", {min(f):.3g}-{max(f):.3g} Hz" if f else ""
        state = "stable" if self.stable else f"not stable (max Re {self.max_real_part:.3g} 1/s)"
        return f"Modal analysis ({self.formulation}): {len(self.modes)} modes ({kinds}){band}; {state}"

    def table(self) -> str:
        """Plain-text table of the modes."""
        lines = [f"{'#':>2}  {'f [Hz]':>9}  {'zeta [-]':>9}  {'tau [s]':>9}  {'kind':<11}  "
                 f"dominant DOF (energy share)"]
        for i, m in enumerate(self.modes, 1):
            f = "-" if m.frequency_hz is None else f"{m.frequency_hz:9.4f}"
            z = "-" if m.damping_ratio is None else f"{m.damping_ratio:9.4f}"
            tau = "-" if m.time_constant_s is None else f"{m.time_constant_s:9.4g}"
            share = m.energy_share[m.dominant_dof]
            each = " each" if len(m.dominant_dofs) > 1 else ""
            lines.append(f"{i:>2}  {f:>9}  {z:>9}  {tau:>9}  {m.kind:<11}  {m.label} ({share:.2f}{each})")
        return "\n".join(lines)


def _shares(M_diag, phi, dofs=DOFS) -> dict:
    e = M_diag * np.abs(phi) ** 2
    tot = e.sum()
    e = e / tot if tot > 0 and np.isfinite(tot) else np.full_like(e, 1.0 / e.size)
    return {d: float(v) for d, v in zip(dofs, e)}


def _dominant(sh: dict) -> tuple[str, tuple]:
    top = max(sh.values())
    tied = tuple(d for d in sh if sh[d] >= top - TIE_TOLERANCE)   # in model order
    return tied[0], tied


def _null_space(S: np.ndarray) -> np.ndarray:
    """Right null space of S (columns), scale-aware: equilibrate, then :func:`railride._lti.null_space`.

    Rows and columns are divided by ``sqrt(max(row max, column max))``; a
    zero row and column is a null direction outright. The equilibrated
    matrix (entries at most 1) goes to the one null-space test.
    """
    n = S.shape[1]
    if S.size == 0:
        return np.eye(n)
    a = np.abs(S)
    if S.shape[0] == S.shape[1]:
        scale = np.sqrt(np.maximum(a.max(axis=1), a.max(axis=0)))
        dead = scale == 0
        s_inv = np.where(dead, 0.0, 1.0 / np.where(dead, 1.0, scale))
        Se = S * s_inv[:, None] * s_inv[None, :]
        live = ~dead
        basis = [np.eye(n)[:, i] for i in np.flatnonzero(dead)]
        if live.any():
            sub = Se[np.ix_(live, live)]
            count, vt = null_space(sub)
            for v in vt[vt.shape[0] - count:]:
                full = np.zeros(n)
                full[live] = v * s_inv[live]
                basis.append(full)
        if not basis:
            return np.zeros((n, 0))
        B = np.array(basis).T
    else:
        raise ValueError("square matrices only; see _restricted_null_space")
    q, _ = np.linalg.qr(B)
    return q[:, :B.shape[1]]


def _restricted_null_space(S: np.ndarray, N: np.ndarray) -> np.ndarray:
    """Coefficients ``a`` (columns) with ``S N a = 0``, N with orthonormal columns.

    Each row of ``S N`` is divided by the largest entry of the same row of S,
    the scale of its rounding error, so the test (:func:`railride._lti.null_space`)
    is independent of units.
    """
    P = S @ N
    row = np.abs(S).max(axis=1)
    live = row > 0
    if not live.any():
        return np.eye(N.shape[1])
    Pe = P[live] / row[live, None]
    count, vt = null_space(Pe)
    return vt[vt.shape[0] - count:].T


#: Eigenvalues within this relative distance are candidates for one repeated root. [-]
REPEATED_RTOL = 1e-6
#: A repeated root is semisimple (has as many eigenvectors as its multiplicity) when the
#: multiplicity-th smallest singular value of ``A - lambda I`` is below this times ``||A||``. [-]
EIGENSPACE_RTOL = 1e-10


def _span_repeated_roots(A, lam, xr, skip, energy_map):
    """Replace the eigenvectors of each repeated root by a basis spanning its eigenspace.

    ``eig`` may return one direction twice for a repeated (semisimple) root.
    Eigenvalues within :data:`REPEATED_RTOL` of each other form a group of
    multiplicity g; if ``A - lambda I`` has g singular values below
    :data:`EIGENSPACE_RTOL` ``||A||`` (the eigenspace has dimension g), its
    null space replaces the group's vectors, in the basis that is 1 on one
    DOF and 0 on the others' (pivoted QR of the kinetic-energy coordinates
    ``energy_map @ x``): each vector is as local to a DOF as the eigenspace
    allows. A defective root (fewer eigenvectors) keeps ``eig``'s vectors.
    """
    xr = xr.copy()
    m = A.shape[0] // 2
    norm = np.linalg.norm(A)
    done = set(skip)
    for i in range(lam.size):
        if i in done:
            continue
        grp = [j for j in range(lam.size) if j not in done
               and abs(lam[j] - lam[i]) <= REPEATED_RTOL * max(abs(lam[i]), abs(lam[j]))]
        done.update(grp)
        g = len(grp)
        if g < 2:
            continue
        mu = complex(np.mean(lam[grp]))
        shift = A - (mu.real if mu.imag == 0 else mu) * np.eye(A.shape[0])
        _, sv, vh = np.linalg.svd(shift)
        if not sv[-g] <= EIGENSPACE_RTOL * norm:
            continue                                       # defective: eig's vectors are all there is
        V = vh[-g:].conj().T                               # (2m, g), spans the eigenspace
        W = energy_map @ V[:m]                             # kinetic-energy coordinates of the shapes
        _, _, piv = scipy.linalg.qr(W.T, pivoting=True, mode="economic")
        xr[:, grp] = V @ np.linalg.inv(W[piv[:g], :])
    return xr


#: Newton steps of :func:`_refined_roots` per eigenvalue.
REFINE_STEPS = 2


def _tie(x: float) -> float:
    """``x`` to 10 significant digits (a sort key under which rounding-level differences tie)."""
    return float(f"{x:.10g}") if np.isfinite(x) else x


def _qep_apply(l, u, Kr, Cr):
    """``(l^2 I + l Cr + Kr) u``."""
    return (l * l) * u + l * (Cr @ u) + Kr @ u


def _qep_residual(l, u, Kr, Cr, scale) -> float:
    """Backward error of ``(l, u)`` for ``(l^2 I + l Cr + Kr) u = 0``: residual over the pencil's size."""
    return float(np.linalg.norm(_qep_apply(l, u, Kr, Cr)) / (scale(l) * np.linalg.norm(u)))


def _refined_roots(lam, U, Kr, Cr, skip) -> np.ndarray:
    """The eigenvalues refined on the quadratic problem ``(l^2 I + l Cr + Kr) u = 0`` itself.

    ``eig`` of the first-order matrix resolves a slow root beside a fast
    one only to about eps times their ratio (1.7e-5 relative on the car-body
    pitch of a vehicle with I_b = 1e-6 kg m^2, whose bogie pitch roots are at
    3e11 1/s). Each root (but those in ``skip``, the zero ones) gets
    :data:`REFINE_STEPS` steps of one inverse iteration on its vector and
    the two-sided Rayleigh quotient (``Kr`` and ``Cr`` are symmetric, so the
    left vector of the quadratic problem is ``u`` itself):
    ``l <- l - u^T Q(l) u / u^T Q'(l) u``. A step is kept only where it
    lowers the backward error and keeps the sign of the imaginary part (a
    pair stays a pair, a real root real), so a root ``eig`` got right is
    left as it was.
    """
    norm_k, norm_c = np.linalg.norm(Kr, 2), np.linalg.norm(Cr, 2)

    def scale(l):
        return abs(l) ** 2 + abs(l) * norm_c + norm_k

    eye = np.eye(Kr.shape[0])
    out = np.array(lam, dtype=complex)
    for i in range(out.size):
        if i in skip or not np.isfinite(out[i]):
            continue
        l, u = complex(out[i]), np.asarray(U[:, i], dtype=complex)
        best = _qep_residual(l, u, Kr, Cr, scale)
        for _ in range(REFINE_STEPS):
            Q = (l * l) * eye + l * Cr + Kr
            try:
                z = np.linalg.solve(Q, u)
            except np.linalg.LinAlgError:
                z = u
            if not np.all(np.isfinite(z)) or not np.linalg.norm(z) > 0:
                break
            z = z / np.linalg.norm(z)
            den = z @ ((2 * l) * z + Cr @ z)
            if den == 0:
                break
            step = l - (z @ _qep_apply(l, z, Kr, Cr)) / den
            if not np.isfinite(step) or np.sign(step.imag) != np.sign(l.imag):
                break
            res = _qep_residual(step, z, Kr, Cr, scale)
            if not res < best:
                break
            l, u, best = step, z, res
        out[i] = l
    return out


def modal_analysis(model) -> ModalAnalysis:
    """Compute the modes of a :class:`~railride.HalfVehicle`.

    Parameters
    ----------
    model : HalfVehicle
        The model (either formulation).

    Returns
    -------
    ModalAnalysis
        One entry per rigid-body mode (null vector of K), per oscillatory
        pair and per real root; 2 x DOFs eigenvalues accounted for.

    Raises
    ------
    ModelError
        If the matrices are not finite (parameters beyond float range), the
        mass matrix is not positive definite, the DOF rates span more than
        :data:`MAX_RATE_SPREAD`, or the eigenvalues cannot all be accounted
        for.
    """
    if not all(hasattr(model, a) for a in ("M", "C", "K")):
        raise ArgumentTypeError(f"model: expected a HalfVehicle (an object with mass, damping and stiffness "
                                f"matrices M, C, K), got {type(model).__name__} {describe(model)}")
    if getattr(model, "internal_coordinates", None) is not None and getattr(model, "_local", None) is not None:
        from .networks import network_modal_analysis   # networks: internal (massless) element coordinates

        return network_modal_analysis(model)
    M, C, K = (np.asarray(x, dtype=float) for x in (model.M, model.C, model.K))
    dofs = tuple(getattr(model, "dofs", DOFS))
    n = M.shape[0]
    if not (np.all(np.isfinite(M)) and np.all(np.isfinite(C)) and np.all(np.isfinite(K))):
        raise ModelError("vehicle parameters: the mass, damping or stiffness matrix is not finite; expected vehicle "
                         "parameters whose products stay within float range")
    try:
        L = np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        raise ModelError("vehicle parameters: the mass matrix is not positive definite") from None
    Li = scipy.linalg.solve_triangular(L, np.eye(n), lower=True)        # L^-1
    Kt = Li @ K @ Li.T
    Ct = Li @ C @ Li.T
    back = Li.T                                                          # q = L^-T y
    rates = np.concatenate([np.sqrt(np.abs(np.diag(Kt))), np.abs(np.diag(Ct))])
    rates = rates[rates > 0]
    if rates.size and not rates.max() <= MAX_RATE_SPREAD * rates.min():
        raise ModelError(f"vehicle parameters: they give DOF rates from {rates.min():.3g} to {rates.max():.3g} 1/s, "
                         f"a spread of {rates.max() / rates.min():.3g}; expected at most {MAX_RATE_SPREAD:g} "
                         f"(double precision cannot resolve the slow modes beside the fast ones)")
    Md = np.diag(M)

    modes = []
    NK = _null_space(Kt)                                  # rigid-body directions
    r = NK.shape[1]
    if r:
        a = _restricted_null_space(Ct, NK)                # of those, the free inertias (C too)
        N0 = NK @ a if a.size else np.zeros((n, 0))
        N0, _ = np.linalg.qr(N0) if N0.shape[1] else (N0, None)
    else:
        N0 = np.zeros((n, 0))
    r0 = N0.shape[1]
    # rigid-body modes: one per null vector of K; free inertias first
    if r0:
        rest = NK - N0 @ (N0.T @ NK)
        u, sv, _ = np.linalg.svd(rest, full_matrices=False)
        extra = u[:, sv > 1e-8] if sv.size else np.zeros((n, 0))
        rigid = np.hstack([N0, extra])[:, :r]
    else:
        rigid = NK
    for v in rigid.T:
        sh = _shares(Md, back @ v, dofs)
        dom, tied = _dominant(sh)
        modes.append(Mode(0.0, None, dom, "rigid-body", 0j, sh, tied))

    # deflate the free inertias exactly: y = N0 a + Q b, b'' = -Q^T Kt Q b - Q^T Ct Q b'
    if r0:
        Qfull, _ = np.linalg.qr(np.hstack([N0, np.eye(n)]))
        Q = Qfull[:, r0:n]
    else:
        Q = np.eye(n)
    m = Q.shape[1]
    Kr, Cr = Q.T @ Kt @ Q, Q.T @ Ct @ Q
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-Kr, -Cr]])
    B, T = scipy.linalg.matrix_balance(A)
    lam, yl, xb = scipy.linalg.eig(B, left=True, right=True)
    xr = T @ xb                                            # right eigenvectors of A
    # remaining zero eigenvalues: one per rigid-body direction not deflated (K null, C not)
    n_zero = r - r0
    order = np.argsort(np.abs(lam))
    zero_idx = set(order[:n_zero].tolist())
    # conditioning of each eigenvalue of the balanced matrix
    yx = np.abs(np.einsum("ij,ij->j", yl.conj(), xb))
    kappa = np.linalg.norm(yl, axis=0) * np.linalg.norm(xb, axis=0) / np.maximum(yx, 1e-300)
    xr = _span_repeated_roots(A, lam, xr, zero_idx, np.sqrt(Md)[:, None] * (back @ Q))
    lam = _refined_roots(lam, xr[:m], Kr, Cr, zero_idx)
    used = 0
    for i in range(lam.size):
        if i in zero_idx:
            used += 1
            continue
        l = complex(lam[i])
        tol = 64 * _EPS * abs(l) * max(kappa[i], 1.0)     # rounding of lambda: eps |lambda| kappa
        if abs(l.imag) <= tol and l.imag != 0:
            l = complex(l.real, 0.0)                        # a repeated real root split by rounding
        if abs(l.real) <= tol and l.imag != 0:
            l = complex(0.0, l.imag)                        # an undamped mode: Re is rounding only
        if l.imag < 0:
            continue                                        # the conjugate of a pair taken once
        phi = back @ (Q @ xr[:m, i])
        sh = _shares(Md, phi, dofs)
        dom, tied = _dominant(sh)
        if l.imag > 0:
            w = abs(l)
            modes.append(Mode(float(w / (2 * np.pi)), float(-l.real / w) + 0.0, dom, "oscillatory", l, sh, tied))
            used += 2
        else:
            tau = -1.0 / l.real if l.real != 0 else float("inf")
            modes.append(Mode(None, None, dom, "real", l, sh, tied, float(tau)))
            used += 1
    used += 2 * r0
    if used != 2 * n:
        raise ModelError(f"modal analysis: {used} of the {2 * n} eigenvalues accounted for; the modal "
                         f"classification failed for these parameters")
    rank = {k: i for i, k in enumerate(MODE_KINDS)}
    # frequencies (time constants) equal to 10 significant digits tie, and go in the DOFs' order: the two
    # bogies' pitch modes of a symmetric vehicle are one repeated root, split only by rounding
    modes.sort(key=lambda md: (rank[md.kind],
                               _tie(md.frequency_hz if md.kind == "oscillatory" else
                                    (-md.time_constant_s if md.kind == "real" else 0.0)),
                               dofs.index(md.dominant_dof)))
    return ModalAnalysis(tuple(modes), model.formulation)
