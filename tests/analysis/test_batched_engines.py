"""The batched track engines (analysis/batched: grid, residue, partial fractions, linear algebra) against
independent references: the covariance (Lyapunov) and frequency methods of a single design, closed forms.

The sweep and its sine engine are tested in tests/design/test_sweep.py."""


import numpy as np
import pytest

from railride._errors import ModelError, ParameterError, WeightingError
from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters
from railride.analysis.batched.affine import AffineHalfVehicle, stage_coefficients
from railride.analysis.batched.grid import GridEvaluator
from railride.analysis.batched.evaluator import ResponseEvaluator
from railride.analysis.cases import TrackCase
from railride.design.sweeps import sweep

P = VehicleParameters()
P_BASE = np.array([P.k_1x, P.c_1x, P.k_2x, P.c_2x])


# ------------------------------------------------------------------ track case
TRACK_DESIGNS = [(1.0, 1.0), (0.0, 0.0), (1.2, 3.0), (0.0, 1.0), (3.0, 0.2)]

# The exact reference is ride.py's lagged-covariance method (Lyapunov +
# matrix exponentials, rigid-body modes removed structurally): no frequency
# grid at all. The sweep's grid engine is track_response_rms's frequency
# engine on one shared grid (that of the base design: ripple resolved until
# the envelope left above holds less than 1e-6 of the variance, power-law
# quadrature, power-law tail); observed agreement ~3e-5, tolerance 2e-4 relative.
TRACK_RTOL = 2e-4


@pytest.mark.parametrize("output,weighting", [("theta_c_ddot", None), ("theta_b1_ddot", None),
                                              ("z_front_ddot", "sperling-vertical"),
                                              ("deflection_x2_front", None)])
def test_track_sweep_equals_covariance_reference(output, weighting):
    from railride.analysis.random_response import track_response_rms
    from railride.analysis.cases import TrackCase

    ev = ResponseEvaluator([(output, weighting)], TrackCase("erri-low", 120.0))
    theta = stage_coefficients(ev.model.base, [d[0] for d in TRACK_DESIGNS], [d[1] for d in TRACK_DESIGNS])
    got = ev.rms(theta)[0]
    for (wp, ws), g in zip(TRACK_DESIGNS, got):
        ref = track_response_rms(HalfVehicle(P.scaled(primary=wp, secondary=ws)), output, "erri-low", 120.0,
                                 weighting=weighting, method="covariance")
        assert g == pytest.approx(ref, rel=TRACK_RTOL), (wp, ws)


def test_track_sweep_equals_frequency_reference():
    # ride.py's default (frequency-domain, per-design grid): same integrand, different grids.
    from railride.analysis.random_response import track_response_rms

    r = sweep([1.0, 2.0], [0.5, 1.0], case=TrackCase("erri-low", 120.0))
    for i, wp in enumerate(r.primary):
        for j, ws in enumerate(r.secondary):
            ref = track_response_rms(HalfVehicle(P.scaled(primary=wp, secondary=ws)), "theta_c_ddot",
                                     "erri-low", 120.0)
            assert r.rms[i, j] == pytest.approx(ref, rel=TRACK_RTOL)


def test_track_modal_path_equals_direct_path():
    # Two paths of the grid ("frequency") engine: modal form (eigendecomposition)
    # and the direct solve used for ill-conditioned designs. Forcing every design to
    # the direct path (cond_limit=0) must give the same RMS to roundoff (rtol 1e-8).
    from railride.analysis.cases import TrackCase

    signals = ["theta_c_ddot", "theta_b2_ddot", "damper_force_x2_rear"]
    ev = ResponseEvaluator(signals, TrackCase("erri-low", 80.0), method="frequency")
    theta = stage_coefficients(ev.model.base, [0.3, 1.0, 2.5], [2.0, 1.0, 0.1])
    modal = ev.rms(theta)
    direct = ResponseEvaluator(signals, TrackCase("erri-low", 80.0), method="frequency",
                               cond_limit=0.0).rms(theta)
    np.testing.assert_allclose(modal, direct, rtol=1e-8)


@pytest.mark.parametrize("track,speed", [("erri-low", 120.0), ("fra-5", 200.0), ("erri-high", 40.0)])
@pytest.mark.parametrize("output,weighting", [("theta_c_ddot", None), ("z_front_ddot", "sperling-vertical"),
                                              ("theta_c_ddot", "We"), ("theta_b1_ddot", None)])
def test_grid_engine_is_the_ride_engine(track, speed, output, weighting):
    # One frequency-integration engine: the sweep's grid engine on its base
    # design uses the grid, ripple band, quadrature and tail of
    # track_response_rms(method="frequency"). Only the responses differ (modal
    # form vs the model's direct solve): roundoff, observed <= 2e-14; rtol 1e-10.
    from railride.analysis.random_response import track_response_rms
    from railride.analysis.cases import TrackCase

    ev = ResponseEvaluator([(output, weighting)], TrackCase(track, speed), method="frequency")
    got = ev.rms(ev.model.base[None])[0, 0]
    assert got == pytest.approx(track_response_rms(HalfVehicle(P), output, track, speed, weighting=weighting),
                                rel=1e-10)


def test_track_zero_weights_use_direct_path_and_stay_finite():
    r = sweep([0.0], [0.0, 1.0], case=TrackCase())
    assert np.all(np.isfinite(r.rms)) and np.all(r.rms > 0)


# ------------------------------------------------- track case: residue engine
def test_residue_variance_first_order_closed_form():
    # T_i = c_i / (s + a): the undelayed branch outputs have autocovariance
    # c_i c_j e^(-a |d|) / (2 a) (Fourier pair of 1/(w^2 + a^2)), so by hand
    # var = sum_ij c_i c_j e^(-a |tau_i - tau_j|) / (2 a). Roundoff only: rtol 1e-13.
    from railride.analysis.batched.partial_fractions import residue_variance

    a, c, tau = 3.0, np.array([1.0, -0.5, 2.0, 0.25]), np.array([0.0, 0.1, 0.7, 0.8])
    want = sum(c[i] * c[j] * np.exp(-a * abs(tau[i] - tau[j])) for i in range(4) for j in range(4)) / (2 * a)
    got = residue_variance([[-a]], c[None, :, None], tau)
    assert got[0] == pytest.approx(want, rel=1e-13)


def test_residue_variance_oscillator_lagged_covariance():
    # T = 1/(s^2 + 2 zeta w s + w^2), two wheels tau = (0, d), unit white noise:
    # textbook R(0) = 1/(4 zeta w^3), R(d) = R(0) e^(-zeta w d) (cos w_d d +
    # zeta w / w_d sin w_d d); var = 2 R(0) + 2 R(d). Complex residues
    # +-1/(2 j w_d) at -zeta w +- j w_d. Roundoff only: rtol 1e-12.
    from railride.analysis.batched.partial_fractions import residue_variance

    w, z, d = 2 * np.pi * 1.3, 0.07, 0.4
    wd = w * np.sqrt(1 - z ** 2)
    r0 = 1 / (4 * z * w ** 3)
    rd = r0 * np.exp(-z * w * d) * (np.cos(wd * d) + z * w / wd * np.sin(wd * d))
    lam = np.array([[-z * w + 1j * wd, -z * w - 1j * wd]])
    res = np.array([[[1 / (2j * wd), -1 / (2j * wd)]] * 2])
    assert residue_variance(lam, res, [0.0, d])[0] == pytest.approx(2 * r0 + 2 * rd, rel=1e-12)
    assert residue_variance(lam, res[:, :1], [0.0])[0] == pytest.approx(r0, rel=1e-12)


@pytest.mark.parametrize("poles,residues,delays,match", [
    ([[0.5]], [[[1.0]]], [0.0], "stable"),
    ([[-1.0]], [[[1.0], [1.0]]], [0.0], "shape"),
    ([[-1.0]], [[[1.0]]], [np.nan], "delays"),
])
def test_residue_variance_bad_input(poles, residues, delays, match):
    from railride.analysis.batched.partial_fractions import residue_variance

    with pytest.raises(ParameterError, match=match):
        residue_variance(poles, residues, delays)


def _no_fallback(monkeypatch):
    """Make the grid fallback fail loudly: the values must come from residues."""
    def boom(self, theta):
        raise AssertionError(f"grid fallback used for {theta.shape[0]} designs")
    monkeypatch.setattr(GridEvaluator, "_track_chunk", boom)   # the residue engine's fallback


def _covariance(wp, ws, output, weighting, speed, formulation="lagrange", theta=None, am=None):
    from railride.analysis.random_response import track_response_rms

    model = am.model(theta) if theta is not None else HalfVehicle(P.scaled(primary=wp, secondary=ws),
                                                                  formulation)
    return track_response_rms(model, output, "erri-low", speed, weighting=weighting, method="covariance")


# Residue engine against ride.py's covariance method: two exact methods
# (residues vs Lyapunov + expm), roundoff differences only. Observed <= 2e-9
# (We at 120 km/h); tolerance 1e-7.
RESIDUE_RTOL = 1e-7


@pytest.mark.parametrize("speed", [40.0, 120.0, 300.0])
@pytest.mark.parametrize("output,weighting", [("theta_c_ddot", None), ("theta_c_ddot", "We"),
                                              ("z_front_ddot", "sperling-vertical"), ("z_front_ddot", None),
                                              ("theta_b1_ddot", None), ("deflection_x2_front", None)])
def test_residue_engine_equals_covariance(monkeypatch, output, weighting, speed):
    from railride.analysis.cases import TrackCase

    _no_fallback(monkeypatch)
    designs = TRACK_DESIGNS if speed == 120.0 else TRACK_DESIGNS[:3]     # (0, 0) among them
    ev = ResponseEvaluator([(output, weighting)], TrackCase("erri-low", speed))
    assert ev.method == "residue"
    theta = stage_coefficients(ev.model.base, [d[0] for d in designs], [d[1] for d in designs])
    got = ev.rms(theta)[0]
    for (wp, ws), g in zip(designs, got):
        assert g == pytest.approx(_covariance(wp, ws, output, weighting, speed), rel=RESIDUE_RTOL), (wp, ws)


@pytest.mark.parametrize("speed,output,weighting", [(40.0, "theta_c_ddot", None), (120.0, "theta_c_ddot", "We"),
                                                    (300.0, "theta_b1_ddot", None),
                                                    (120.0, "z_front_ddot", "sperling-vertical")])
def test_residue_engine_equals_frequency_reference(monkeypatch, speed, output, weighting):
    # ride.py's frequency method (its own per-design grid, ripple tolerance 1e-4
    # of the variance, power-law quadrature) is itself off its covariance method
    # by up to 2.2e-4 on these cases (40 km/h, primary 0); tolerance 5e-4.
    from railride.analysis.random_response import track_response_rms

    _no_fallback(monkeypatch)
    r = sweep([0.0, 1.0, 2.5], [1.0], case=TrackCase("erri-low", speed), output=output, weighting=weighting)
    for i, wp in enumerate(r.primary):
        ref = track_response_rms(HalfVehicle(P.scaled(primary=wp, secondary=1.0)), output, "erri-low", speed,
                                 weighting=weighting, method="frequency")
        assert r.rms[i, 0] == pytest.approx(ref, rel=5e-4), wp


@pytest.mark.parametrize("formulation", ["lagrange", "paper"])
def test_residue_engine_single_zero_coefficients(monkeypatch, formulation):
    # One coefficient at a time at zero (variables "coefficients"): k = 0 with
    # c > 0 leaves a simple zero eigenvalue (a free position, damped velocity)
    # that the pitch acceleration does not see; c = 0 with k > 0 an undamped
    # spring. Exact against ride.py's covariance method (RESIDUE_RTOL).
    from railride.analysis.cases import TrackCase

    _no_fallback(monkeypatch)
    am = AffineHalfVehicle(formulation=formulation)
    weights = np.array([[0, 1, 1, 1], [1, 1, 0, 1], [0, 1, 0, 1], [1, 1, 1, 0], [0, 0, 1, 1], [1, 1, 0, 0.0]])
    theta = weights * am.base
    ev = ResponseEvaluator(["theta_c_ddot", "deflection_x2_rear"], TrackCase("erri-low", 120.0), am)
    got = ev.rms(theta)
    for t, g in zip(theta, got.T):
        for k, out in enumerate(["theta_c_ddot", "deflection_x2_rear"]):
            assert g[k] == pytest.approx(_covariance(0, 0, out, None, 120.0, theta=t, am=am), rel=RESIDUE_RTOL)


def test_rigid_body_modes_are_projected_out():
    # Hand count of free longitudinal translations: primary 0 and secondary 0
    # leave body and both bogies free (3: 18 - 2*3 = 12 states); primary 0
    # alone the whole vehicle (1: 16 states); secondary 0 alone the body
    # (1: 16); both > 0 none (18).
    from railride.analysis.cases import TrackCase

    ev = ResponseEvaluator(["theta_c_ddot"], TrackCase("erri-low", 120.0))
    theta = stage_coefficients(ev.model.base, [0.0, 0.0, 1.0, 1.0], [0.0, 1.0, 0.0, 1.0])
    orders = {}
    for idx, A, *_ in ev._track_systems(theta):     # one system per block of the model
        for i in idx:
            orders[int(i)] = orders.get(int(i), 0) + A.shape[1]
    assert orders == {0: 12, 1: 16, 2: 16, 3: 18}


def test_residue_fallback_on_coincident_poles(monkeypatch):
    # At V = 4.54706 rad/s / Omega_c the track filter's pole b V equals the real
    # pole of the Sperling weighting: the partial fractions blow up, the
    # accuracy test sends the design to the grid engine (tolerance TRACK_RTOL).
    import importlib

    sw = importlib.import_module("railride.analysis.batched.grid")
    pf = importlib.import_module("railride.analysis.batched.partial_fractions")

    calls = []
    grid = sw.GridEvaluator._track_chunk
    monkeypatch.setattr(sw.GridEvaluator, "_track_chunk",
                        lambda self, th: calls.append(th.shape[0]) or grid(self, th))
    speed = 4.54706382 / 0.8246 * 3.6
    pole = pf.weighting_fractions("sperling-vertical").poles
    assert np.min(np.abs(pole + 0.8246 * speed / 3.6)) < 1e-6
    r = sweep([1.0], [1.0], case=TrackCase("erri-low", speed), output="z_front_ddot", weighting="sperling-vertical")
    assert calls == [1]
    assert r.rms[0, 0] == pytest.approx(_covariance(1.0, 1.0, "z_front_ddot", "sperling-vertical", speed),
                                        rel=TRACK_RTOL)


def test_residue_fallback_everything_equals_grid_engine():
    # With an accuracy demand no design can meet (residue_rtol < 0), every design
    # goes to the grid engine: identical numbers to method="frequency" (same code,
    # rtol 1e-13).
    from railride.analysis.cases import TrackCase

    case = TrackCase("erri-low", 120.0)
    signals = [("theta_c_ddot", None), ("z_rear_ddot", "We")]
    theta = stage_coefficients(P_BASE, [0.0, 0.7, 2.0], [1.0, 0.4, 2.0])
    want = ResponseEvaluator(signals, case, method="frequency").rms(theta)
    got = ResponseEvaluator(signals, case, residue_rtol=-1.0).rms(theta)
    np.testing.assert_allclose(got, want, rtol=1e-13)


def test_unstable_design_is_inf():
    # The paper's printed equations without the longitudinal dampers are
    # unstable (ride.py's covariance method refuses it): the sweep gives inf.
    from railride.analysis.random_response import track_response_rms
    from railride.analysis.cases import TrackCase

    am = AffineHalfVehicle(formulation="paper")
    theta = np.array([1.0, 0.0, 1.0, 0.0]) * am.base
    with pytest.raises(ModelError, match="unstable"):
        track_response_rms(am.model(theta), "theta_c_ddot", "erri-low", 120.0, method="covariance")
    got = ResponseEvaluator(["theta_c_ddot"], TrackCase("erri-low", 120.0), am).rms(theta[None])
    assert np.isinf(got[0, 0])


def test_residue_signals_chunks_and_bookkeeping(monkeypatch):
    # Several signals (shared outputs, different weightings) in one evaluator
    # equal one evaluator per signal; chunking changes nothing (rtol 1e-13).
    from railride.analysis.cases import TrackCase

    _no_fallback(monkeypatch)
    case = TrackCase("erri-low", 160.0)
    signals = [("z_front_ddot", "sperling-vertical"), ("theta_c_ddot", "We"), ("z_front_ddot", None),
               ("theta_b2_ddot", None)]
    theta = stage_coefficients(P_BASE, np.linspace(0, 3, 7), np.linspace(3, 0, 7))
    both = ResponseEvaluator(signals, case).rms(theta, chunk_size=3)
    for k, s in enumerate(signals):
        one = ResponseEvaluator([s], case).rms(theta)
        np.testing.assert_allclose(both[k], one[0], rtol=1e-13)


def test_track_method_selection_and_bad_input():
    from railride._errors import TrackError
    from railride.analysis.cases import TrackCase

    assert ResponseEvaluator(["theta_c_ddot"], TrackCase("erri-high", 80.0)).method == "residue"
    # FRA has a sharp long-wavelength cut-off: no rational spectrum, the grid
    fra = ResponseEvaluator(["theta_c_ddot"], TrackCase("fra-4", 80.0))
    assert fra.method == "frequency"
    assert np.isfinite(fra.rms(stage_coefficients(P_BASE, [1.0], [1.0]))).all()
    with pytest.raises(TrackError, match="fra-4.*rational"):
        ResponseEvaluator(["theta_c_ddot"], TrackCase("fra-4", 80.0), method="residue")
    with pytest.raises(ParameterError, match="method.*auto, residue, frequency.*'exact'"):
        ResponseEvaluator(["theta_c_ddot"], TrackCase(), method="exact")
    with pytest.raises(ParameterError, match="frequency_hz"):
        ResponseEvaluator(["theta_c_ddot"], TrackCase(), frequency_hz=[1.0, 2.0], method="residue")
    with pytest.raises(WeightingError, match="Wx-unknown"):
        ResponseEvaluator([("theta_c_ddot", "Wx-unknown")], TrackCase())
    with pytest.raises(ParameterError, match="method"):
        sweep([1.0], [1.0], case=TrackCase(), method="exact")


def test_grid_engine_still_equals_covariance():
    # The previous default (method="frequency") keeps its stated accuracy (TRACK_RTOL).
    from railride.analysis.cases import TrackCase

    ev = ResponseEvaluator([("theta_c_ddot", "We")], TrackCase("erri-low", 120.0), method="frequency")
    theta = stage_coefficients(ev.model.base, [0.0, 1.2], [0.0, 3.0])
    for (wp, ws), g in zip([(0.0, 0.0), (1.2, 3.0)], ev.rms(theta)[0]):
        assert g == pytest.approx(_covariance(wp, ws, "theta_c_ddot", "We", 120.0), rel=TRACK_RTOL)


def test_modal_blocks_decouple_every_design():
    # The blocks are an exact symmetry of the model: for any design the
    # mass-normalised K and C rotated by Q have no coupling between blocks
    # (to roundoff, 1e-12 of the largest entry), Q is orthogonal, and the
    # symmetric Table 2 vehicle splits (more than one block). The printed
    # equations (formulation "paper") are not symmetric: one block.
    import numpy as np

    am = AffineHalfVehicle()
    Q, blocks = am.modal_blocks()
    assert len(blocks) > 1
    assert np.allclose(Q.T @ Q, np.eye(Q.shape[0]), atol=1e-13)
    rng = np.random.default_rng(3)
    theta = rng.uniform(0, 3, size=(5, 4)) * am.base
    K, C, _, _ = am.matrices(theta)
    hQ = Q / np.sqrt(am.m_diag)[:, None]
    for X in (K, C):
        Y = hQ.T @ X @ hQ
        scale = np.abs(Y).max()
        for b in blocks:
            Y[:, b, b] = 0.0
        assert np.abs(Y).max() <= 1e-12 * scale
    assert len(AffineHalfVehicle(formulation="paper").modal_blocks()[1]) == 1


def test_residue_engine_with_bending_modes_agrees_with_covariance():
    # The batch engine takes its DOFs from the model: with a flexible car body
    # (bending modes appended to the nine rigid DOFs) the residue engine
    # agrees with the independent lagged-covariance method of
    # track_response_rms to RESIDUE_RTOL, zero weights included. Skipped on a
    # tree without the flexible car body.
    car_body = pytest.importorskip("railride.vehicle.car_body")
    from railride.analysis.cases import TrackCase

    for freqs in ((9.0,), (9.0, 21.0)):
        am = AffineHalfVehicle(P.replace(car_body=car_body.CarBody(bending_frequencies=freqs)))
        assert am.M.shape[0] == 9 + len(freqs)
        signals = [("z_front_ddot", None), ("z_front_ddot", "sperling-vertical"), ("theta_c_ddot", None)]
        ev = ResponseEvaluator(signals, TrackCase("erri-low", 120.0), am, method="residue")
        theta = stage_coefficients(am.base, [0.0, 0.0, 1.0, 2.3], [0.0, 1.0, 0.0, 0.7])
        got = ev.rms(theta)
        for k, t in enumerate(theta):
            for j, (out, wt) in enumerate(signals):
                assert got[j, k] == pytest.approx(_covariance(0, 0, out, wt, 120.0, theta=t, am=am),
                                                  rel=RESIDUE_RTOL)


def test_residue_sum_over_half_the_poles_equals_the_full_sum():
    # The engine's conjugate-symmetry shortcut (outer sum over Im >= 0, twice the real part)
    # against the plain double sum over all poles, on random conjugate-closed pole sets with
    # real poles and a varying count of them per design, four delayed wheels (two lags
    # coincide, as on a vehicle with two equal bogies). Both are the same formula in exact
    # arithmetic: tolerance 1e-12 relative (roundoff of sums of ~100 terms).
    from railride.analysis.batched.partial_fractions import residue_terms

    rng = np.random.default_rng(11)
    n, pairs, reals = 40, 5, 4
    lam = -rng.uniform(0.5, 20, (n, pairs)) + 1j * rng.uniform(1, 60, (n, pairs))
    lam_r = -rng.uniform(0.5, 80, (n, reals))
    lam_r[::3, :2] = (lam[::3, :1] * np.array([1, 1.3])).real        # some designs: more real poles
    poles = np.concatenate([lam, lam.conj(), lam_r], axis=1)
    res = rng.normal(size=(n, 4, pairs)) + 1j * rng.normal(size=(n, 4, pairs))
    residues = np.concatenate([res, res.conj(), rng.normal(size=(n, 4, reals))], axis=2)
    delays = np.array([0.0, 0.075, 0.525, 0.6])
    full, bound_full = residue_terms(poles, residues, delays)
    half, bound_half = residue_terms(poles, residues, delays, conjugate=True)
    np.testing.assert_allclose(half, full, rtol=1e-12, atol=1e-12 * np.abs(bound_full).max())
    np.testing.assert_allclose(bound_half, bound_full, rtol=1e-12)


def test_modal_inputs_equal_the_inverse_of_the_eigenvectors():
    # (V^-1 B)^T and |V^-1|_F^2 without forming V^-1 equal numpy's inverse of V
    # (random symmetric positive K, C, random B; tolerance 1e-10: the conditioning of V).
    from railride.analysis.batched._linalg import modal_inputs as _modal_inputs

    rng = np.random.default_rng(6)
    X = rng.normal(size=(6, 5, 5))
    K = X @ np.swapaxes(X, 1, 2) * 50 + 5 * np.eye(5)
    Y = rng.normal(size=(6, 5, 5))
    C = Y @ np.swapaxes(Y, 1, 2)
    A = np.zeros((6, 10, 10))
    A[:, :5, 5:], A[:, 5:, :5], A[:, 5:, 5:] = np.eye(5), -K, -C
    B = rng.normal(size=(6, 10, 4))
    lam, V = np.linalg.eig(A)
    VB, nvi = _modal_inputs(A, B, lam, V)
    Vi = np.linalg.inv(V)
    ref = np.swapaxes(Vi @ B, 1, 2)
    assert np.abs(VB - ref).max() <= 1e-10 * np.abs(ref).max()
    np.testing.assert_allclose(nvi, (np.abs(Vi) ** 2).sum(axis=(1, 2)), rtol=1e-10)
    # an unsymmetric K (formulation "paper") takes the inverse
    A[:, 5, 1] -= 0.5
    lam, V = np.linalg.eig(A)
    VB, nvi = _modal_inputs(A, B, lam, V)
    Vi = np.linalg.inv(V)
    np.testing.assert_allclose(VB, np.swapaxes(Vi @ B, 1, 2), rtol=1e-10, atol=1e-12 * np.abs(VB).max())


def test_cholesky_margin_test_equals_the_smallest_eigenvalue():
    # _exceeds(S, shift) is lambda_min(S) > shift (eigvalsh), for symmetric S with
    # lambda_min at least 1e-6 away from the shift (far above the factorisation's roundoff),
    # including indefinite and singular S.
    from railride.analysis.batched._linalg import exceeds as _exceeds

    rng = np.random.default_rng(8)
    X = rng.normal(size=(3000, 5, 5))
    S = X @ np.swapaxes(X, 1, 2)
    low = np.linalg.eigvalsh(S)[:, 0]
    S = S + (rng.uniform(-1.0, 1.0, 3000) - low)[:, None, None] * np.eye(5)   # lambda_min in (-1, 1)
    S[:10] = 0.0                                                              # singular (rigid)
    lam = np.linalg.eigvalsh(S)[:, 0]
    for shift in (1e-9, 0.3, -0.5):
        keep = np.abs(lam - shift) > 1e-6
        assert keep.sum() > 2900
        np.testing.assert_array_equal(_exceeds(S, shift)[keep], (lam > shift)[keep])


@pytest.mark.parametrize("signals", [["theta_c_ddot"], ["z_c_ddot"], [("z_front_ddot", "Wb"), "theta_c_ddot"]])
def test_skipping_unseen_blocks_changes_nothing(monkeypatch, signals):
    # The residue engine leaves out the blocks no output sees (the body's pitch does not see
    # the bounce-like blocks and vice versa); with every block kept the RMS values are the
    # same to roundoff (1e-10 relative: the terms left out are ~1e-15 of the row).
    from railride.analysis.cases import TrackCase

    ev = ResponseEvaluator(signals, TrackCase("erri-low", 120.0), method="residue")
    if len(signals) == 1:
        assert len(ev._seen_blocks()) < len(ev._block_parts())      # something is skipped
    rng = np.random.default_rng(4)
    theta = stage_coefficients(ev.model.base, np.r_[0.0, 0.0, 1.0, rng.uniform(0, 3, 20)],
                               np.r_[0.0, 1.0, 0.0, rng.uniform(0, 3, 20)])
    got = ev.rms(theta)
    full = ResponseEvaluator(signals, TrackCase("erri-low", 120.0), method="residue")
    monkeypatch.setattr(full, "_seen_blocks", lambda: list(range(len(full._block_parts()))))
    np.testing.assert_allclose(got, full.rms(theta), rtol=1e-10)


def test_constant_block_decomposed_once_equals_per_design(monkeypatch):
    # The bounce-like block of the rigid model does not depend on the longitudinal weights:
    # decomposed once and broadcast, the RMS values equal those of one decomposition per
    # design (1e-10 relative: roundoff), zero weights included.
    from railride.analysis.cases import TrackCase

    signals = ["z_c_ddot", ("z_front_ddot", "sperling-vertical")]
    ev = ResponseEvaluator(signals, TrackCase("erri-low", 120.0), method="residue")
    assert ev._constant_blocks()                                     # something is reused
    rng = np.random.default_rng(9)
    theta = stage_coefficients(ev.model.base, np.r_[0.0, 0.0, 1.0, rng.uniform(0, 3, 20)],
                               np.r_[0.0, 1.0, 0.0, rng.uniform(0, 3, 20)])
    got = np.concatenate([ev.rms(theta[:7]), ev.rms(theta[7:])], axis=1)   # the cache across calls
    fresh = ResponseEvaluator(signals, TrackCase("erri-low", 120.0), method="residue")
    monkeypatch.setattr(fresh, "_constant_blocks", lambda: [])
    np.testing.assert_allclose(got, fresh.rms(theta), rtol=1e-10)
