"""Suspension elements as networks, checked against computations written here.

The reference is the per-frequency dynamic-stiffness solve, written in this
file with no states:

    D(s) q = F(s) u,   D(s) = s^2 M + sum_e Z_e(s) g_e g_e^T,   F(s) = -sum_e Z_e(s) g_e b_e^T

with each network's Z_e(s) written in closed form here (spring k, damper c s,
inerter b s^2; parallel adds, series adds 1/Z). The element geometry g_e, b_e
(the deflections of Eqs. (2)-(10)) comes from ``elements()``, which
tests/vehicle/test_model.py and tests/vehicle/test_model_newton_euler.py check on their own.
"""

import subprocess
import sys

import numpy as np
import pytest

from railride._errors import ParameterError
from railride.vehicle.model import HalfVehicle
from railride.vehicle.networks import Networks, parse_network
from railride.vehicle.parameters import VehicleParameters
from railride.vehicle.suspension import elements

P0 = VehicleParameters()
GROUP = {("secondary", "z"): "secondary_vertical", ("primary", "z"): "primary_vertical",
         ("secondary", "x"): "secondary_longitudinal", ("primary", "x"): "primary_longitudinal"}


def par(*z):
    return sum(z)


def ser(*z):
    return 1.0 / sum(1.0 / x for x in z)


# network expression -> closed-form Z(s, p), both written by hand
CASES = {
    "inerter": ("secondary_vertical", "parallel(spring(k_2z), damper(c_2z), inerter(2000.0))",
                lambda s, p: par(p.k_2z, p.c_2z * s, 2000.0 * s ** 2)),
    "maxwell": ("secondary_longitudinal", "parallel(spring(k_2x), series(damper(c_2x), spring(5.0e6)))",
                lambda s, p: par(p.k_2x, ser(p.c_2x * s, 5.0e6))),
    "zener": ("secondary_vertical", "parallel(spring(k_2z), series(spring(2.0e6), damper(c_2z)))",
              lambda s, p: par(p.k_2z, ser(2.0e6, p.c_2z * s))),
    "inerter_on_mount": ("primary_vertical", "parallel(spring(k_1z), damper(c_1z), series(spring(1.0e6), inerter(50.0)))",
                         lambda s, p: par(p.k_1z, p.c_1z * s, ser(1.0e6, 50.0 * s ** 2))),
    "damped_mount": ("primary_vertical", "series(parallel(spring(k_1z), damper(c_1z)), parallel(spring(5.0e6), damper(2.0e5)))",
                     lambda s, p: ser(par(p.k_1z, p.c_1z * s), par(5.0e6, 2.0e5 * s))),
    "condensed": ("secondary_vertical",
                  "parallel(spring(k_2z), series(spring(3.0e6), parallel(spring(2.0e6), series(spring(1.0e6), damper(c_2z)))))",
                  lambda s, p: par(p.k_2z, ser(3.0e6, par(2.0e6, ser(1.0e6, p.c_2z * s))))),
    "inerter_layout_smith": ("secondary_vertical",
                             "parallel(spring(k_2z), series(damper(c_2z), inerter(b_2z = 3000.0), spring(4.0e6)))",
                             lambda s, p: par(p.k_2z, ser(p.c_2z * s, 3000.0 * s ** 2, 4.0e6))),
    "primary_maxwell": ("primary_longitudinal", "parallel(spring(k_1x), series(damper(c_1x), spring(2.0e6)))",
                        lambda s, p: par(p.k_1x, ser(p.c_1x * s, 2.0e6))),
}


def default_z(e, p):
    k, c = {("secondary", "z"): (p.k_2z, p.c_2z), ("primary", "z"): (p.k_1z, p.c_1z),
            ("secondary", "x"): (p.k_2x, p.c_2x), ("primary", "x"): (p.k_1x, p.c_1x)}[(e.stage, e.direction)]
    return lambda s: k + c * s


def reference_response(p, zs, f, inputs, out_row):
    """q(s) per unit wheel input by the dynamic-stiffness solve; out_row(s, q) -> output, shape (n_f, n_in)."""
    els = elements(p)
    M = np.diag([p.m_c, p.m_c, p.I_c, p.m_b, p.m_b, p.I_b, p.m_b, p.m_b, p.I_b])
    names = ("z_w1", "z_w2", "z_w3", "z_w4", "x_w1", "x_w2", "x_w3", "x_w4")
    cols = [names.index(u) for u in inputs]
    s = 2j * np.pi * np.asarray(f, dtype=float)[:, None, None]
    D = s ** 2 * M
    F = np.zeros((s.shape[0], 9, len(cols)), complex)
    for e in els:
        z = zs.get(GROUP[(e.stage, e.direction)], default_z(e, p))(s)
        D = D + z * np.outer(e.a, e.a)
        F = F - z * np.outer(e.a, e.b[cols])
    q = np.linalg.solve(D, F)                         # (n_f, 9, n_in)
    return out_row(s[:, 0, 0, None], q.transpose(1, 0, 2))


def floor_front(p):
    return lambda s, q: s ** 2 * (q[0] + p.l_c * q[2])


def ss_response(sys, f):
    A, B, C, D = (np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D))
    out = []
    for fk in f:
        s = 2j * np.pi * fk
        out.append(C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D)
    return np.array(out)


F_GRID = np.array([0.1, 0.5, 0.9, 1.7, 3.0, 6.0, 12.0, 25.0, 50.0])


@pytest.mark.parametrize("case", sorted(CASES))
def test_state_space_matches_dynamic_stiffness_solve(case):
    """The realization (velocity form, so improper outputs too) against the state-free solve.

    Tolerance 1e-8 relative to the largest response: the reference is one 9x9
    complex solve per frequency (error ~1e-13); the state space solves a
    system of up to ~40 states whose stiff internal nodes (4 MN/m on 3 t)
    cost a few digits of conditioning.
    """
    group, expr, z = CASES[case]
    p = VehicleParameters(networks={group: expr})
    m = HalfVehicle(p)
    ins = ["z_w1", "z_w3", "x_w2"]
    outputs = ["z_front_ddot", "theta_c_ddot", "x_c_ddot"]
    sys = m.statespace(inputs=ins, outputs=outputs, input_form="velocity")
    H = ss_response(sys, F_GRID) * (2j * np.pi * F_GRID)[:, None, None]     # velocity input -> per unit displacement
    rows = {"z_front_ddot": floor_front(p), "theta_c_ddot": lambda s, q: s ** 2 * q[2],
            "x_c_ddot": lambda s, q: s ** 2 * q[1]}
    for i, o in enumerate(outputs):
        ref = reference_response(p, {group: lambda s: z(s, p)}, F_GRID, ins, rows[o])
        scale = np.abs(ref).max()
        assert np.allclose(H[:, i, :], ref, rtol=0, atol=1e-8 * scale), (case, o)
        # and the model's own direct solve over the internal coordinates
        fr = m.frequency_response(F_GRID, inputs=ins, outputs=[o]).response[0]
        assert np.allclose(fr.T, ref, rtol=0, atol=1e-10 * scale), (case, o)


def test_library_dynamic_stiffness_matches_closed_form():
    s = 2j * np.pi * np.array([0.01, 0.3, 2.0, 40.0])      # not 0: the closed forms here divide by Z
    for case, (group, expr, z) in CASES.items():
        got = parse_network(group, expr).dynamic_stiffness(s, P0)
        assert np.allclose(got, z(s, P0), rtol=1e-13), case


@pytest.mark.parametrize("case", sorted(CASES))
def test_passive_network_absorbs_power(case):
    """Power absorbed over a cycle, (omega / 2) Im Z(j omega) |X|^2, is >= 0.

    Z here is that of the realization: the local matrices condensed onto the
    terminal (Schur complement, written here), not the library's Z.
    """
    group, expr, z = CASES[case]
    K, C, B = parse_network(group, expr).realization(P0)
    for f in np.logspace(-2, 3, 200):
        w = 2 * np.pi * f
        Dl = K + 1j * w * C - w ** 2 * B
        zt = Dl[0, 0] - (Dl[0, 1:] @ np.linalg.solve(Dl[1:, 1:], Dl[1:, 0]) if K.shape[0] > 1 else 0.0)
        assert np.isclose(zt, z(1j * w, P0), rtol=1e-9), (case, f)
        assert 0.5 * w * zt.imag >= -1e-9 * abs(zt) * w, (case, f)
    # the local matrices of a passive network are positive semi-definite
    for m in (K, C, B):
        assert np.linalg.eigvalsh(m).min() >= -1e-9 * max(np.abs(m).max(), 1.0)


def test_default_expression_is_today_bit_for_bit():
    same = VehicleParameters(networks={g: f"parallel(spring({k}), damper({c}))" for g, (k, c) in
                                       {"secondary_vertical": ("k_2z", "c_2z"), "primary_vertical": ("k_1z", "c_1z"),
                                        "secondary_longitudinal": ("k_2x", "c_2x"),
                                        "primary_longitudinal": ("k_1x", "c_1x")}.items()})
    assert same.networks is None and same == P0
    a, b = HalfVehicle(same), HalfVehicle(P0)
    for name in ("M", "C", "K", "K_u", "C_u"):
        assert np.array_equal(getattr(a, name), getattr(b, name))


def test_reordered_default_through_the_network_path():
    """The same element written the other way round takes the network path; same numbers to rounding."""
    p = VehicleParameters(networks={"secondary_vertical": "parallel(damper(c_2z), spring(k_2z))"})
    m, m0 = HalfVehicle(p), HalfVehicle(P0)
    assert m._local is not None and m.dofs == m0.dofs
    s, s0 = (x.statespace(inputs=["z_w1"], outputs=["z_front_ddot"], input_form="velocity") for x in (m, m0))
    assert np.allclose(ss_response(s, F_GRID), ss_response(s0, F_GRID), rtol=1e-12, atol=0)


def test_stiff_end_mount_recovers_todays_model():
    """series(damper(c), spring(k_s)) -> damper(c) as k_s -> inf, with the error O(c w / k_s).

    Z = c s k_s / (k_s + c s) = c s (1 - c s / k_s + ...): the element force
    changes by c w / k_s relative, 3e-5 at 50 Hz for c_2x = 1e5 N s/m and
    k_s = 1e12 N/m, so "today's numbers to 1e-9" holds only where
    c w / k_s < 1e-9. Checked: the response differs from today's by less than
    c_2x w_max / k_s of its largest value, and the difference falls as
    1 / k_s (ratio 100 +/- 1 % between 1e10 and 1e12: first order). The
    ride RMS by the frequency method agrees to 1e-5, that method's own
    tolerance (its grid follows the poles, and the stiff node adds one), at
    k_s = 1e10 N/m.
    """
    from railride.analysis.random_response import track_response_rms

    m0 = HalfVehicle(P0)
    outs, ins = ["z_front_ddot", "theta_c_ddot"], ["z_w1", "z_w2", "z_w3", "z_w4", "x_w1"]
    fr0 = m0.frequency_response(F_GRID, outputs=outs, inputs=ins).response
    diffs, models = [], []
    for ks in (1e10, 1e12):
        p = VehicleParameters(networks={
            "secondary_longitudinal": f"parallel(spring(k_2x), series(damper(c_2x), spring({ks!r})))",
            "primary_longitudinal": f"parallel(spring(k_1x), series(damper(c_1x), spring({ks!r})))"})
        m = HalfVehicle(p)
        fr = m.frequency_response(F_GRID, outputs=outs, inputs=ins).response
        d = np.abs(fr - fr0).max() / np.abs(fr0).max()
        assert d < P0.c_2x * 2 * np.pi * F_GRID.max() / ks
        diffs.append(d)
        models.append(m)
    assert diffs[0] / diffs[1] == pytest.approx(100.0, rel=0.01)
    # the RMS at 1e10 N/m: at 1e12 the internal rate (1e7 1/s) makes the engine's marginal-mode test,
    # relative to the largest rate, take the vehicle modes for marginal ones
    r = track_response_rms(models[0], "z_front_ddot", "erri-low", 120.0, weighting="sperling-vertical")
    r0 = track_response_rms(m0, "z_front_ddot", "erri-low", 120.0, weighting="sperling-vertical")
    assert r == pytest.approx(r0, rel=1e-5)


def test_zero_and_tiny_inerter_recover_the_element():
    net = Networks({"secondary_vertical": "parallel(spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))"})
    m0 = HalfVehicle(P0)
    ref = m0.frequency_response(F_GRID, outputs=["z_front_ddot"]).response
    zero = HalfVehicle(P0.replace(networks=net.with_constants({"b_2z": 0.0})))
    assert np.allclose(zero.frequency_response(F_GRID, outputs=["z_front_ddot"]).response, ref, rtol=1e-13, atol=0)
    # b = 1e-6 kg against 1.18 MN/m: relative change b w^2 / k <= 1e-10 below 50 Hz
    tiny = HalfVehicle(P0.replace(networks=net.with_constants({"b_2z": 1e-6})))
    got = tiny.frequency_response(F_GRID, outputs=["z_front_ddot"]).response
    assert np.allclose(got, ref, rtol=0, atol=1e-8 * np.abs(ref).max())


@pytest.mark.slow
def test_done_criterion_ride_matches_independent_solve():
    """The issue's command: RMS from the state-space machinery against a per-frequency solve here.

    The reference integrates |sum_i H_i W e^{-j w tau_i}|^2 S_track over the
    track band on a fine log grid (trapezoid, 100k points: quadrature error
    below 1e-5 relative, checked on today's vehicle in the same test).
    """
    from railride.analysis.random_response import track_response_rms
    from railride.comfort.filters import weighting_response
    from railride.track.spectra import track_spectrum, speed_ms

    group, expr, z = CASES["inerter"]
    p = VehicleParameters(networks={group: expr})
    spec = track_spectrum("erri-low")
    V = speed_ms(120.0)
    lo, hi = spec.band_hz(120.0)
    f = np.logspace(np.log10(max(lo, 1e-3)), np.log10(min(hi, 500.0)), 100_000)
    offsets = np.array([0.0, 2 * p.l_b, 2 * p.l_c, 2 * p.l_c + 2 * p.l_b])

    def rms(params, zs):
        H = reference_response(params, zs, f, ["z_w1", "z_w2", "z_w3", "z_w4"], floor_front(params))
        coh = (H * np.exp(-2j * np.pi * f[:, None] * offsets[None] / V)).sum(axis=1)
        S = np.abs(coh * weighting_response("sperling-vertical", f)) ** 2 * spec.temporal_psd(f, 120.0)
        return np.sqrt(np.trapezoid(S, f))

    ref0 = rms(P0, {})
    ref = rms(p, {group: lambda s: z(s, p)})
    lib0 = track_response_rms(HalfVehicle(P0), "z_front_ddot", "erri-low", 120.0, weighting="sperling-vertical")
    assert lib0 == pytest.approx(ref0, rel=1e-5)           # the reference integral is good
    m = HalfVehicle(p)
    for method in ("frequency", "covariance"):
        got = track_response_rms(m, "z_front_ddot", "erri-low", 120.0, weighting="sperling-vertical", method=method)
        assert got == pytest.approx(ref, rel=1e-5), method
    assert ref < 0.95 * ref0                              # the inerter lowers the front-floor RMS


def test_time_domain_matches_frequency_domain():
    """A 2 Hz sine on wheel 1 through the Maxwell network: steady-state amplitude = |H| of the solve here."""
    import scipy.signal

    group, expr, z = CASES["maxwell"]
    p = VehicleParameters(networks={group: expr})
    sys = HalfVehicle(p).statespace(inputs=["z_w1"], outputs=["theta_c_ddot"])
    f0, amp = 2.0, 1e-3
    t = np.arange(0, 40.0, 1 / 2000.0)
    u = amp * np.sin(2 * np.pi * f0 * t)
    _, y, _ = scipy.signal.lsim((sys.A, sys.B, sys.C, sys.D), u, t)
    tail = t > 30.0                                        # slowest root ~0.7 s: transient gone by 30 s
    got = 0.5 * (y[tail].max() - y[tail].min())
    H = reference_response(p, {group: lambda s: z(s, p)}, [f0], ["z_w1"], lambda s, q: s ** 2 * q[2])[0, 0]
    # 2000 samples/s on a 2 Hz sine: the sampled peak is within 1 - cos(pi f0 / fs) = 5e-6 of the true one
    assert got == pytest.approx(amp * abs(H), rel=1e-4)


def test_internal_coordinates_and_outputs():
    group, expr, _ = CASES["maxwell"]
    m = HalfVehicle(VehicleParameters(networks={group: expr}))
    assert m.internal_coordinates == ("x2_front_n1", "x2_rear_n1")
    assert m.coordinate_kinds[-2:] == ("internal", "internal")
    assert "x2_front_n1_ddot" not in m.outputs               # massless: no acceleration
    assert "damper_force_x2_front" not in m.outputs and "force_x2_front" in m.outputs
    # the network force equals Z(s) times the deflection
    f = np.array([0.7, 4.0])
    r = m.frequency_response(f, inputs=["z_w1"], outputs=["force_x2_front", "deflection_x2_front"]).response
    z = CASES["maxwell"][2](2j * np.pi * f, P0)
    assert np.allclose(r[0, 0], z * r[1, 0], rtol=1e-9)


def test_modes_list_element_roots():
    group, expr, _ = CASES["maxwell"]
    ma = HalfVehicle(VehicleParameters(networks={group: expr})).modes()
    el = [md for md in ma.modes if md.kind == "element"]
    assert el and all(md.dominant_dof.endswith("_n1") for md in el)
    n_roots = sum(2 if md.kind == "oscillatory" or (md.kind == "element" and md.frequency_hz) else 1
                  for md in ma.modes)
    assert n_roots == 18 + 2                                  # two first-order internal states
    assert ma.stable


def test_flexible_body_with_network():
    from railride.vehicle.car_body import CarBody

    group, expr, z = CASES["inerter"]
    p = VehicleParameters(car_body=CarBody([9.0]), networks={group: expr})
    m = HalfVehicle(p)
    sys = m.statespace(inputs=["z_w1"], outputs=["z_centre_ddot"], input_form="velocity")
    H = ss_response(sys, F_GRID)[:, 0, 0] * (2j * np.pi * F_GRID)
    fr = m.frequency_response(F_GRID, inputs=["z_w1"], outputs=["z_centre_ddot"]).response[0, 0]
    assert np.allclose(H, fr, rtol=0, atol=1e-8 * np.abs(fr).max())


# ------------------------------------------------------------- bad input
@pytest.mark.parametrize("expr, what", [
    ("parallel(spring(k_2z), damper(c_2z)", "expected ')'"),
    ("parallel(spring(k_2z) damper(c_2z))", "expected ')'"),
    ("spring(-5.0)", "not a positive finite number"),
    ("spring(0)", "not a positive finite number"),
    ("spring(inf)", "not a positive finite number"),
    ("spring(nan)", "not a positive finite number"),
    ("spring(k_2x)", "unknown parameter 'k_2x'"),
    ("spring(c_2z)", "unknown parameter 'c_2z'"),
    ("inerter(k_2z)", "an inerter has no vehicle parameter"),
    ("spring(__import__)", "unknown parameter"),
    ("mass(3.0)", "unknown element 'mass'"),
    ("parallel(inerter(b = 1.0), inerter(b = 2.0))", "duplicate constant name 'b'"),
    ("spring(m_c = 3.0)", "is taken"),
    ("spring(k_2z); rm", "unexpected character"),
    ("series(" * 9 + "spring(1.0)" + ")" * 9, "nesting deeper than 8"),
    ("parallel(" + ", ".join(["spring(1.0)"] * 33) + ")", "more than 32"),
    ("parallel(" + ", ".join(["spring(1.0)"] * 200) + ")", "expected at most 1000"),
    ("", "empty expression"),
])
def test_bad_expressions_one_line_naming_group_and_position(expr, what):
    with pytest.raises(ParameterError) as info:
        parse_network("secondary_vertical", expr)
    msg = str(info.value)
    assert what in msg and "\n" not in msg
    assert msg.startswith("network secondary_vertical")
    if "position" in msg:
        pos = int(msg.split("at position ")[1].split()[0])
        assert 1 <= pos <= len(expr) + 1


def test_bad_groups_and_constants():
    with pytest.raises(ParameterError, match="unknown; expected one of secondary_vertical"):
        Networks({"tertiary": "spring(1.0)"})
    with pytest.raises(ParameterError, match="duplicate constant name 'b'"):
        Networks({"secondary_vertical": "parallel(spring(k_2z), inerter(b = 1.0))",
                  "primary_vertical": "parallel(spring(k_1z), inerter(b = 1.0))"})
    n = Networks({"secondary_vertical": "parallel(spring(k_2z), inerter(b = 1.0))"})
    with pytest.raises(ParameterError, match="constant 'q': unknown"):
        n.with_constants({"q": 1.0})
    with pytest.raises(ParameterError, match="expected a finite number >= 0"):
        n.with_constants({"b": -1.0})
    with pytest.raises(ParameterError, match="inerter across the wheel terminal"):
        HalfVehicle(VehicleParameters(networks={"primary_vertical": "parallel(spring(k_1z), inerter(10.0))"}))
    with pytest.raises(ParameterError, match="formulation 'lagrange'"):
        HalfVehicle(VehicleParameters(networks={"secondary_vertical": CASES["inerter"][1]}), "paper")


def test_toml_round_trip(tmp_path):
    group, expr, _ = CASES["maxwell"]
    p = VehicleParameters(networks={group: expr})
    path = tmp_path / "v.toml"
    p.to_toml(path)
    assert "[networks]" in path.read_text()
    assert VehicleParameters.from_toml(path) == p
    bad = tmp_path / "bad.toml"
    bad.write_text('[networks]\nsecondary_vertical = "spring(k_2x)"\n')
    with pytest.raises(ParameterError, match=r"bad.toml.*\[networks\]: network secondary_vertical"):
        VehicleParameters.from_toml(bad)


def _cli(*args):
    return subprocess.run([sys.executable, "-c", "import sys; from railride.cli import main; sys.exit(main())", *args],
                          capture_output=True, text=True)


@pytest.mark.slow
def test_cli_network_option():
    import json

    r = _cli("ride", "--track", "erri-low", "--speed", "120", "--output", "z_front_ddot", "--weighting",
             "sperling-vertical", "--network", "secondary_vertical=" + CASES["inerter"][1], "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["provenance"]["networks"] == {"secondary_vertical": CASES["inerter"][1]}
    bad = _cli("modes", "--network", "secondary_vertical=spring(k_2x)")
    assert bad.returncode == 2 and bad.stdout == "" and len(bad.stderr.strip().splitlines()) == 1
    assert "network secondary_vertical" in bad.stderr and "position" in bad.stderr
    bad = _cli("modes", "--network", "nogroup")
    assert bad.returncode == 2 and "GROUP=EXPR" in bad.stderr


def test_actuated_plant_carries_internal_states():
    """Actuator force -> theta_c_ddot of the LQR plant against the dynamic-stiffness solve here.

    The force acts along the front secondary vertical deflection: generalized
    force -a F on the DOFs (tension positive). Tolerance 1e-8 of the largest
    value, as for the passive realization.
    """
    from railride.active.plants import actuated_plant

    group, expr, z = CASES["maxwell"]
    p = VehicleParameters(networks={group: expr})
    plant = actuated_plant(HalfVehicle(p), "secondary-vertical")
    i = plant.outputs.index("theta_c_ddot")
    A, Bu, C, Du = (np.asarray(x) for x in (plant.A, plant.B_u, plant.C, plant.D_u))
    a = {e.name: e.a for e in elements(p)}["z2_front"]
    M = np.diag([p.m_c, p.m_c, p.I_c, p.m_b, p.m_b, p.I_b, p.m_b, p.m_b, p.I_b])
    for f in (0.3, 1.1, 5.0, 20.0):
        s = 2j * np.pi * f
        D = s ** 2 * M.astype(complex)
        for e in elements(p):
            zz = z(s, p) if GROUP[(e.stage, e.direction)] == group else default_z(e, p)(s)
            D += zz * np.outer(e.a, e.a)
        ref = s ** 2 * np.linalg.solve(D, -a)[2]
        got = (C[i] @ np.linalg.solve(s * np.eye(A.shape[0]) - A, Bu[:, 0]) + Du[i, 0])
        assert got == pytest.approx(ref, rel=1e-8, abs=1e-12)
    assert plant.E_w is None                  # springs and dampers: the displacement form


def test_parallel_inerter_is_improper_and_a_sprung_one_is_not():
    """Why the active plants take a parallel secondary inerter in the wheel-velocity form, and one
    behind a spring in the displacement form.

    From the dynamic-stiffness solve here (no states): the body pitch
    acceleration per metre of z_w1 grows like f at high frequency with an
    inerter between bogie and body (a u_dot term: improper from wheel
    displacements), and stays bounded with the inerter behind a 1 MN/m spring.
    For the sprung inerter the plant's force -> theta_c_ddot and
    z_w1 -> theta_c_ddot (force zero) match the solve to 1e-8.
    """
    from railride.active.plants import actuated_plant
    from railride._errors import ModelError

    sprung = "parallel(spring(k_2z), damper(c_2z), series(spring(1.0e6), inerter(500.0)))"
    laws = {"inerter": lambda s, p: p.k_2z + p.c_2z * s + 2000.0 * s ** 2,
            "sprung": lambda s, p: p.k_2z + p.c_2z * s + 1.0e6 * 500.0 * s ** 2 / (1.0e6 + 500.0 * s ** 2)}
    p = P0
    M = np.diag([p.m_c, p.m_c, p.I_c, p.m_b, p.m_b, p.I_b, p.m_b, p.m_b, p.I_b]).astype(complex)
    by_name = {e.name: e for e in elements(p)}

    def solve(law, s, rhs):
        D = s ** 2 * M.copy()
        F = np.zeros((9, 8), dtype=complex)
        for e in elements(p):
            zz = law(s, p) if (e.stage, e.direction) == ("secondary", "z") else default_z(e, p)(s)
            D += zz * np.outer(e.a, e.a)
            F -= zz * np.outer(e.a, e.b)
        return s ** 2 * np.linalg.solve(D, F[:, 0] if rhs is None else rhs)[2]

    hi = [abs(solve(laws["inerter"], 2j * np.pi * f, None)) for f in (1e3, 1e4)]
    assert hi[1] / hi[0] == pytest.approx(10.0, rel=1e-2)              # ~ f: improper
    lo = [abs(solve(laws["sprung"], 2j * np.pi * f, None)) for f in (1e3, 1e4)]
    assert lo[1] / lo[0] < 1.01                                          # bounded: proper
    parallel = actuated_plant(HalfVehicle(VehicleParameters(networks={"secondary_vertical": CASES["inerter"][1]})),
                              "secondary-vertical")
    assert np.any(parallel.velocity_matrix("theta_c_ddot"))             # the u_dot term (tests/active)
    with pytest.raises(ModelError, match="improper"):
        parallel.statespace(["theta_c_ddot"], input_form="displacement")
    plant = actuated_plant(HalfVehicle(VehicleParameters(networks={"secondary_vertical": sprung})),
                           "secondary-vertical")
    i = plant.outputs.index("theta_c_ddot")
    A, Bw, Bu, C, Dw, Du = (np.asarray(x) for x in (plant.A, plant.B_w, plant.B_u, plant.C, plant.D_w, plant.D_u))
    for f in (0.3, 1.1, 5.0, 20.0):
        s = 2j * np.pi * f
        X = np.linalg.solve(s * np.eye(A.shape[0]) - A, np.column_stack([Bw[:, 0], Bu[:, 0]]))
        got_w, got_u = C[i] @ X[:, 0] + Dw[i, 0], C[i] @ X[:, 1] + Du[i, 0]
        ref_w = solve(laws["sprung"], s, None)
        ref_u = solve(laws["sprung"], s, -by_name["z2_front"].a.astype(complex))
        assert got_w == pytest.approx(ref_w, rel=1e-8, abs=1e-12)
        assert got_u == pytest.approx(ref_u, rel=1e-8, abs=1e-12)


def test_study_designs_take_networks(tmp_path):
    from railride.study.spec import Design, load_study

    expr = CASES["inerter"][1]
    path = tmp_path / "s.toml"
    path.write_text('title = "n"\n[[design]]\nname = "plain"\n[[design]]\nname = "inerter"\n'
                    f'networks = {{ secondary_vertical = "{expr}" }}\n')
    st = load_study(path)
    plain, inert = st.designs
    assert plain.parameters(P0).networks is None
    p = inert.parameters(P0)
    assert p.networks.changed() == {"secondary_vertical": expr}
    assert "secondary_vertical" in inert.describe() and inert.to_dict()["networks"] == {"secondary_vertical": expr}
    assert "networks" not in plain.to_dict()
    with pytest.raises(ParameterError, match="design 'bad' networks: network secondary_vertical"):
        Design("bad", networks={"secondary_vertical": "spring(k_2x)"})


@pytest.mark.parametrize("case, element", [("damped_mount", "z1_w1"), ("maxwell", "x2_front"),
                                           ("inerter_on_mount", "z1_w2"), ("condensed", "z2_rear")])
def test_network_force_in_state_space(case, element):
    """The force output through the realization (velocity form) equals Z(s) times the deflection.

    Covers the massless node next to a wheel terminal (``damped_mount``: its
    state is shifted by the wheel input) and the condensed junction. Tolerance
    1e-8 of the largest force, as for the other state-space checks.
    """
    group, expr, z = CASES[case]
    m = HalfVehicle(VehicleParameters(networks={group: expr}))
    sys = m.statespace(inputs=["z_w1", "z_w2", "x_w1"], outputs=[f"force_{element}", f"deflection_{element}"],
                       input_form="velocity")
    H = ss_response(sys, F_GRID) * (2j * np.pi * F_GRID)[:, None, None]
    force = z(2j * np.pi * F_GRID, P0)[:, None] * H[:, 1, :]
    assert np.allclose(H[:, 0, :], force, rtol=0, atol=1e-8 * np.abs(force).max())


def test_report_lists_the_networks_of_the_designs():
    # the vehicle appendix names each design's non-default groups, and only those
    import railride as rr
    from railride.report.study_report import _network_rows

    expr = "parallel(spring(k_2z), damper(c_2z), inerter(b_2z = 2000.0))"
    s = rr.Study("n", rr.VehicleParameters(), "Table 2",
                 (rr.Design("as given"), rr.Design("inerter", networks={"secondary_vertical": expr})))
    rows = _network_rows(s)
    assert rows == [["inerter", "secondary vertical", f"`{expr}`"]]
    assert _network_rows(rr.Study("plain", rr.VehicleParameters(), "Table 2", (rr.Design("a"),))) == []
