"""The 9-DOF model: hand-derived matrices, symmetry, energy, frequency response."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import solve_ivp

import control
from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters
from railride.vehicle.suspension import DOFS, WHEEL_INPUTS
from railride._errors import ImproperOutputError, ModelError, ParameterError

I = {d: i for i, d in enumerate(DOFS)}
J = {u: j for j, u in enumerate(WHEEL_INPUTS)}

ZERO_SUSPENSION = dict(k_1z=0, c_1z=0, k_1x=0, c_1x=0, k_2z=0, c_2z=0, k_2x=0, c_2x=0)


def test_secondary_vertical_elements_by_hand():
    # Only the two secondary vertical springs (k = 2.0, l_c = 3.0): deflections
    # z_b1 - z_c - 3 theta_c and z_b2 - z_c + 3 theta_c. Energy (k/2)(d1^2 + d2^2)
    # differentiated by hand:
    p = VehicleParameters(**{**ZERO_SUSPENSION, "k_2z": 2.0, "c_2z": 0.5, "l_c": 3.0})
    m = HalfVehicle(p)
    K = np.zeros((9, 9))
    K[I["z_c"], I["z_c"]] = 4.0
    K[I["theta_c"], I["theta_c"]] = 2 * 2.0 * 9.0          # 36
    K[I["z_c"], I["z_b1"]] = K[I["z_b1"], I["z_c"]] = -2.0
    K[I["z_c"], I["z_b2"]] = K[I["z_b2"], I["z_c"]] = -2.0
    K[I["theta_c"], I["z_b1"]] = K[I["z_b1"], I["theta_c"]] = -6.0
    K[I["theta_c"], I["z_b2"]] = K[I["z_b2"], I["theta_c"]] = +6.0
    K[I["z_b1"], I["z_b1"]] = K[I["z_b2"], I["z_b2"]] = 2.0
    np.testing.assert_allclose(m.K, K, atol=1e-12)
    np.testing.assert_allclose(m.C, K * 0.25, atol=1e-12)
    assert not m.K_u.any() and not m.C_u.any()


def test_one_bogie_primary_by_hand():
    # Front bogie on its two wheels: primary vertical k_1z = 5, c_1z = 7 and longitudinal
    # k_1x = 11, c_1x = 13; l_b = 2, h_1b = 0.5. Deflections z_w1 - z_b1 - 2 th, z_w2 - z_b1 + 2 th,
    # x_wi - x_b1 + 0.5 th.
    p = VehicleParameters(**{**ZERO_SUSPENSION, "k_1z": 5.0, "c_1z": 7.0, "k_1x": 11.0, "c_1x": 13.0,
                             "l_b": 2.0, "h_1b": 0.5})
    m = HalfVehicle(p)
    z, x, t = I["z_b1"], I["x_b1"], I["theta_b1"]
    blk = m.K[np.ix_([z, x, t], [z, x, t])]
    expected = np.array([[10.0, 0.0, 0.0],
                         [0.0, 22.0, -11.0],                 # 2 * 11 * (-1)(0.5)
                         [0.0, -11.0, 2 * 5 * 4 + 2 * 11 * 0.25]])
    np.testing.assert_allclose(blk, expected, atol=1e-12)
    # input terms (generalized forces per unit wheel displacement)
    np.testing.assert_allclose(m.K_u[[z, x, t], J["z_w1"]], [5.0, 0.0, 10.0])
    np.testing.assert_allclose(m.K_u[[z, x, t], J["z_w2"]], [5.0, 0.0, -10.0])
    np.testing.assert_allclose(m.K_u[[z, x, t], J["x_w1"]], [0.0, 11.0, -5.5])
    np.testing.assert_allclose(m.C_u[[z, x, t], J["x_w2"]], [0.0, 13.0, -6.5])
    np.testing.assert_allclose(m.C_u[[z, x, t], J["z_w1"]], [7.0, 0.0, 14.0])


def test_full_model_table2_entries_by_hand():
    m = HalfVehicle()
    K, C = m.K, m.C
    # Table 2 numbers, combined by hand
    assert K[I["z_c"], I["z_c"]] == pytest.approx(2 * 1.18e6)
    assert K[I["theta_c"], I["theta_c"]] == pytest.approx(2 * 1.18e6 * 8.75**2 + 2 * 1e6 * 0.8**2)  # 181 967 500
    assert K[I["x_c"], I["x_c"]] == pytest.approx(2e6)
    assert K[I["x_c"], I["theta_c"]] == pytest.approx(-2 * 1e6 * 0.8)
    assert K[I["theta_b1"], I["theta_b1"]] == pytest.approx(2 * 530000 * 1.25**2 + 2 * 340000 * 0.22**2 + 1e6 * 0.5**2)
    assert K[I["x_b1"], I["theta_b1"]] == pytest.approx(1e6 * 0.5 - 2 * 340000 * 0.22)
    assert K[I["theta_c"], I["theta_b1"]] == pytest.approx(1e6 * 0.8 * 0.5)
    assert K[I["theta_c"], I["x_b1"]] == pytest.approx(1e6 * 0.8)
    assert K[I["z_b1"], I["z_b1"]] == pytest.approx(1.18e6 + 2 * 530000)
    assert K[I["x_b2"], I["x_b2"]] == pytest.approx(1e6 + 2 * 340000)
    assert C[I["theta_c"], I["theta_c"]] == pytest.approx(2 * 39200 * 8.75**2 + 2 * 1e5 * 0.8**2)
    assert C[I["z_b2"], I["theta_c"]] == pytest.approx(39200 * 8.75)
    assert C[I["theta_b2"], I["theta_b2"]] == pytest.approx(2 * 90200 * 1.25**2 + 2 * 10000 * 0.22**2 + 1e5 * 0.25)
    np.testing.assert_allclose(np.diag(m.M), [40000, 40000, 2080000, 3040, 3040, 3930, 3040, 3040, 3930])
    assert m.K_u[I["theta_b2"], J["z_w4"]] == pytest.approx(-530000 * 1.25)
    assert m.C_u[I["x_b2"], J["x_w3"]] == pytest.approx(10000)


weights = st.floats(min_value=0.0, max_value=5.0, allow_nan=False)
positive = st.floats(min_value=1e-2, max_value=1e7, allow_nan=False)
nonneg = st.floats(min_value=0.0, max_value=1e7, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(m_c=positive, I_c=positive, l_c=st.floats(0.1, 20), m_b=positive, I_b=positive, l_b=st.floats(0.1, 3),
       k_1z=nonneg, c_1z=nonneg, k_1x=nonneg, c_1x=nonneg, k_2z=nonneg, c_2z=nonneg, k_2x=nonneg, c_2x=nonneg,
       h_2c=st.floats(0, 2), h_2b=st.floats(0, 2), h_1b=st.floats(0, 2), wp=weights, ws=weights)
def test_lagrange_matrices_symmetric_and_semidefinite(wp, ws, **kw):
    m = HalfVehicle(VehicleParameters(**kw).scaled(primary=wp, secondary=ws))
    for X in (m.M, m.C, m.K):
        np.testing.assert_allclose(X, X.T, rtol=0, atol=1e-9 * max(1.0, np.abs(X).max()))
        ev = np.linalg.eigvalsh(X)
        assert ev.min() >= -1e-9 * max(1.0, np.abs(ev).max())
    assert np.all(np.diag(m.M) > 0)


def test_paper_formulation_is_not_symmetric():
    p = HalfVehicle(formulation="paper")
    assert not np.allclose(p.K, p.K.T)
    # the asymmetry sits in the bogie pitch rows/columns coupled to the secondary longitudinal link
    asym = np.abs(p.K - p.K.T) > 1e-6
    rows = {DOFS[i] for i, j in zip(*np.nonzero(asym))}
    assert rows <= {"theta_b1", "theta_b2", "x_c", "theta_c", "x_b1", "x_b2"}
    assert "theta_b1" in rows and "theta_b2" in rows


def test_energy_balance_free_response():
    # With zero input, d/dt (T + V) = -2 R; integrate along a trajectory:
    # E(t) - E(0) = -int_0^t q_dot^T C q_dot dt.
    m = HalfVehicle()
    M, C, K = m.M, m.C, m.K
    Minv = np.linalg.inv(M)

    def rhs(t, y):
        q, v = y[:9], y[9:18]
        return np.concatenate([v, -Minv @ (C @ v + K @ q), [v @ C @ v]])

    rng = np.random.default_rng(1)
    y0 = np.concatenate([rng.normal(scale=0.01, size=9), rng.normal(scale=0.05, size=9), [0.0]])
    sol = solve_ivp(rhs, (0, 3.0), y0, rtol=1e-10, atol=1e-13, dense_output=True)
    for t in (0.5, 1.5, 3.0):
        y = sol.sol(t)
        q, v, diss = y[:9], y[9:18], y[18]
        E = 0.5 * v @ M @ v + 0.5 * q @ K @ q
        E0 = 0.5 * y0[9:18] @ M @ y0[9:18] + 0.5 * y0[:9] @ K @ y0[:9]
        # tolerance: integrator relative tolerance 1e-10 -> energy error ~1e-8 of E0
        assert E - E0 == pytest.approx(-diss, rel=1e-6, abs=1e-8 * E0)


def _direct(m, f, inp, out_dof_row):
    w = 2 * np.pi * f
    Z = -w**2 * m.M + 1j * w * m.C + m.K
    j = J[inp]
    q = np.linalg.solve(Z, m.K_u[:, j] + 1j * w * m.C_u[:, j])
    return q, w


@pytest.mark.parametrize("formulation", ["lagrange", "paper"])
def test_statespace_equals_direct_solve(formulation):
    m = HalfVehicle(formulation=formulation)
    outs = ["theta_c_ddot", "z_c_ddot", "x_c_ddot", "z_front_ddot", "z_b1", "theta_b2_dot", "deflection_x2_front"]
    sys = m.statespace(inputs=["z_w1", "z_w3"], outputs=outs)
    assert sys.input_labels == ["z_w1", "z_w3"] and sys.output_labels == outs
    freqs = np.array([0.3, 1.0, 2.7, 8.0, 25.0])
    H = control.frequency_response(sys, 2 * np.pi * freqs).complex  # (n_out, n_in, n_f)
    for k, f in enumerate(freqs):
        for col, inp in enumerate(["z_w1", "z_w3"]):
            q, w = _direct(m, f, inp, None)
            a = -w**2 * q
            v = 1j * w * q
            expect = {
                "theta_c_ddot": a[I["theta_c"]], "z_c_ddot": a[I["z_c"]], "x_c_ddot": a[I["x_c"]],
                "z_front_ddot": a[I["z_c"]] + 8.75 * a[I["theta_c"]], "z_b1": q[I["z_b1"]],
                "theta_b2_dot": v[I["theta_b2"]],
                "deflection_x2_front": q[I["x_b1"]] + 0.5 * q[I["theta_b1"]] - q[I["x_c"]] + 0.8 * q[I["theta_c"]],
            }
            for row, o in enumerate(outs):
                assert H[row, col, k] == pytest.approx(expect[o], rel=1e-9, abs=1e-12)


def test_improper_outputs():
    m = HalfVehicle()
    assert not m.is_proper("z_b1_ddot", "z_w1")
    assert m.is_proper("theta_c_ddot", "z_w1")
    assert m.is_proper("z_b2_ddot", "z_w1")        # wheel 1 does not act on bogie 2 directly
    with pytest.raises(ImproperOutputError, match="z_b1_ddot"):
        m.statespace(inputs=["z_w1"], outputs=["z_b1_ddot"])
    # velocity form holds it; H_vel(jw) * jw = H_disp(jw)
    sv = m.statespace(inputs=["z_w1"], outputs=["z_b1_ddot", "theta_c_ddot"], input_form="velocity")
    assert sv.input_labels == ["z_w1_dot"]
    f = np.array([0.5, 2.0, 10.0])
    Hv = control.frequency_response(sv, 2 * np.pi * f).complex[:, 0, :]
    Hd = m.frequency_response(f, ["z_w1"], ["z_b1_ddot", "theta_c_ddot"]).response[:, 0, :]
    np.testing.assert_allclose(Hv * (2j * np.pi * f), Hd, rtol=1e-9)
    # improper transfer function, exact
    tf = m.transfer_function("z_w1", "z_b1_ddot")
    for fk, hd in zip(f, Hd[0]):
        assert complex(tf(2j * np.pi * fk)) == pytest.approx(hd, rel=1e-6)
    q, w = _direct(m, 2.0, "z_w1", None)
    assert Hd[0, 1] == pytest.approx(-w**2 * q[I["z_b1"]], rel=1e-9)


def test_transfer_function_proper_matches():
    m = HalfVehicle()
    tf = m.transfer_function("z_w1", "theta_c_ddot")
    assert isinstance(tf, control.TransferFunction)
    for f in (0.5, 1.0, 3.0):
        q, w = _direct(m, f, "z_w1", None)
        assert complex(tf(2j * np.pi * f)) == pytest.approx(-w**2 * q[I["theta_c"]], rel=1e-6)


def test_default_statespace_has_body_outputs():
    s = HalfVehicle().statespace()
    assert s.input_labels == list(WHEEL_INPUTS)
    for o in ["z_c_ddot", "x_c_ddot", "theta_c_ddot", "z_front_ddot", "z_centre_ddot", "z_rear_ddot"]:
        assert o in s.output_labels
    assert "z_b1_ddot" not in s.output_labels
    assert s.nstates == 18


def test_zero_weights_rigid_body_modes_handled():
    m = HalfVehicle(VehicleParameters().scaled(primary=0, secondary=0))
    ma = m.modes()
    rigid = [md for md in ma.modes if md.kind == "rigid-body"]
    assert sorted(md.dominant_dof for md in rigid) == ["x_b1", "x_b2", "x_c"]
    assert all(md.frequency_hz == 0.0 and md.damping_ratio is None for md in rigid)
    assert ma.stable
    fr = m.frequency_response([0.5, 1.0, 5.0], ["z_w1"], ["theta_c_ddot", "x_c_ddot"])
    assert np.all(np.isfinite(fr.response))
    assert np.all(fr("x_c_ddot", "z_w1") == 0)           # longitudinal motion decoupled exactly
    s = m.statespace(inputs=["z_w1"], outputs=["theta_c_ddot"])
    assert np.all(np.isfinite(s.A))
    with pytest.raises(ModelError, match="singular"):
        m.frequency_response([0.0], ["x_w1"], ["x_c"])


def test_modes_table2_sanity():
    ma = HalfVehicle().modes()
    n_eig = sum(2 if md.kind == "oscillatory" else 1 for md in ma.modes)
    assert n_eig == 18
    # body bounce: with the bogies rigid the two secondary springs in series with the
    # primary pairs give k_eq = 2 / (1/k2z + 1/(2 k1z)); sqrt(k_eq / m_c) / 2 pi ~ 0.85 Hz
    keq = 2 / (1 / 1.18e6 + 1 / (2 * 530000))
    f_bounce = np.sqrt(keq / 40000) / (2 * np.pi)
    bounce = [md for md in ma.modes if md.dominant_dof == "z_c"][0]
    assert bounce.frequency_hz == pytest.approx(f_bounce, rel=0.10)  # damping shifts |lambda| a little


@pytest.mark.parametrize("call,match", [
    (lambda m: m.statespace(inputs=["z_w9"]), "input 'z_w9'"),
    (lambda m: m.statespace(outputs=["pitch"]), "output 'pitch'"),
    (lambda m: m.statespace(input_form="force"), "input_form"),
    (lambda m: m.frequency_response([-1.0]), "frequency_hz"),
    (lambda m: m.frequency_response([np.nan]), "frequency_hz"),
])
def test_model_bad_inputs(call, match):
    with pytest.raises((ModelError, ParameterError), match=match):
        call(HalfVehicle())


def test_bad_formulation():
    with pytest.raises(ParameterError, match="formulation"):
        HalfVehicle(formulation="newton")


def test_half_vehicle_implements_the_linear_model_interface():
    # vehicle.linear_model.LinearModel: what every layer above vehicle/ consumes of a model.
    from railride.analysis.batched.affine import AffineHalfVehicle
    from railride.vehicle.car_body import CarBody
    from railride.vehicle.linear_model import COORDINATE_KINDS, LinearModel

    m = HalfVehicle()
    assert isinstance(m, LinearModel) and not isinstance(control.ss(-1.0, 1.0, 1.0, 0.0), LinearModel)
    assert m.coordinate_kinds == ("rigid",) * 9 and set(m.coordinate_kinds) <= set(COORDINATE_KINDS)
    assert m.M_u is None and m.track_inputs == ("z_w1", "z_w2", "z_w3", "z_w4")
    p = m.params                                   # wheel offsets by hand: 0, 2 l_b, 2 l_c, 2 (l_c + l_b)
    assert m.wheel_offsets().tolist() == [0.0, 2 * p.l_b, 2 * p.l_c, 2 * p.l_c + 2 * p.l_b]
    flex = HalfVehicle(VehicleParameters().replace(car_body=CarBody([9.0, 20.0])))
    assert flex.coordinate_kinds == ("rigid",) * 9 + ("bending",) * 2
    # the batched engines take the model class: a subclass plugs in, anything else is refused
    class Other(HalfVehicle):
        pass
    assert AffineHalfVehicle(model_class=Other).model(AffineHalfVehicle().base).__class__ is Other
    with pytest.raises(ParameterError, match="model_class"):
        AffineHalfVehicle(model_class=lambda params, formulation: object())


@pytest.mark.parametrize("form", ["displacement", "velocity"])
def test_state_matrices_are_the_statespace_without_python_control(form):
    from railride.vehicle.model import HalfVehicle

    hv = HalfVehicle()
    outs = ["theta_c_ddot", "z_front_ddot", "z_c"]
    A, B, C, D, states, ins, names = hv.state_matrices(inputs=["z_w1", "z_w3"], outputs=outs, input_form=form)
    ss = hv.statespace(inputs=["z_w1", "z_w3"], outputs=outs, input_form=form)
    for mine, theirs in zip((A, B, C, D), (ss.A, ss.B, ss.C, ss.D)):
        np.testing.assert_array_equal(mine, np.asarray(theirs))        # the same arrays, bit for bit
    assert list(ss.state_labels) == list(states) and list(ss.input_labels) == list(ins)
    assert list(names) == outs


def test_the_track_grid_of_a_model_needs_no_python_control():
    # a sweep's worker builds this grid for a design the residue engine hands to the grid engine;
    # importing python-control there cost 1.3-2.4 s on the tail of a parallel sweep
    import subprocess
    import sys

    code = ("import sys\n"
            "from railride.vehicle.model import HalfVehicle\n"
            "from railride.analysis.random_response import shared_track_grid\n"
            "from railride.track import load_track\n"
            "f, hi = shared_track_grid(HalfVehicle(), [('theta_c_ddot', 'We')], load_track('erri-low'), 120.0)\n"
            "assert f.size > 100 and hi > 0\n"
            "print('control' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
