"""Flexible car body: bending modes appended to the nine rigid DOFs.

References used as independent checks:

* the roots of ``cos x cosh x = 1`` tabulated by Blevins, *Formulas for
  Natural Frequency and Mode Shape* (1979), Table 8-1 (free-free beam):
  4.73004074, 7.85320462, 10.9956078, 14.1371655, 17.2787597;
* a Hermite-cubic finite-element beam with the two bogies attached,
  assembled in this file from the element matrices of a textbook (e.g.
  Przemieniecki, *Theory of Matrix Structural Analysis*, 1968) and the
  paper's deflections, in a frame with x REARWARD (away from bogie 1), with
  the Euler-Bernoulli kinematics ``u(z) = u_0 - z dw/dx`` for a point at
  height z above the neutral axis; nothing is taken from railride's model;
* energy: for a harmonic input, the mean power the wheels put in equals the
  mean power the dampers and the structural damping dissipate.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from railride.cli import main
from railride.comfort.filters import weighting
from railride.track.spectra import load_track, wheel_delays
from railride.vehicle.car_body import CarBody, ModeShapeTable, beam_shape, free_free_roots, read_mode_shapes
from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters
from railride.analysis.random_response import track_response_rms

BLEVINS = [4.73004074, 7.85320462, 10.9956078, 14.1371655, 17.2787597]
P0 = VehicleParameters()
L0 = math.sqrt(12 * P0.I_c / P0.m_c)          # default beam length, 24.98 m
F1, ZETA = 9.0, 0.02


def beam_frequencies(n, f1=F1):
    """Uniform-beam frequencies f_k = f_1 (beta_k / beta_1)^2 [Hz]; roots: Blevins, then (k + 1/2) pi."""
    roots = BLEVINS + [(k + 0.5) * math.pi for k in range(len(BLEVINS) + 1, n + 1)]   # exact to 1e-7 for k >= 6
    return [f1 * (roots[k] / roots[0]) ** 2 for k in range(n)]


def flexible(n=1, f1=F1, zeta=ZETA, **kw):
    return P0.replace(car_body=CarBody(beam_frequencies(n, f1), zeta, **kw))


def run(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


# ================================================================ closed form
def test_free_free_roots_match_the_tabulated_values():
    # Blevins gives 9 significant digits: tolerance 1e-8 relative.
    np.testing.assert_allclose(free_free_roots(5), BLEVINS, rtol=1e-8)
    x = free_free_roots(8)
    # cos x = 1/cosh x (the residual of cos x cosh x - 1 grows with cosh x: test this form)
    np.testing.assert_allclose(np.cos(x) - 1 / np.cosh(x), 0.0, atol=1e-13)
    np.testing.assert_allclose(x[5:], (np.arange(6, 9) + 0.5) * np.pi, atol=1e-6)   # -> (k + 1/2) pi


def test_beam_shapes_unit_mean_square_orthogonal_and_free_ends():
    s = np.linspace(0, 1, 20001)
    phi = np.array([beam_shape(k, s) for k in range(1, 6)])
    gram = np.trapezoid(phi[:, None, :] * phi[None, :, :], s, axis=-1)
    # integral of phi_i phi_j over s/L: identity (trapezoid, 2e4 intervals: error ~1e-8)
    np.testing.assert_allclose(gram, np.eye(5), atol=1e-6)
    # orthogonal to the rigid modes 1 and (s - 1/2)
    np.testing.assert_allclose(np.trapezoid(phi, s, axis=-1), 0, atol=1e-7)
    np.testing.assert_allclose(np.trapezoid(phi * (s - 0.5), s, axis=-1), 0, atol=1e-7)
    # |phi| = 2 at the free ends (closed form: cosh + cos - sigma (sinh + sin) -> 2 at s = 0)
    np.testing.assert_allclose(np.abs(phi[:, [0, -1]]), 2.0, rtol=1e-9)
    # free ends: bending moment (phi'') vanishes there
    for k in range(1, 6):
        np.testing.assert_allclose(beam_shape(k, [0.0, 1.0], 2), 0.0, atol=1e-7 * BLEVINS[k - 1] ** 2)
    # the slope is the derivative of the shape (central differences, h = 1e-5: error ~1e-9)
    h = 1e-5
    for k in range(1, 6):
        fd = (beam_shape(k, s[1:-1] + h) - beam_shape(k, s[1:-1] - h)) / (2 * h)
        np.testing.assert_allclose(beam_shape(k, s[1:-1], 1), fd, atol=1e-6 * BLEVINS[k - 1])
    # the beam equation phi'''' = (beta L)^4 phi, through phi'' twice differenced
    for k in range(1, 4):
        d2 = beam_shape(k, s, 2)
        d4 = np.gradient(np.gradient(d2, s), s)
        np.testing.assert_allclose(d4[100:-100], BLEVINS[k - 1] ** 4 * phi[k - 1, 100:-100],
                                   atol=1e-3 * BLEVINS[k - 1] ** 4)


def test_default_length_gives_the_body_pitch_inertia():
    body = CarBody([9.0])
    L = body.body_length(P0.m_c, P0.I_c)
    assert P0.m_c * L ** 2 / 12 == pytest.approx(P0.I_c, rel=1e-12)
    assert body.extent(P0.m_c, P0.I_c) == pytest.approx((-L / 2, L / 2))


# ================================================= independent FE assembly
def _hermite(xl, h):
    """Hermite shape functions and their x-derivatives at local position xl in [0, h]."""
    t = xl / h
    N = np.array([1 - 3 * t ** 2 + 2 * t ** 3, h * (t - 2 * t ** 2 + t ** 3), 3 * t ** 2 - 2 * t ** 3,
                  h * (-t ** 2 + t ** 3)])
    dN = np.array([(-6 * t + 6 * t ** 2) / h, 1 - 4 * t + 3 * t ** 2, (6 * t - 6 * t ** 2) / h,
                   -2 * t + 3 * t ** 2])
    return N, dN


class FEVehicle:
    """Uniform Euler-Bernoulli beam (n_el Hermite elements) + body x + two bogies.

    Frame: x rearward (bogie 1 at x = -l_c), z up. Beam DOFs per node
    (w, dw/dx); then x_c, then z_b1, x_b1, th_b1, z_b2, x_b2, th_b2 (bogie
    pitch positive when its front end rises, as in the paper). Inputs
    z_w1..z_w4, x_w1..x_w4. ``slope_sign=-1`` flips the plane-section term
    (to show the comparison can fail).
    """

    def __init__(self, p, f1=F1, zeta=ZETA, n_el=80, slope_sign=1.0, EI=None):
        L = math.sqrt(12 * p.I_c / p.m_c)
        rhoA = p.m_c / L
        if EI is None:
            EI = (2 * math.pi * f1) ** 2 * rhoA * L ** 4 / BLEVINS[0] ** 4
        self.L, self.n_el, self.h = L, n_el, L / n_el
        h = self.h
        nb = 2 * (n_el + 1)
        self.nb = nb
        n = nb + 7
        Mb, Kb = np.zeros((nb, nb)), np.zeros((nb, nb))
        ke = EI / h ** 3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                     [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
        me = rhoA * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                        [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
        for e in range(n_el):
            i = slice(2 * e, 2 * e + 4)
            Kb[i, i] += ke
            Mb[i, i] += me
        # structural damping: zeta on every flexible mode of the free beam
        from scipy.linalg import eigh

        w2, V = eigh(Kb, Mb)
        w = np.sqrt(np.clip(w2, 0, None))
        w[:2] = 0.0                                            # the two rigid modes
        self.free_free_hz = w[2:] / (2 * math.pi)
        Cb = Mb @ V @ np.diag(2 * zeta * w) @ V.T @ Mb
        M = np.zeros((n, n))
        K = np.zeros((n, n))
        C = np.zeros((n, n))
        M[:nb, :nb], K[:nb, :nb], C[:nb, :nb] = Mb, Kb, Cb
        ixc, zb, xb, tb = nb, [nb + 1, nb + 4], [nb + 2, nb + 5], [nb + 3, nb + 6]
        M[ixc, ixc] = p.m_c
        for j in range(2):
            M[zb[j], zb[j]] = M[xb[j], xb[j]] = p.m_b
            M[tb[j], tb[j]] = p.I_b
        self.idx = {"x_c": ixc, "z_b1": zb[0], "x_b1": xb[0], "theta_b1": tb[0],
                    "z_b2": zb[1], "x_b2": xb[1], "theta_b2": tb[1]}
        elems = []                                            # (k, c, a (n,), b (8,))
        for j, xp in enumerate((-p.l_c, +p.l_c)):             # bogie 1 is in front: x = -l_c
            Nw, dNw = self.interp(xp)
            a = np.zeros(n)
            a[zb[j]] = 1.0
            a[:nb] -= Nw                                      # z_b - w(x_p)
            elems.append((p.k_2z, p.c_2z, a, np.zeros(8)))
            # body point h_2c below the neutral axis: u = x_c - (-h_2c) dw/dx = x_c + h_2c dw/dx
            # bogie point h_2b above its centre: x_b - h_2b th_b d/dx... written as in the paper: x_b + h_2b th_b
            a = np.zeros(n)
            a[xb[j]], a[tb[j]], a[ixc] = 1.0, p.h_2b, -1.0
            a[:nb] -= slope_sign * p.h_2c * dNw
            elems.append((p.k_2x, p.c_2x, a, np.zeros(8)))
        # primary, as printed: z_w1 - z_b1 - l_b th_b1, z_w2 - z_b1 + l_b th_b1, ...; x_w - x_b + h_1b th_b
        for wi, j, sgn in ((0, 0, -1), (1, 0, +1), (2, 1, -1), (3, 1, +1)):
            a, b = np.zeros(n), np.zeros(8)
            a[zb[j]], a[tb[j]], b[wi] = -1.0, sgn * p.l_b, 1.0
            elems.append((p.k_1z, p.c_1z, a, b))
            a, b = np.zeros(n), np.zeros(8)
            a[xb[j]], a[tb[j]], b[4 + wi] = -1.0, p.h_1b, 1.0
            elems.append((p.k_1x, p.c_1x, a, b))
        Ku, Cu = np.zeros((n, 8)), np.zeros((n, 8))
        for k, c, a, b in elems:
            K += k * np.outer(a, a)
            C += c * np.outer(a, a)
            Ku -= k * np.outer(a, b)
            Cu -= c * np.outer(a, b)
        self.M, self.K, self.C, self.Ku, self.Cu = M, K, C, Ku, Cu

    def interp(self, x):
        """Rows giving w(x) and dw/dx from the beam DOFs (x rearward, from the centre)."""
        s = x + self.L / 2
        e = min(int(s // self.h), self.n_el - 1)
        N, dN = _hermite(s - e * self.h, self.h)
        Nw, dNw = np.zeros(self.nb), np.zeros(self.nb)
        Nw[2 * e:2 * e + 4], dNw[2 * e:2 * e + 4] = N, dN
        return Nw, dNw

    def floor_accel(self, f_hz, x, inputs=range(4)):
        """Vertical floor acceleration at x (rearward) per wheel input, shape (n_in, n_f)."""
        return self.floor_accels(f_hz, [x], inputs)[0]

    def floor_accels(self, f_hz, xs, inputs=range(4)):
        """:meth:`floor_accel` at several points from one solve per frequency, shape (n_x, n_in, n_f)."""
        w = 2 * np.pi * np.asarray(f_hz)
        Q = []
        for ws in np.array_split(w, max(1, w.size // 500)):      # ~0.2 GB of systems at a time
            Z = -(ws[:, None, None] ** 2) * self.M + 1j * ws[:, None, None] * self.C + self.K
            F = self.Ku[:, list(inputs)][None] + 1j * ws[:, None, None] * self.Cu[:, list(inputs)][None]
            Q.append(np.linalg.solve(Z, F))
        Q = np.concatenate(Q)
        out = []
        for x in xs:
            Nw, _ = self.interp(x)
            out.append((-(w[:, None] ** 2) * (Q[:, :self.nb, :].transpose(0, 2, 1) @ Nw)).T)
        return np.array(out)

    def frequencies_hz(self):
        from scipy.linalg import eigh

        return np.sqrt(np.clip(eigh(self.K, self.M, eigvals_only=True), 0, None)) / (2 * np.pi)


@pytest.fixture(scope="module")
def fe():
    return FEVehicle(P0)


def _model_undamped_hz(m):
    from scipy.linalg import eigh

    return np.sqrt(np.clip(eigh(m.K, m.M, eigvals_only=True), 0, None)) / (2 * np.pi)


def test_fe_beam_free_free_frequencies_follow_the_closed_form(fe):
    # 80 Hermite elements: discretisation error of the first modes ~1e-9 relative
    np.testing.assert_allclose(fe.free_free_hz[:4], beam_frequencies(4), rtol=1e-6)


def test_fe_assembly_natural_frequencies_match_the_modal_model(fe):
    fe_hz = fe.frequencies_hz()
    below = fe_hz[fe_hz < 20.0]
    assert below.size == 10                       # 9 suspension modes + first bending
    # Truncation: the modal model lacks the modes above N; a Ritz model errs on the
    # stiff side and converges as N grows. Measured max relative error: N = 1: 2.0e-4,
    # N = 3: 1.3e-4, N = 5: 2.4e-5; tolerance 1e-4 for N = 5.
    errs = []
    for n in (1, 3, 5):
        mod_hz = _model_undamped_hz(HalfVehicle(flexible(n)))[:below.size]
        errs.append(np.max(np.abs(mod_hz / below - 1)))
    assert errs[2] < 1e-4 and errs[2] < errs[1] < errs[0] < 1e-3, errs


def test_fe_assembly_floor_responses_match_the_modal_model(fe):
    f = np.geomspace(0.1, 20.0, 400)
    ins = ["z_w1", "z_w2", "z_w3", "z_w4"]
    # Error measure: max |H_modal - H_FE| over 0.1-20 Hz and the four wheels, divided by
    # max |H_FE|. The truncated modes add a quasi-static part that is largest at 20 Hz and
    # at the pivots, where the suspension's point forces act (the modal series of a point
    # load converges slowest there). Measured (N = 3, 5, 10): centre 3.3e-3, 1.0e-3, 2.0e-4;
    # xi = 3 m 1.3e-2, 3.1e-3, 2.7e-4; pivot -8.75 m 2.5e-2, 5.1e-3, 1.2e-3; xi = 12 m
    # 9.2e-3, 2.1e-3, 1.8e-4. The FE mesh itself: 80 vs 160 elements differ by 4e-7.
    # Tolerances: 1e-2 for N = 5, 2e-3 for N = 10, and the error must fall with N.
    points = (0.0, 3.0, -8.75, 12.0)
    refs = fe.floor_accels(f, [-xi for xi in points])  # test frame: x = -xi; one FE solve for all
    for xi, ref in zip(points, refs):
        errs = []
        for n in (3, 5, 10):
            got = HalfVehicle(flexible(n)).frequency_response(f, inputs=ins, outputs=[f"floor@{xi}"]).response[0]
            errs.append(np.max(np.abs(got - ref)) / np.max(np.abs(ref)))
        assert errs[1] < 1e-2 and errs[2] < 2e-3 and errs[2] < errs[1] < errs[0], (xi, errs)


def test_fe_slope_sign_is_seen_in_the_bogie_response(fe):
    """The slope coupling changes the longitudinal bogie response near the bending mode."""
    f = np.linspace(7.0, 11.0, 81)
    m = HalfVehicle(flexible(5))
    got = m.frequency_response(f, inputs=["z_w1"], outputs=["x_b1"]).response[0, 0]

    def fe_xb1(model):
        w = 2 * np.pi * f
        Z = -(w[:, None, None] ** 2) * model.M + 1j * w[:, None, None] * model.C + model.K
        Fv = model.Ku[:, 0][None] + 1j * w[:, None] * model.Cu[:, 0][None]
        return np.linalg.solve(Z, Fv[..., None])[:, model.idx["x_b1"], 0]

    right, wrong = fe_xb1(fe), fe_xb1(FEVehicle(P0, slope_sign=-1.0))
    e_right = np.max(np.abs(got - right)) / np.max(np.abs(right))
    e_wrong = np.max(np.abs(got - wrong)) / np.max(np.abs(right))
    assert e_right < 2e-3 and e_wrong > 10 * e_right, (e_right, e_wrong)


def test_stiff_fe_beam_recovers_the_rigid_model():
    stiff = FEVehicle(P0, f1=2000.0, n_el=20)
    f = np.geomspace(0.1, 20, 200)
    rigid = HalfVehicle().frequency_response(f, inputs=["z_w1"], outputs=["z_front_ddot"]).response[0, 0]
    ref = stiff.floor_accel(f, -P0.l_c, inputs=[0])[0]
    assert np.max(np.abs(rigid - ref)) / np.max(np.abs(rigid)) < 1e-3


# ============================================ ride number: model vs FE vs CLI
def _quadrature_rms(H, f, speed=120.0):
    """RMS of a Sperling-weighted output: sum over the 4 wheels, delays, ERRI-low. [m/s^2]"""
    tau = wheel_delays(P0, speed)
    Hc = np.sum(H * np.exp(-2j * np.pi * f[None, :] * tau[:, None]), axis=0)
    wt = weighting("sperling-vertical")
    s = 2j * np.pi * f
    W = np.polyval(wt.num[0][0], s) / np.polyval(wt.den[0][0], s)
    S = load_track("erri-low").temporal_psd(f, speed)
    return math.sqrt(np.trapezoid(np.abs(W * Hc) ** 2 * S, f))


@pytest.fixture(scope="module")
def ride_numbers(fe):
    from scipy.interpolate import CubicSpline

    f = np.linspace(0.01, 60.0, 24000)            # 2.5 mHz steps: resolves the 1.7 Hz delay ripple
    # The FE reference (169 DOFs, one dense complex solve per frequency) is solved directly at
    # 4,000 frequencies (15 mHz steps, >= 20 per half-power band of the 2 %-damped 9 Hz mode) and
    # its per-wheel response, smooth without the delays, interpolated by a cubic spline onto the
    # quadrature grid (the delays are applied exactly in _quadrature_rms). Measured against the
    # direct solve at 600 random grid frequencies: at most 1.2e-7 of the peak response; the RMS
    # differs from that of the all-direct 24,000-point solve by 2e-9 (relative), far below the
    # 1e-3 tolerance. Cost: 6x fewer FE solves (the direct grid was ~100 s of the suite, and its
    # 24,000 systems at once ~11 GB; floor_accels now solves 500 frequencies at a time).
    f_fe = np.linspace(0.01, 60.0, 4000)
    H_fe = CubicSpline(f_fe, fe.floor_accel(f_fe, 0.0), axis=1)(f)
    m = HalfVehicle(flexible(5))
    H_mod = m.frequency_response(f, inputs=["z_w1", "z_w2", "z_w3", "z_w4"], outputs=["z_centre_ddot"]).response[0]
    return _quadrature_rms(H_fe, f), _quadrature_rms(H_mod, f), m


@pytest.mark.slow                                  # the ride_numbers fixture: 4,000 FE solves
def test_centre_floor_sperling_rms_fe_vs_modal_vs_engine(ride_numbers):
    fe_rms, mod_rms, m = ride_numbers
    assert mod_rms == pytest.approx(fe_rms, rel=1e-3)       # truncation, as in the response test
    engine = track_response_rms(m, "z_centre_ddot", "erri-low", 120.0, weighting="sperling-vertical")
    # the engine's adaptive grid vs this fixed trapezoid (and the band above 60 Hz): 1e-3
    assert engine == pytest.approx(mod_rms, rel=1e-3)


def _beam_csv(path, n_modes, n_pts=201, L=L0):
    xi = np.linspace(-L / 2, L / 2, n_pts)
    s = (xi + L / 2) / L
    cols = [beam_shape(k, s) / math.sqrt(P0.m_c) for k in range(1, n_modes + 1)]   # unit modal mass
    lines = ["# beam shapes, unit modal mass", "xi [m]," + ",".join(f"mode_{k} [1/sqrt(kg)]" for k in range(1, n_modes + 1))]
    lines += [",".join(repr(float(v)) for v in row) for row in np.column_stack([xi, *cols])]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.slow                                  # the ride_numbers fixture: 4,000 FE solves
def test_cli_flags_toml_and_fe_table_give_the_same_centre_floor_number(tmp_path, capsys, ride_numbers):
    common = ["ride", "--track", "erri-low", "--speed", "120", "--output", "z_centre_ddot",
              "--weighting", "sperling-vertical", "--json"]
    rc, out, err = run(capsys, *common, "--bending", "9", "--bending-damping", "0.02")
    assert rc == 0 and err == ""
    flags = json.loads(out)["rms"]
    (tmp_path / "shapes").mkdir()
    _beam_csv(tmp_path / "shapes" / "beam.csv", 1)
    (tmp_path / "beam.toml").write_text("[vehicle]\nm_c = 40000.0\n\n[car_body]\nbending_frequencies = [9.0]\n"
                                        "bending_damping = 0.02\n")
    (tmp_path / "fe.toml").write_text("[car_body]\nbending_frequencies = [9.0]\nbending_damping = [0.02]\n"
                                      "mode_shapes = \"shapes/beam.csv\"\n")
    rc, out, _ = run(capsys, *common, "--vehicle", tmp_path / "beam.toml")
    toml = json.loads(out)["rms"]
    rc2, out, err = run(capsys, *common, "--vehicle", tmp_path / "fe.toml")
    assert rc == rc2 == 0, err
    table = json.loads(out)["rms"]
    assert toml == flags                                     # the same model, bit for bit
    # cubic spline of 201 samples (0.125 m apart): shape error ~1e-7, slope ~1e-6 -> rms to 1e-6
    assert table == pytest.approx(flags, rel=1e-6)
    # one mode vs the FE beam (all modes): the centre floor sees modes 1 and 3 only; mode 3
    # (58 Hz) adds ~ (f/58)^2 of the quasi-static deflection -> 1 %
    fe_rms = ride_numbers[0]
    assert flags == pytest.approx(fe_rms, rel=1e-2)
    rigid = json.loads(run(capsys, *common)[1])["rms"]
    assert flags > 1.1 * rigid                               # the bending mode is seen at the centre


def test_fe_table_matches_beam_model_in_matrices(tmp_path):
    table = read_mode_shapes(_beam_csv(tmp_path / "b.csv", 3))
    a = HalfVehicle(flexible(3))
    b = HalfVehicle(P0.replace(car_body=CarBody(beam_frequencies(3), ZETA, mode_shapes=table)))
    np.testing.assert_allclose(b.M, a.M, rtol=1e-14)
    # spline of the beam's shapes, 201 points: slopes at the pivots to ~1e-6 of their size
    np.testing.assert_allclose(b.K, a.K, rtol=1e-5, atol=1e-5 * np.abs(a.K).max())
    np.testing.assert_allclose(b.C, a.C, rtol=1e-5, atol=1e-5 * np.abs(a.C).max())
    body = b.params.car_body
    xi = np.linspace(-12, 12, 97)
    np.testing.assert_allclose(body.shapes(xi, P0.m_c, P0.I_c), a.params.car_body.shapes(xi, P0.m_c, P0.I_c),
                               atol=2e-6)
    np.testing.assert_allclose(body.shapes(xi, P0.m_c, P0.I_c, 1),
                               a.params.car_body.shapes(xi, P0.m_c, P0.I_c, 1), atol=2e-5)


# ===================================================== consistency checks
def test_energy_balance_harmonic():
    """Mean input power through the wheels = mean dissipated power (dampers + structure)."""
    p = flexible(3)
    m = HalfVehicle(p)
    body = p.car_body
    for f in (0.8, 5.0, 9.0, 14.0):
        w = 2 * np.pi * f
        U = np.array([1.0, 0.6j, -0.3, 0.2 + 0.1j, 0.1, 0, -0.05j, 0]) * 1e-3
        Q = m.frequency_response([f], outputs=list(m.dofs)).response[:, :, 0] @ U
        d = np.array([e.a @ Q + e.b @ U for e in m.elements])
        k = np.array([e.k for e in m.elements])
        c = np.array([e.c for e in m.elements])
        qb = Q[9:]
        c_modal = 2 * np.array(body.bending_damping) * (2 * np.pi * np.array(body.bending_frequencies)) * p.m_c
        p_diss = 0.5 * w ** 2 * (np.sum(c * np.abs(d) ** 2) + np.sum(c_modal * np.abs(qb) ** 2))
        # force of each element on the prescribed wheel motion: -(k + j w c) d along b
        F_w = -np.sum(((k + 1j * w * c) * d)[:, None] * np.array([e.b for e in m.elements]), axis=0)
        p_in = -0.5 * np.real(np.vdot(1j * w * U, F_w))
        assert p_in == pytest.approx(p_diss, rel=1e-9)


def test_statespace_matches_direct_solve():
    m = HalfVehicle(flexible(3))
    outs = ["z_centre_ddot", "floor@-8.75", "bending_1", "theta_c_ddot", "deflection_x2_front"]
    ins = ["z_w1", "z_w2", "z_w3", "z_w4"]
    sys = m.statespace(inputs=ins, outputs=outs)
    assert sys.nstates == 2 * 12 and "floor@-8p75" in sys.output_labels
    f = np.geomspace(0.1, 40, 60)
    H = sys(2j * np.pi * f)
    ref = m.frequency_response(f, inputs=ins, outputs=outs).response
    np.testing.assert_allclose(H, ref, rtol=1e-8, atol=1e-10 * np.abs(ref).max())
    tf = m.transfer_function("z_w2", "floor@-8.75")
    np.testing.assert_allclose(tf(2j * np.pi * f[::6]), ref[1, 1, ::6], rtol=1e-6)


def test_symmetric_matrices_and_modes_list_bending():
    m = HalfVehicle(flexible(2))
    assert m.dofs[-2:] == ("bending_1", "bending_2")
    for A in (m.M, m.C, m.K):
        np.testing.assert_allclose(A, A.T, atol=1e-9 * np.abs(A).max())
    labels = [(md.dominant_dof, md.frequency_hz) for md in m.modes().modes]
    b = dict((d, f) for d, f in labels if d.startswith("bending"))
    assert set(b) == {"bending_1", "bending_2"}
    assert b["bending_1"] == pytest.approx(9.0, rel=0.02)    # the suspension shifts it a little
    assert b["bending_2"] == pytest.approx(beam_frequencies(2)[1], rel=0.02)


@pytest.mark.parametrize("f1", [200.0, 2000.0])
def test_rigid_model_recovered_as_the_bending_frequency_grows(f1):
    f = np.geomspace(0.1, 20, 200)
    outs = ["z_centre_ddot", "z_front_ddot", "theta_c_ddot"]
    rigid = HalfVehicle().frequency_response(f, inputs=["z_w1"], outputs=outs).response[:, 0]
    flex = HalfVehicle(flexible(1, f1=f1)).frequency_response(f, inputs=["z_w1"], outputs=outs).response[:, 0]
    err = np.max(np.abs(flex - rigid), axis=1) / np.max(np.abs(rigid), axis=1)
    # quasi-static: the bending deflection under the suspension forces ~ (f_susp / f1)^2
    assert np.all(err < 30 * (20.0 / f1) ** 2) and np.all(err > 0)
    a = track_response_rms(HalfVehicle(), "z_centre_ddot", "erri-low", 120.0, weighting="sperling-vertical")
    b = track_response_rms(HalfVehicle(flexible(1, f1=f1)), "z_centre_ddot", "erri-low", 120.0,
                           weighting="sperling-vertical")
    assert b == pytest.approx(a, rel=30 * (20.0 / f1) ** 2)


def test_rigid_vehicle_unchanged_and_floor_output_is_rigid():
    m = HalfVehicle()
    assert m.M.shape == (9, 9) and m.dofs[-1] == "theta_b2"
    f = np.array([0.5, 2.0, 7.0])
    r = m.frequency_response(f, inputs=["z_w3"], outputs=["floor@8.75", "z_front_ddot", "floor@0", "z_centre_ddot"]).response
    np.testing.assert_array_equal(r[0], r[1])
    np.testing.assert_array_equal(r[2], r[3])
    assert VehicleParameters().to_dict() == {**flexible(1).to_dict(), "car_body": None}   # the same numbers


def test_toml_round_trip(tmp_path):
    p = flexible(2, length=24.0)
    path = tmp_path / "v.toml"
    p.to_toml(path)
    assert VehicleParameters.from_toml(path) == p


# =============================================================== bad input
@pytest.mark.parametrize("body, match", [
    (dict(bending_frequencies=[0.0]), r"bending_frequencies\[0\].*> 0 Hz.*got 0.0"),
    (dict(bending_frequencies=[9.0, float("nan")]), r"bending_frequencies\[1\].*got nan"),
    (dict(bending_frequencies=[9.0, -3.0]), r"bending_frequencies\[1\]"),
    (dict(bending_frequencies=[]), r"bending_frequencies: expected at least one"),
    (dict(bending_frequencies=[9.0], bending_damping=-0.1), r"bending_damping\[0\].*0 <= zeta < 1.*-0.1"),
    (dict(bending_frequencies=[9.0], bending_damping=1.0), r"bending_damping\[0\].*got 1.0"),
    (dict(bending_frequencies=[9.0, 20.0, 30.0], bending_damping=[0.02, 0.03]), r"one per bending frequency \(3\), got 2"),
    (dict(bending_frequencies=[9.0], length=0.0), r"car_body.length.*> 0 m"),
])
def test_bad_car_body_refused(body, match):
    with pytest.raises(ValueError, match=match):
        CarBody(**body)


def test_body_too_short_or_table_not_covering_the_pivots(tmp_path):
    with pytest.raises(ValueError, match=r"car_body.length = 17 m.*bogie pivots.*8.75"):
        P0.replace(car_body=CarBody([9.0], length=17.0))
    xi = np.linspace(-8.0, 8.0, 11)
    t = ModeShapeTable(tuple(xi), tuple((float(x ** 2),) for x in xi), "table")
    with pytest.raises(ValueError, match=r"covers xi = -8 .. 8 m.*8.75"):
        P0.replace(car_body=CarBody([9.0], mode_shapes=t))


def test_bad_tables_refused(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("xi,m1\n-12,1\n0,-1\n-5,0\n12,1\n")
    with pytest.raises(ValueError, match=r"strictly increasing.*0 followed by -5"):
        read_mode_shapes(bad)
    bad.write_text("xi,m1,m2\n-12,1,1\n-4,0,1\n4,0,1\n12,1\n")
    with pytest.raises(ValueError, match=r"line 5: expected 3 numbers, got 2"):
        read_mode_shapes(bad)
    good = _beam_csv(tmp_path / "g.csv", 2)
    with pytest.raises(ValueError, match=r"2 mode column\(s\); expected 1"):
        CarBody([9.0], mode_shapes=read_mode_shapes(good))
    # decreasing xi is read in reverse, the same table
    rows = good.read_text().splitlines()
    rev = tmp_path / "r.csv"
    rev.write_text("\n".join(rows[:2] + rows[2:][::-1]) + "\n")
    assert read_mode_shapes(rev).values == read_mode_shapes(good).values


def test_floor_outside_body_and_paper_formulation_refused(tmp_path):
    m = HalfVehicle(flexible(1))
    with pytest.raises(ValueError, match=r"floor@13.*xi = 13 m is outside the car body.*12.489996 m"):
        m.frequency_response([1.0], outputs=["floor@13"])
    t = read_mode_shapes(_beam_csv(tmp_path / "s.csv", 1, L=20.0))
    mt = HalfVehicle(P0.replace(car_body=CarBody([9.0], mode_shapes=t)))
    with pytest.raises(ValueError, match=r"floor@-10.5.*-10 m <= xi <= 10 m"):
        mt.frequency_response([1.0], outputs=["floor@-10.5"])
    with pytest.raises(ValueError, match=r"formulation 'paper'.*no car-body bending"):
        HalfVehicle(flexible(1), "paper")


@pytest.mark.parametrize("argv, match", [
    (["--bending", "0"], r"--bending\[0\]: expected a finite frequency > 0 Hz"),
    (["--bending", "nan"], r"--bending\[0\].*got nan"),
    (["--bending", "9,x"], r"--bending: expected a number or a comma list"),
    (["--bending", "9", "--bending-damping", "1.2"], r"--bending-damping\[0\].*got 1.2"),
    (["--bending", "9,20", "--bending-damping", "0.1,0.2,0.3"], r"--bending-damping: expected one damping ratio for all modes or one per bending frequency \(2\)"),
    (["--bending-damping", "0.02"], r"--bending-damping: expected --bending HZ or a vehicle file"),
    (["--bending", "9", "--formulation", "paper"], r"formulation 'paper'"),
])
def test_cli_bad_bending_one_line_exit_2(capsys, argv, match):
    rc, out, err = run(capsys, "modes", *argv, "--json")
    assert rc == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    import re

    assert re.search(match, err), err


def test_cli_bad_toml_tables_one_line_exit_2(tmp_path, capsys):
    (tmp_path / "s.csv").write_text("xi,m1\n-12,1\n0,-1\n-5,0\n12,1\n")
    cases = {
        "[car_body]\nbending_frequencies = [9.0]\nmode_shapes = \"s.csv\"\n": r"s.csv.*strictly increasing",
        "[car_body]\nbending_frequencies = [9.0, 12.0]\nbending_damping = [0.1, 0.1, 0.1]\n": r"one per bending frequency \(2\), got 3",
        "[car_body]\nbending_frequencies = [-1.0]\n": r"bending_frequencies\[0\].*-1.0",
        "[car_body]\nbending_frequency = [9.0]\n": r"unknown key 'bending_frequency'",
        "[car_body]\nbending_frequencies = [9.0]\nmode_shapes = \"nope.csv\"\n": r"nope.csv.*cannot be read",
    }
    for text, match in cases.items():
        (tmp_path / "v.toml").write_text(text)
        rc, out, err = run(capsys, "modes", "--vehicle", tmp_path / "v.toml", "--json")
        assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1, (text, err)
        import re

        assert re.search(match, err), (text, err)
    rc, out, err = run(capsys, "ride", "--track", "erri-low", "--speed", "120", "--output", "floor@20",
                       "--bending", "9", "--json")
    assert rc == 2 and "xi = 20 m is outside the car body" in err


def test_cli_modes_lists_bending(capsys):
    rc, out, _ = run(capsys, "modes", "--bending", "9,25", "--json")
    assert rc == 0
    dom = [md["dominant_dof"] for md in json.loads(out)["modes"]]
    assert "bending_1" in dom and "bending_2" in dom
    rc, out, _ = run(capsys, "model", "--bending", "9", "--json")
    d = json.loads(out)
    assert d["dofs"][-1] == "bending_1" and np.array(d["M"]).shape == (10, 10)


def test_sweep_with_the_car_body_equals_the_covariance_method(capsys):
    # the batch engine (residue) with one bending mode against the independent
    # Lyapunov covariance method of `ride` on the same vehicle (engines agree to 1e-7)
    rc, out, _ = run(capsys, "sweep", "--primary", "1:1:1", "--secondary", "1:1:1", "--case", "track",
                     "--output", "z_centre_ddot", "--weighting", "sperling-vertical", "--bending", "9", "--json")
    assert rc == 0
    swept = json.loads(out)["rms"][0][0]
    rc, out, _ = run(capsys, "ride", "--track", "erri-low", "--speed", "120", "--output", "z_centre_ddot",
                     "--weighting", "sperling-vertical", "--bending", "9", "--method", "covariance", "--json")
    assert rc == 0
    assert swept == pytest.approx(json.loads(out)["rms"], rel=1e-7)


# ==================================================== many modes (no overflow)
@pytest.mark.parametrize("k", [17, 226, 227, 600, 10_000])
def test_beam_shape_of_high_modes_is_finite_and_normalised(k):
    # Properties of every free-free mode, checked by independent quadrature, not by the formula:
    # phi = 2 at s = 0 and |phi| = 2 at s = L (the closed form's free-end value); the integral of phi^2
    # over s/L is 1 (unit modal mass scaled by m_c); phi is orthogonal to the rigid heave and pitch.
    # Simpson on 100 points per half wavelength of beta_k (and per 1/beta_k of the end layer):
    # error about (pi/100)^4 / 180 = 5e-9, well below the 1e-6 tolerance.
    x = free_free_roots(k)[-1]
    assert abs(math.cos(x)) <= 1e-15 * max(1.0, x)          # cos x cosh x = 1 -> cos x = 1/cosh x ~ 0
    from scipy.integrate import simpson

    n = 2 * int(50 * x / math.pi) + 1001
    s = np.linspace(0.0, 1.0, n)
    phi = beam_shape(k, s)
    assert np.all(np.isfinite(phi))
    assert phi[0] == pytest.approx(2.0, rel=1e-12) and abs(phi[-1]) == pytest.approx(2.0, rel=1e-12)
    assert simpson(phi ** 2, x=s) == pytest.approx(1.0, abs=1e-6)
    assert abs(simpson(phi, x=s)) < 1e-6 and abs(simpson(phi * (s - 0.5), x=s)) < 1e-6
    assert np.all(np.isfinite(beam_shape(k, s[:: max(1, n // 5000)], derivative=1)))


def test_roots_past_the_16th_are_the_asymptote():
    # Blevins: beta_k L -> (k + 1/2) pi; from k = 17 the gap 2 exp(-x) is below double precision,
    # so the brentq roots up to 16 must join the asymptote smoothly (k = 16 already within 1e-14).
    r = free_free_roots(20)
    assert r[15] == pytest.approx(16.5 * math.pi, rel=1e-14)
    np.testing.assert_array_equal(r[16:], [(k + 0.5) * math.pi for k in range(17, 21)])
