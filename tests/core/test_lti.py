"""The shared state-space toolkit (_lti), validators (_validate) and the
frequency-integration engine's building blocks (analysis._spectral), against
hand-derived cases. Tolerances: roundoff only (rtol 1e-12) unless stated.
"""

import math

import numpy as np
import pytest

from railride._errors import ModelError, ParameterError, SignalError, WeightingError
from railride import _lti
from railride._validate import finite_signal, positive_float, sampling_rate
from railride.analysis._spectral import check_grid, integrate_psd, power_law_tail, psd_variance


def _H(A, B, C, D, E, s):
    return C @ np.linalg.solve(s * np.eye(A.shape[-1]) - A, B) + D + E * s


# ----------------------------------------------------------- realization
@pytest.mark.parametrize("m,c,k", [(2.0, 3.0, 8.0), (1.5e3, 2e4, 3e5)])
def test_second_order_realization_one_mass_base_excitation(m, c, k):
    # m x'' + c x' + k x = k u + c u': displacement H = (c s + k)/(m s^2 + c s + k),
    # acceleration s^2 times that, improper with E = c/m; force on the mass from
    # the spring-damper: k (u - x) + c (u' - x') = m x'' (same as m * acceleration).
    A, B, Cs, D, E = _lti.second_order_realization(
        [1.0 / m], [[k]], [[c]], [[k]], [[c]],
        [[1.0], [0.0]], [[0.0], [0.0]], [[0.0], [1.0]], [[0.0], [0.0]], [[0.0], [0.0]])
    assert E[0, 0] == 0.0 and E[1, 0] == pytest.approx(c / m, rel=1e-15)
    for w in (0.3, 2.0, 17.0):
        s = 1j * w
        hx = (c * s + k) / (m * s * s + c * s + k)
        H = _H(A, B, Cs, D, E, s)
        assert H[0, 0] == pytest.approx(hx, rel=1e-12)
        assert H[1, 0] == pytest.approx(s * s * hx, rel=1e-12)


def test_second_order_realization_batches_designs():
    # Two designs stacked equal the two built one at a time, exactly.
    K = np.array([[[8.0]], [[5.0]]])
    C = np.array([[[3.0]], [[0.5]]])
    rows = [np.ones((2, 1, 1)), np.zeros((2, 1, 1)), np.ones((2, 1, 1)), np.zeros((2, 1, 1)), np.zeros((2, 1, 1))]
    batched = _lti.second_order_realization(np.array([[0.5], [0.25]]), K, C, K, C, *rows)
    for i in range(2):
        one = _lti.second_order_realization(np.array([[0.5], [0.25]])[i], K[i], C[i], K[i], C[i],
                                            *(r[i] for r in rows))
        for a, b in zip(batched, one):
            np.testing.assert_array_equal(a[i], b)


def test_second_order_response_two_masses_by_hand():
    # Kernel _lti.second_order_response. Two masses in a chain, ground -(k1, c1)- m1 -(k2)- m2, the
    # ground moving by u, with an inerter b between the ground and m1 (the M_u term):
    # Z = [[k1 + k2 + s c1 + s^2 (m1 + b), -k2], [-k2, k2 + s^2 m2]], F = [k1 + s c1 + s^2 b, 0].
    # By Cramer's rule q2 = k2 F1 / det Z; outputs q2, q1'' and u-rate feedthrough 3 u'.
    m1, m2, k1, k2, c1, b = 2.0, 3.0, 50.0, 20.0, 4.0, 0.5
    M = np.diag([m1 + b, m2])
    K = np.array([[k1 + k2, -k2], [-k2, k2]])
    C = np.array([[c1, 0.0], [0.0, 0.0]])
    Ku, Cu, Mu = np.array([[k1], [0.0]]), np.array([[c1], [0.0]]), np.array([[b], [0.0]])
    Cq = np.array([[0.0, 1.0], [0.0, 0.0]])
    Ca = np.array([[0.0, 0.0], [1.0, 0.0]])
    Dv = np.array([[0.0], [3.0]])
    s = 2j * np.pi * np.array([0.3, 1.0, 7.0])
    Y = _lti.second_order_response(s, M, K, C, Ku, Cu, Cq, np.zeros((2, 2)), Ca, np.zeros((2, 1)), Dv, Mu)
    for i, si in enumerate(s):
        z11, z22 = k1 + k2 + si * c1 + si ** 2 * (m1 + b), k2 + si ** 2 * m2
        det = z11 * z22 - k2 ** 2
        f1 = k1 + si * c1 + si ** 2 * b
        q1, q2 = z22 * f1 / det, k2 * f1 / det
        assert Y[i, 0, 0] == pytest.approx(q2, rel=1e-12)
        assert Y[i, 1, 0] == pytest.approx(si ** 2 * q1 + 3.0 * si, rel=1e-12)
    # batched over designs (leading axis on the matrices), s a scalar: the same numbers
    Kb = np.stack([K, 2 * K])
    Yb = _lti.second_order_response(s[1], M, Kb, C, Ku, Cu, Cq, np.zeros((2, 2)), Ca, np.zeros((2, 1)), Dv, Mu)
    assert Yb.shape == (2, 2, 1) and Yb[0] == pytest.approx(Y[1], rel=1e-14)
    # a massless coordinate (singular M) is fine where the dynamic stiffness is regular:
    # u -(k)- node (no mass) -(c)- ground: node displacement k / (k + s c)
    Y0 = _lti.second_order_response(s, [[0.0]], [[k1]], [[c1]], [[k1]], [[0.0]], [[1.0]], [[0.0]], [[0.0]],
                                    [[0.0]], [[0.0]])
    assert Y0[:, 0, 0] == pytest.approx(k1 / (k1 + s * c1), rel=1e-14)


def test_cascade_and_series_by_hand():
    # 1/(s + 1) then 2/(s + 3): 2 / ((s + 1)(s + 3)); an empty cascade is unit gain.
    A, B, C, D = _lti.cascade_realization([([1.0], [1.0, 1.0]), ([2.0], [1.0, 3.0])])
    for s in (1j, 0.5 + 2j):
        assert _H(A, B, C, D, 0.0, s)[0, 0] == pytest.approx(2 / ((s + 1) * (s + 3)), rel=1e-12)
    A0, B0, C0, D0 = _lti.cascade_realization([])
    assert A0.shape == (0, 0) and D0[0, 0] == 1.0


def test_tf_realization_constant_and_improper():
    A, B, C, D = _lti.tf_realization([0.0, 3.0], [2.0])
    assert A.shape == (0, 0) and D[0, 0] == 1.5
    with pytest.raises(ModelError, match="improper"):
        _lti.tf_realization([1.0, 0.0, 0.0], [1.0, 1.0])
    with pytest.raises(WeightingError, match="weighting 'x': improper"):
        _lti.cascade_realization([([1.0, 0.0], [1.0])], "weighting 'x'", WeightingError)


def test_partial_fractions_by_hand():
    # 1/((s+1)(s+2)) = 1/(s+1) - 1/(s+2), as two sections.
    pf = _lti.PartialFractions.from_sections([([1.0], [1.0, 1.0]), ([1.0], [1.0, 2.0])])
    got = dict(zip(np.round(pf.poles.real, 12), pf.residues))
    assert got[-1.0] == pytest.approx(1.0, rel=1e-12) and got[-2.0] == pytest.approx(-1.0, rel=1e-12)
    assert pf(1j) == pytest.approx(1 / ((1j + 1) * (1j + 2)), rel=1e-14)
    with pytest.raises(ModelError, match="repeated poles"):
        _lti.PartialFractions.from_sections([([1.0], [1.0, 2.0, 1.0])])


# ------------------------------------------------------------- structure
def test_reachable_basis_and_minimal_realization_by_hand():
    # diag(-1, -2, -3) driven in its first two modes: Krylov [B, AB] has rank 2.
    A = np.diag([-1.0, -2.0, -3.0])
    V = _lti.reachable_basis(A, [[1.0], [1.0], [0.0]])
    assert V.shape == (3, 2)
    np.testing.assert_allclose(V.T @ V, np.eye(2), atol=1e-14)
    np.testing.assert_allclose(V[2], 0.0, atol=1e-15)
    # seen only through mode 1: H = 1/(s + 1), one state left
    Ar, Br, Cr = _lti.minimal_realization(A, [[1.0], [1.0], [1.0]], [[1.0, 0.0, 0.0]])
    assert Ar.shape == (1, 1)
    assert (Cr @ Br / (1j - Ar))[0, 0] == pytest.approx(1 / (1j + 1), rel=1e-12)


def test_pbh_on_the_double_integrator():
    # x1' = x2, x2' = u: a force input reaches both states; a "velocity kick" on
    # x1 alone does not reach x2 ([A, B] at 0 has rank 1). Position is
    # observable, velocity alone is not.
    A = [[0.0, 1.0], [0.0, 0.0]]
    assert _lti.pbh_marginal_mode(A, [[0.0], [1.0]], "right") is None
    assert _lti.pbh_marginal_mode(A, [[1.0], [0.0]], "right") == 0.0
    assert _lti.pbh_marginal_mode(A, [[1.0, 0.0]], "left") is None
    assert _lti.pbh_deficient(A, [[0.0, 1.0]], 0.0, "left")


def test_modal_form_against_a_direct_solve_and_its_conditioning_rule():
    # Kernel _lti.modal_form. A stable 3-state system with states of very different units
    # (entries 1e-3..1e4, the case balancing is for): C V (s - lam)^-1 V^-1 B equals
    # C (s I - A)^-1 B by a direct solve (independent), to roundoff times cond(V).
    A = np.array([[-2.0, 1e4, 0.0], [-1e-3, -3.0, 5e2], [0.0, -2e-3, -1.0]])
    B = np.array([[0.0], [1.0], [1e-2]])
    C = np.array([[1.0, 0.0, 1e3]])
    lam, CV, VB, ok = _lti.modal_form(A, B, C)
    assert ok
    for s in (0.1j, 1j, 30j):
        direct = C @ np.linalg.solve(s * np.eye(3) - A, B)
        assert (CV / (s - lam)) @ VB == pytest.approx(direct, rel=1e-10)
    # batched over designs; a defective A (Jordan block: V singular) is not usable, the other is
    J = np.array([[-1.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -2.0]])
    lam2, CV2, VB2, ok2 = _lti.modal_form(np.stack([A, J]), B, C)
    assert ok2.tolist() == [True, False] and np.isnan(VB2[1]).all()
    assert VB2[0] == pytest.approx(VB, rel=1e-14)
    # the rule's limit: cond(V) >= 1 always, so a limit of 0 refuses every system
    assert not _lti.modal_form(A, B, C, cond_limit=0.0)[3]
    # a non-finite A is not usable (and does not stop the batch)
    assert _lti.modal_form(np.stack([A, A * np.nan]), B, C)[3].tolist() == [True, False]


def test_marginal_modes_one_classifier_one_tolerance():
    # Kernel _lti.marginal_modes: the scale is the spectral radius of the eigenvalues given
    # together, max(1, max |lambda|); here |lambda| <= sqrt(16 + 4e-12...) ~ 4 by hand
    rho = 4.0
    tol = _lti.MARGINAL_RTOL * rho
    lam = np.array([-2 * tol, -0.5 * tol, 0.0, 0.5 * tol, 2 * tol, -4.0]) + np.array([3j] * 5 + [0])
    assert np.abs(lam).max() == pytest.approx(rho)
    marginal, unstable = _lti.marginal_modes(lam)
    assert marginal.tolist() == [False, True, True, True, True, False]
    assert unstable.tolist() == [False, False, False, False, True, False]
    # batched: one scale per design (leading axis): -1e-6 is marginal beside a 1e4 1/s pole only
    m2, u2 = _lti.marginal_modes(np.array([[-1e-6, -1.0], [-1e-6, -1e4]]))
    assert m2[:, 0].tolist() == [False, True] and not u2.any()
    # a slow, damped pole of a badly scaled closed loop (||A||_1 5.9e8, eigenvalues below
    # 1.2e3; analyses/lqr_active.py) is not marginal: the scale is not ||A||
    assert not _lti.marginal_modes(np.array([-0.135 + 0.132j, -1.19e3]))[0].any()
    # never below 1: a tiny system keeps an absolute floor
    assert _lti.marginal_modes(np.array([-1e-10, -1e-3]))[0].tolist() == [True, False]
    # the one tolerance is the defaults table's
    from railride._defaults import DEFAULTS
    assert _lti.MARGINAL_RTOL == DEFAULTS["marginal_rtol"]


def test_null_space_one_test_one_tolerance():
    """The one rigid-body null-space test, on hand-derived chains, and its one tolerance.

    Free-free chain of two unit masses and a spring k: K = k [[1, -1], [-1, 1]]
    has the rigid translation (1, 1)/sqrt(2) as its only null vector; grounding
    the first mass by k_g (K_11 = k + k_g) leaves none. The modal analysis's
    equilibration makes the answer independent of units (K times 1e6). The
    tolerance: a singular value at most NULL_RTOL times the largest is zero
    (diag(1, NULL_RTOL / 2): one null direction; diag(1, 2 NULL_RTOL): none).
    """
    from railride._defaults import DEFAULTS
    from railride.vehicle.modes import _null_space

    assert _lti.NULL_RTOL == DEFAULTS["null_rtol"] == 1e-10
    free = np.array([[1.0, -1.0], [-1.0, 1.0]])
    grounded = np.array([[2.0, -1.0], [-1.0, 1.0]])             # k_g = k
    count, Vh = _lti.null_space(free)
    assert int(count) == 1
    np.testing.assert_allclose(np.abs(Vh[-1]), [2 ** -0.5, 2 ** -0.5], rtol=1e-15)   # rounding of the SVD
    assert int(_lti.null_space(grounded)[0]) == 0
    for scale in (1.0, 1e6):                                     # N/m per kg: equilibrated, the same
        N = _null_space(scale * free)
        assert N.shape == (2, 1) and abs(abs(N[0, 0]) - 2 ** -0.5) <= 1e-15 and abs(N[0, 0] - N[1, 0]) <= 1e-15
        assert _null_space(scale * grounded).shape == (2, 0)
    # rigid-body directions of K and C together (the residue engine's stacked [K; C]):
    # K = C = free share (1, 1); a damper to the ground on mass 1 leaves none
    assert int(_lti.null_space(np.vstack([free, free]))[0]) == 1
    assert int(_lti.null_space(np.vstack([free, [[1.0, 0.0], [0.0, 0.0]]]))[0]) == 0
    # a stack of designs, each decided on its own scale
    assert _lti.null_space(np.stack([free, grounded, np.zeros((2, 2))]))[0].tolist() == [1, 0, 2]
    # the tolerance itself
    assert int(_lti.null_space(np.diag([1.0, _lti.NULL_RTOL / 2]))[0]) == 1
    assert int(_lti.null_space(np.diag([1.0, 2 * _lti.NULL_RTOL]))[0]) == 0


def test_marginal_eigenvalues_and_split():
    A = np.array([[0.0, 1.0], [0.0, -2.0]])          # eigenvalues 0 and -2
    assert _lti.marginal_eigenvalues(A).tolist() == [0.0]
    m, L, R = _lti.marginal_split(A, 1e-9)
    assert m == 1
    # left eigenvector of 0 is (1, 1/2), right is (1, 0); L R = 1, L A = 0, A R = 0
    assert (L @ R)[0, 0] == pytest.approx(1.0, rel=1e-14)
    np.testing.assert_allclose(L @ A, 0.0, atol=1e-14)
    np.testing.assert_allclose(A @ R, 0.0, atol=1e-14)
    assert L[0, 1] / L[0, 0] == pytest.approx(0.5, rel=1e-14)


def test_sine_steady_state_by_hand():
    # |H| = 5, A = 0.01 m, |W| = 2: peak 0.1, RMS 0.1 / sqrt(2)
    peak, rms = _lti.sine_steady_state(3 + 4j, 0.01, 2.0)
    assert float(peak) == pytest.approx(0.1, rel=1e-15)
    assert float(rms) == pytest.approx(0.1 / math.sqrt(2), rel=1e-15)


# ------------------------------------------------------------ validators
def test_validators():
    assert positive_float("amplitude", "0.5", "m") == 0.5
    for bad in (0, -1.0, math.nan, math.inf):
        with pytest.raises(ParameterError, match=r"amplitude: expected a finite number > 0 m, got"):
            positive_float("amplitude", bad, "m")
    with pytest.raises(ParameterError, match="speed_kmh: expected a number > 0 km/h, got 'x'"):
        positive_float("speed_kmh", "x", "km/h")
    with pytest.raises(SignalError, match="speed"):
        positive_float("speed", None, error=SignalError)
    assert sampling_rate(512) == 512.0
    with pytest.raises(SignalError, match=r"fs: got -1; expected a finite sampling rate > 0 \[Hz\]"):
        sampling_rate(-1)
    with pytest.raises(SignalError, match="fs: got 'a'; expected a sampling rate in Hz"):
        sampling_rate("a")
    assert finite_signal([1, 2]).dtype == float
    with pytest.raises(SignalError, match=r"x: got shape \(1, 2\); expected a non-empty 1-D array"):
        finite_signal([[1.0, 2.0]], "x")
    with pytest.raises(SignalError, match="a_w: sample 1 is nan; expected finite values"):
        finite_signal([0.0, math.nan])


# ------------------------------------------------- frequency-engine parts
def test_integrate_psd_is_exact_for_a_power_law_and_batches():
    # S = f^-2 on a log grid 1..10 Hz: the integral is 1 - 1/10 = 0.9 exactly for
    # the power-law rule (roundoff only); a second row 3 f^-2 gives 2.7.
    f = np.geomspace(1.0, 10.0, 21)
    S = np.vstack([f ** -2.0, 3 * f ** -2.0])
    got = integrate_psd(f, S)
    np.testing.assert_allclose(got, [0.9, 2.7], rtol=1e-12)
    assert integrate_psd(f, S[0]) == got[0]
    # from zero: one rectangle [0, f_0] of height S_0 = 1
    assert integrate_psd(f, S[0], from_zero=True) == pytest.approx(1.9, rel=1e-12)


def test_power_law_tail_by_hand():
    # envelope f^-3 up to 10 Hz: tail to infinity 10^-2 / 2, to 20 Hz (1/100 - 1/400) / 2;
    # f^-1 decays too slowly (p <= 1.05): unbounded.
    f = np.linspace(0.5, 10.0, 400)
    tail, p = power_law_tail(f, f ** -3.0, math.inf)
    assert float(p) == pytest.approx(3.0, rel=1e-3)      # interpolated at f_end / 3: 1e-3
    assert float(tail) == pytest.approx(0.005, rel=2e-3)
    assert float(power_law_tail(f, f ** -3.0, 20.0)[0]) == pytest.approx(0.00375, rel=2e-3)
    assert float(power_law_tail(f, f ** -3.0, 10.0)[0]) == 0.0
    assert math.isinf(float(power_law_tail(f, 1.0 / f, math.inf)[0]))
    var, t = psd_variance(f, f ** -3.0, f ** -3.0, math.inf, 0.5, math.inf)
    assert var == pytest.approx((0.5 ** -2 - 10.0 ** -2) / 2 + 0.005, rel=1e-4)


def test_check_grid():
    assert check_grid([0.0, 1.0]).tolist() == [0.0, 1.0]
    for bad in ([1.0], [2.0, 1.0], [-1.0, 1.0], [[0.0, 1.0]]):
        with pytest.raises(ParameterError, match="frequency_hz: expected an increasing grid"):
            check_grid(bad)


def _all_weighting_sections():
    from railride.comfort import filters

    return [(np.asarray(sec.b, float), np.asarray(sec.a, float))
            for name in filters.weighting_names() for sec in filters.analog_sections(name)]


def test_tf_realization_is_scipy_tf2ss_bit_for_bit():
    # the reference is scipy.signal.tf2ss itself: every section of every weighting, and random
    # proper sections of order 1 to 6 (numerator of every length up to the denominator's)
    import scipy.signal

    rng = np.random.default_rng(7)
    cases = _all_weighting_sections()
    for n in range(2, 8):
        for m in range(1, n + 1):
            cases.append((rng.normal(size=m) * 10.0 ** rng.uniform(-3, 3), rng.normal(size=n) * 10.0 ** rng.uniform(-3, 3)))
    assert len(cases) > 30
    for b, a in cases:
        got = _lti.tf_realization(b, a)
        ref = scipy.signal.tf2ss(b, a)
        for g, r in zip(got, ref):
            assert g.shape == r.shape and g.dtype == np.float64
            assert np.array_equal(g, r), (b, a)


def test_tf_realization_where_it_differs_from_tf2ss():
    # a tiny leading numerator coefficient is kept (tf2ss drops |b0 / a0| <= 1e-14 with a warning)
    A, B, C, D = _lti.tf_realization([1e-15, 1.0, 2.0], [1.0, 3.0, 2.0])
    assert D[0, 0] == 1e-15 and A.shape == (2, 2)
    np.testing.assert_array_equal(C, [[1.0 - 3e-15, 2.0 - 2e-15]])
    # a zero numerator: the zero system with the denominator's states (tf2ss: four empty arrays)
    A, B, C, D = _lti.tf_realization([0.0, 0.0], [2.0, 4.0, 6.0])
    assert A.shape == (2, 2) and B.shape == (2, 1) and C.shape == (1, 2) and D.shape == (1, 1)
    assert not C.any() and D[0, 0] == 0.0
    np.testing.assert_array_equal(A, [[-2.0, -3.0], [1.0, 0.0]])
