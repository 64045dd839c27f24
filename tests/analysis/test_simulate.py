"""Time simulation: closed-form SDOF check, steady state vs frequency response."""

import csv

import control
import numpy as np
import pytest

from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters
from railride.analysis.time_simulation import ACCELERATION_OUTPUTS, simulate, simulate_system, sine_input, time_vector
from railride._errors import ParameterError, SignalError
from railride.cli import main


def test_sdof_closed_form_from_rest():
    # x'' + 2 zeta wn x' + wn^2 x = F sin(w t), from rest. Closed form: particular
    # Im(F e^{jwt} / (wn^2 - w^2 + 2j zeta wn w)) plus the homogeneous solution that
    # cancels its initial displacement and velocity.
    wn, zeta, F, w = 2 * np.pi * 1.3, 0.05, 2.0, 2 * np.pi * 0.9
    sys = control.ss([[0, 1], [-wn**2, -2 * zeta * wn]], [[0], [1]], [[1, 0]], [[0]])
    t = time_vector(8.0, 2000.0)
    y = simulate_system(sys, t, F * np.sin(w * t))[0]
    G = F / (wn**2 - w**2 + 2j * zeta * wn * w)
    xp = np.imag(G * np.exp(1j * w * t))
    xp0, vp0 = np.imag(G), np.imag(1j * w * G)
    s, wd = zeta * wn, wn * np.sqrt(1 - zeta**2)
    A = -xp0
    B = (s * A - vp0) / wd
    x = xp + np.exp(-s * t) * (A * np.cos(wd * t) + B * np.sin(wd * t))
    # first-order hold of a sine at 2 kHz: relative error ~ (w dt)^2 / 12 ~ 1e-6
    np.testing.assert_allclose(y, x, atol=1e-5 * np.abs(x).max())


@pytest.mark.parametrize("formulation", ["lagrange", "paper"])
def test_steady_state_equals_frequency_response(formulation):
    m = HalfVehicle(formulation=formulation)
    f, A = 1.0, 0.01
    t = time_vector(40.0, 400.0)
    z, v = sine_input(t, A, f)
    r = simulate(m, t, {"z_w1": z}, {"z_w1": v})
    fr = m.frequency_response([f], ["z_w1"], list(ACCELERATION_OUTPUTS))
    last = t >= 36.0  # slowest mode decays with 1/0.57 s: e^-20 of the start-up left
    for o in ACCELERATION_OUTPUTS:
        H = fr(o, "z_w1")[0]
        if abs(H) < 1e-12:
            assert np.abs(r[o][last]).max() < 1e-9
            continue
        expected = A * np.abs(H) * np.sin(2 * np.pi * f * t[last] + np.angle(H))
        peak_sim = np.abs(r[o][last]).max()
        assert peak_sim == pytest.approx(A * abs(H), rel=5e-3)          # the 0.5 %
        np.testing.assert_allclose(r[o][last], expected, atol=5e-3 * A * abs(H))


def test_zero_weights_simulation_finite():
    m = HalfVehicle(VehicleParameters().scaled(primary=0, secondary=0))
    t = time_vector(5.0, 200.0)
    z, v = sine_input(t, 0.01, 1.0)
    r = simulate(m, t, {"z_w1": z}, {"z_w1": v})
    assert np.all(np.isfinite(r.y))
    assert np.all(r["x_c_ddot"] == 0)


def test_finite_difference_velocity_close_to_exact():
    m = HalfVehicle()
    t = time_vector(5.0, 1000.0)
    z, v = sine_input(t, 0.01, 1.0)
    r1 = simulate(m, t, {"z_w1": z}, {"z_w1": v}, outputs=["theta_c_ddot"])
    r2 = simulate(m, t, {"z_w1": z}, outputs=["theta_c_ddot"])
    np.testing.assert_allclose(r2.y, r1.y, atol=1e-4 * np.abs(r1.y).max())


@pytest.mark.parametrize("call,err,match", [
    (lambda: time_vector(-1, 100), ParameterError, "duration_s"),
    (lambda: time_vector(1, 0), ParameterError, "fs_hz"),
    (lambda: sine_input([0, 1], amplitude=-1), ParameterError, "amplitude"),
    (lambda: simulate(HalfVehicle(), [0, 1, 2], {"z_w9": [0, 0, 0]}), ParameterError, "z_w9"),
    (lambda: simulate(HalfVehicle(), [0, 1, 2], {"z_w1": [1, 0, 0]}), SignalError, "from rest"),
    (lambda: simulate(HalfVehicle(), [0, 1, 2], {"z_w1": [0, np.nan, 0]}), SignalError, "finite"),
    (lambda: simulate(HalfVehicle(), [0, 1, 3], {"z_w1": [0, 1, 0]}), SignalError, "equally spaced"),
])
def test_simulate_bad_input(call, err, match):
    with pytest.raises(err, match=match):
        call()


def test_cli_simulate_csv(tmp_path, capsys):
    out = tmp_path / "s.csv"
    rc = main(["simulate", "--csv", str(out), "--duration", "2", "--fs", "100", "--json"])
    assert rc == 0
    import json

    d = json.loads(capsys.readouterr().out)
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["t", *ACCELERATION_OUTPUTS]
    assert len(rows) == 1 + 201 == d["samples"] + 1
    assert float(rows[-1][0]) == pytest.approx(2.0)


def test_cli_simulate_bad_leaves_no_file(tmp_path, capsys):
    out = tmp_path / "s.csv"
    rc = main(["simulate", "--csv", str(out), "--amplitude", "-0.01"])
    err = capsys.readouterr().err
    assert rc == 2 and "amplitude" in err and err.count("\n") == 1
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_track_input_simulation_rms_near_frequency_domain():
    # A random ERRI-low profile at 120 km/h under the four wheels, 150 s at 200 Hz.
    # The time-domain RMS of body pitch acceleration after the fade-in must match the exact
    # frequency-domain RMS within 10 %: the profile holds frequencies up to fs/20 = 10 Hz only
    # (the pitch acceleration's feedthrough content above is lost, ~1 %), and a 150 s Gaussian
    # record fluctuates by a few % (railride.analysis.random_response's own 300 s test sees 2 %).
    from railride.analysis.random_response import track_response_rms
    from railride.analysis.time_simulation import track_input

    m = HalfVehicle()
    t = time_vector(150.0, 200.0)
    wheels = track_input(m.params, "erri-low", 120.0, t, seed=3)
    assert all(abs(wheels[k][0]) == 0.0 for k in wheels)          # starts from rest
    r = simulate(m, t, wheels, outputs=["theta_c_ddot"])
    a = r["theta_c_ddot"][t > 10.0]
    exact = track_response_rms(m, "theta_c_ddot", "erri-low", 120.0)
    assert np.sqrt(np.mean(a**2)) == pytest.approx(exact, rel=0.10)
    # wheel 3 follows wheel 1 by 2 l_c / V
    lag = int(round(2 * 8.75 / (120 / 3.6) * 200))
    k = t > 5.0
    np.testing.assert_allclose(wheels["z_w3"][np.nonzero(k)[0][0] + lag:], wheels["z_w1"][k][:-lag], atol=2e-4)


def test_cli_simulate_track(tmp_path, capsys):
    out = tmp_path / "tr.csv"
    rc = main(["simulate", "--case", "track", "--track", "erri-low", "--speed", "80", "--duration", "10",
               "--fs", "100", "--csv", str(out), "--json"])
    import json

    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["case"] == "track" and d["speed_kmh"] == 80 and out.exists()
    rc = main(["simulate", "--case", "track", "--track", "nope", "--csv", str(tmp_path / "x.csv")])
    err = capsys.readouterr().err
    assert rc == 2 and "nope" in err and not (tmp_path / "x.csv").exists()
