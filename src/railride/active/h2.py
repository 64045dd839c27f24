"""State-feedback H2 design as a convex LMI program (cvxpy).
"""

from __future__ import annotations
import warnings
import numpy as np
import scipy.linalg
from .._errors import OptimizationError
from .._validate import instance_of
from .plants import ActuatedPlant
from .problem import ControllerDesign, _as_matrix, _state_feedback_loop, design_problem
from .lqr import lqr_gain

__all__ = ['h2_lmi_gain', 'h2_lmi_design']



# ------------------------------------------------------------------- LMI
_TIGHT = {"CLARABEL": {"tol_gap_abs": 1e-9, "tol_gap_rel": 1e-9, "tol_feas": 1e-9,
                        "max_iter": 400},
          "SCS": {"eps": 1e-9, "max_iters": 200000}}



def h2_lmi_gain(A, B, C_z, D_zu, B_w=None, solver: str = "CLARABEL", scale: bool = True,
                tight: bool = True):
    """H2-optimal state feedback as a linear matrix inequality (cvxpy).

    Solves::

        minimize trace(Wv)
        over X = X^T > 0, Y, Wv = Wv^T
        s.t. A X + X A^T + B Y + Y^T B^T + B_w B_w^T <= 0
             [[Wv, C_z X + D_zu Y], [(C_z X + D_zu Y)^T, X]] >= 0

    and returns ``K = -Y X^-1`` (``u = -K x``, the LQR sign). With
    ``D_zu^T C_z = N`` etc. this is the LQR problem of :func:`lqr_gain`;
    the optimum ``trace(Wv)`` is the squared H2 norm from ``w`` to ``z``,
    the least any state feedback can reach, equal to ``trace(B_w^T P B_w)``.

    Parameters
    ----------
    A, B, C_z, D_zu : array_like
        The problem matrices (see :class:`DesignProblem`).
    B_w : array_like, optional
        Disturbance input; default the identity *in the scaled
        coordinates* (see ``scale``), which makes the optimal gain unique.
    solver : str
        cvxpy solver (``"CLARABEL"`` or ``"SCS"``).
    scale : bool
        Balance the state coordinates first (diagonal similarity from
        :func:`scipy.linalg.matrix_balance`) and normalize the cost: the
        vehicle's numbers span many decades.
    tight : bool
        Tight solver tolerances (1e-9; the default 1e-8 leaves gain errors of about 1 %): the gain is determined less well
        than the objective (the cost is flat along gains that act on weakly
        excited directions).

    Returns
    -------
    K : numpy.ndarray
        Gain, shape (m, n), ``u = -K x``.
    objective : float
        Optimal ``trace(Wv)`` (squared H2 norm) in the original coordinates
        with the ``B_w`` used.
    B_w : numpy.ndarray
        The disturbance input matrix used (original coordinates).

    Raises
    ------
    OptimizationError
        When the solver does not reach an optimal solution.
    """
    import cvxpy as cp

    A = _as_matrix("A", A)
    B = _as_matrix("B", B)
    Cz = _as_matrix("C_z", C_z)
    Dz = _as_matrix("D_zu", D_zu)
    n, m = B.shape
    if A.shape != (n, n) or Cz.shape[1] != n or Dz.shape != (Cz.shape[0], m):
        raise OptimizationError(f"A, B, C_z, D_zu: got shapes {A.shape}, {B.shape}, {Cz.shape}, {Dz.shape}; "
                                f"expected (n, n), (n, m), (p, n) and (p, m)")
    if B_w is not None and _as_matrix("B_w", B_w).shape[0] != n:
        raise OptimizationError(f"B_w: got shape {_as_matrix('B_w', B_w).shape}; expected {n} rows")
    if scale:
        _, (sc, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    else:
        sc = np.ones(n)
    T = np.diag(sc)                  # x = T xs
    Ti = np.diag(1.0 / sc)
    As, Bs, Cs = Ti @ A @ T, Ti @ B, Cz @ T
    Bws = np.eye(n) if B_w is None else Ti @ _as_matrix("B_w", B_w)
    Bw_used = T @ Bws
    # Normalize the actuator unit (u = su * us) and the cost (z = cnorm * zs).
    anorm = max(np.linalg.norm(As, 2), 1e-300)
    su = anorm / max(np.linalg.norm(Bs, 2), 1e-300)
    Bs_ = Bs * su
    cnorm = max(np.linalg.norm(np.hstack([Cs, Dz * su]), 2), 1e-300)
    Cs_, Dz_ = Cs / cnorm, Dz * su / cnorm
    As_, Bws_ = As, Bws
    p = Cs_.shape[0]
    X = cp.Variable((n, n), symmetric=True)
    Y = cp.Variable((m, n))
    Wv = cp.Variable((p, p), symmetric=True)
    G = As_ @ X + X @ As_.T + Bs_ @ Y + Y.T @ Bs_.T + Bws_ @ Bws_.T
    Z = Cs_ @ X + Dz_ @ Y
    cons = [(G + G.T) / 2 << 0, cp.bmat([[Wv, Z], [Z.T, X]]) >> 0, X >> 1e-9 * np.eye(n)]
    problem = cp.Problem(cp.Minimize(cp.trace(Wv)), cons)
    try:
        with warnings.catch_warnings():   # "inaccurate" is judged by the check below
            warnings.simplefilter("ignore", UserWarning)
            problem.solve(solver=solver, **(_TIGHT.get(solver, {}) if tight else {}))
    except cp.error.SolverError as exc:
        raise OptimizationError(f"solver {solver!r}: failed on the H2 LMI ({exc})") from None
    if problem.status not in ("optimal", "optimal_inaccurate") or X.value is None:
        raise OptimizationError(f"solver {solver!r}: H2 LMI status {problem.status!r}; expected 'optimal'")
    Xv, Yv = X.value, Y.value
    Ks_ = np.linalg.solve(Xv.T, Yv.T).T                 # u_s = Ks_ x_s
    K = -(su * Ks_) @ Ti
    objective = float(problem.value) * cnorm ** 2
    # A posteriori check, independent of any Riccati equation: the gain must
    # stabilize and achieve the LMI's bound (its true H2 cost, by Lyapunov).
    Acl, Ccl = A - B @ K, Cz - Dz @ K
    if np.max(np.linalg.eigvals(Acl).real) >= 0:
        raise OptimizationError(f"solver {solver!r}: the LMI gain does not stabilize (status "
                                f"{problem.status!r}); expected a stabilizing gain")
    Xc = scipy.linalg.solve_continuous_lyapunov(Acl, -Bw_used @ Bw_used.T)
    achieved = float(np.trace(Ccl @ Xc @ Ccl.T))
    if not abs(achieved / objective - 1.0) <= 1e-3:
        raise OptimizationError(f"solver {solver!r}: the LMI gain achieves H2^2 = {achieved:.6g}, "
                                f"not the bound {objective:.6g} (status {problem.status!r}); "
                                f"expected agreement to 1e-3")
    return K, objective, Bw_used



def h2_lmi_design(plant: ActuatedPlant, rho: float = 1.0, performance=None,
                  weighting="sperling-vertical", deflection_weight: float = 0.0,
                  solver: str = "CLARABEL") -> ControllerDesign:
    """H2-optimal state feedback from the LMI (same problem as :func:`lqr_design`).

    ``info`` holds ``lmi_objective`` (optimal trace, with the identity
    disturbance in balanced coordinates) and ``lqr_objective``
    (``trace(B_w^T P B_w)`` from the Riccati equation, same ``B_w``), and
    ``gain_difference`` (relative Frobenius distance to the LQR gain), and
    ``lmi_disturbance`` (the ``B_w`` used).

    Parameters
    ----------
    plant, rho, performance, weighting, deflection_weight
        The design problem, as in :func:`~railride.active.lqr.lqr_design`
        (weights [-]).
    solver : str
        cvxpy solver name.

    Returns
    -------
    ControllerDesign
        Controller ``"h2-lmi"``: the LMI gain on the design state, ``parameter`` = ``rho``.

    Raises
    ------
    ControllerError
        For bad weights or a problem the solver does not solve.
    """
    instance_of("plant", plant, ActuatedPlant, "an ActuatedPlant (actuated_plant)")
    prob = design_problem(plant, performance, weighting, rho, deflection_weight)
    K, obj, Bw = h2_lmi_gain(prob.A, prob.B, prob.C_z, prob.D_zu, solver=solver)
    Q, R, N = prob.weights
    K_lqr, P = lqr_gain(prob.A, prob.B, Q, R, N)
    info = {"lmi_objective": obj, "lqr_objective": float(np.trace(Bw.T @ P @ Bw)),
            "gain_difference": float(np.linalg.norm(K - K_lqr) / np.linalg.norm(K_lqr)),
            "lmi_disturbance": Bw}
    return ControllerDesign("h2-lmi", plant, _state_feedback_loop(plant, prob, K, "h2_lmi"), K, prob,
                            float(rho), info)
