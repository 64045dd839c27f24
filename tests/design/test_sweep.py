"""Batched sweeps: equal to single-design evaluations, chunked/parallel/dask runs equal serial."""

from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from railride._errors import ModelError, ParameterError, WeightingError
from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters
from railride.analysis.time_simulation import simulate, sine_input, time_vector
from railride.comfort.indices import ride_index
from railride.analysis.batched.affine import AffineHalfVehicle, stage_coefficients
from railride.analysis.batched.evaluator import ResponseEvaluator
from railride.analysis.cases import SineCase
from railride.design.sweeps import sweep
from railride.comfort.filters import weighting_response

P = VehicleParameters()
P_BASE = np.array([P.k_1x, P.c_1x, P.k_2x, P.c_2x])


def _sine_reference(wp, ws, output="theta_c_ddot", f=1.0, A=0.01, formulation="lagrange", wheel="z_w1"):
    """One python-control-free direct solve per design: HalfVehicle.frequency_response."""
    m = HalfVehicle(P.scaled(primary=wp, secondary=ws), formulation)
    return abs(m.frequency_response([f], [wheel], [output]).response[0, 0, 0]) * A / np.sqrt(2)


def test_ride_index_eq1_by_hand():
    # 4.42 * 0.01^0.3 = 4.42 * 10^-0.6 = 1.110254 (hand); 0 -> 0
    assert ride_index(0.01) == pytest.approx(4.42 * 10 ** -0.6, rel=1e-14)
    assert ride_index(0.0) == 0.0
    # sweep arrays: an unstable design (inf) stays inf, NaN stays NaN
    out = ride_index([0.01, np.inf, np.nan], nonfinite="propagate")
    assert out[0] == pytest.approx(4.42 * 10 ** -0.6, rel=1e-14)
    assert np.isposinf(out[1]) and np.isnan(out[2])


@pytest.mark.parametrize("formulation", ["lagrange", "paper"])
def test_affine_matrices_equal_direct_build(formulation):
    # K(theta) = K0 + sum theta_i K_i must rebuild HalfVehicle's own matrices at
    # arbitrary coefficients; roundoff only (rtol 1e-12).
    am = AffineHalfVehicle(formulation=formulation)
    rng = np.random.default_rng(1)
    theta = am.base * rng.uniform(0, 3, size=(3, 4))
    K, C, Ku, Cu = am.matrices(theta)
    Cq, Cv, Ca, Du, Dv = am.output_matrices(["force_x2_front", "damper_force_x1_w3"], theta)
    for i, t in enumerate(theta):
        ref = am.model(t)
        for a, b in ((K[i], ref.K), (C[i], ref.C), (Ku[i], ref.K_u), (Cu[i], ref.C_u)):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(b).max())
        rows = ref._output_matrices(["force_x2_front", "damper_force_x1_w3"], list(range(8)))
        for a, b in zip((Cq[i], Cv[i], Ca[i], Du[i], Dv[i]), rows):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("output,formulation", [("theta_c_ddot", "lagrange"), ("theta_b1_ddot", "lagrange"),
                                                ("damper_force_x1_w1", "paper"), ("deflection_x2_rear", "lagrange")])
def test_sine_sweep_equals_frequency_response(output, formulation):
    # Same equations, two assemblies (affine batch vs one HalfVehicle per design): rtol 1e-10.
    wp, ws = np.array([0.0, 0.5, 1.2, 3.0]), np.array([0.0, 1.0, 2.5])
    r = sweep(wp, ws, case=SineCase(frequency_hz=1.3, amplitude=0.02), output=output, formulation=formulation)
    ref = np.array([[_sine_reference(a, b, output, 1.3, 0.02, formulation) for b in ws] for a in wp])
    np.testing.assert_allclose(r.rms, ref, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(r.ride_index, 4.42 * ref ** 0.3, rtol=1e-10)
    assert r.rms.shape == (4, 3)


def test_sine_rms_matches_time_simulation():
    # Independent method: simulate from rest (python-control forced_response, exact
    # discretization) and take the RMS of the last 10 periods after the transient
    # has died away. Hold error ~(2 pi f / fs)^2 / 12 ~ 1e-5 at 400 Hz; residual
    # transient after 30 s is far below; tolerance 1e-3 relative.
    wp, ws = 1.2, 1.5
    t = time_vector(40.0, 400.0)
    z, v = sine_input(t, 0.01, 1.0)
    res = simulate(HalfVehicle(P.scaled(primary=wp, secondary=ws)), t, {"z_w1": z}, {"z_w1": v},
                   outputs=["theta_c_ddot"])
    y = res["theta_c_ddot"][t >= 30.0][:-1]
    rms_time = np.sqrt(np.mean(y ** 2))
    r = sweep([wp], [ws])
    assert r.rms[0, 0] == pytest.approx(rms_time, rel=1e-3)


def test_weighted_sine_is_gain_times_unweighted():
    # weighting_response comes from railride.comfort.filters (another module): the
    # weighted steady-state RMS of a sine is |W(j 2 pi f)| times the unweighted one.
    f = 2.0
    a = sweep([0.5, 1.0], [1.0, 2.0], case=SineCase(frequency_hz=f))
    b = sweep([0.5, 1.0], [1.0, 2.0], case=SineCase(frequency_hz=f), weighting="We")
    gain = abs(weighting_response("We", [f])[0])
    np.testing.assert_allclose(b.rms, gain * a.rms, rtol=1e-13)
    assert b.weighting == "We"


def test_zero_weights_rigid_body_modes():
    # Weight 0 (the paper's "0" row): x_c, x_b1, x_b2 are rigid-body modes. The
    # sine response at 1 Hz stays finite and equals the single-design solve.
    r = sweep([0.0], [0.0])
    assert np.isfinite(r.rms).all()
    assert r.rms[0, 0] == pytest.approx(_sine_reference(0.0, 0.0), rel=1e-12)


def test_secondary_zero_decouples_body_from_primary():
    # Physics: with no secondary longitudinal element, the body has no
    # longitudinal link to the bogies, so its pitch cannot depend on the
    # primary longitudinal weight (exactly, up to roundoff).
    r = sweep(np.linspace(0, 3, 7), [0.0])
    np.testing.assert_allclose(r.rms[:, 0], r.rms[0, 0], rtol=1e-12)


def test_chunked_process_pool_and_dask_equal_serial():
    wp, ws = np.linspace(0, 3, 9), np.linspace(0, 3, 8)
    serial = sweep(wp, ws, chunk_size=10_000)
    chunked = sweep(wp, ws, chunk_size=7)
    np.testing.assert_allclose(chunked.rms, serial.rms, rtol=1e-13, atol=0)
    with ProcessPoolExecutor(max_workers=2) as ex:
        par = sweep(wp, ws, executor=ex, chunk_size=16)
    np.testing.assert_allclose(par.rms, serial.rms, rtol=1e-13, atol=0)
    distributed = pytest.importorskip("distributed")
    # the scheduler's HTTP server listens even without a dashboard, and dashboard_address=None means
    # its default port 8787 (two clusters at once: 'Port 8787 is already in use'); ':0', a free one
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as client:
        dk = sweep(wp, ws, executor=client.get_executor(), chunk_size=20)
    np.testing.assert_allclose(dk.rms, serial.rms, rtol=1e-13, atol=0)


def test_progress_counts_every_design():
    seen = []
    sweep(np.linspace(0, 1, 5), np.linspace(0, 1, 4), chunk_size=6, progress=seen.append)
    assert sum(seen) == 20 and len(seen) == 4


def test_optimum_is_grid_argmin_and_plot():
    r = sweep(np.linspace(0, 3, 13), np.linspace(0, 3, 13))
    i, j = np.unravel_index(np.argmin(r.rms), r.rms.shape)
    assert r.optimum["primary"] == r.primary[i] and r.optimum["secondary"] == r.secondary[j]
    ax = r.plot()
    assert ax.get_xlabel().startswith("secondary")
    assert len(ax.lines) == 1       # the optimum marker


@pytest.mark.parametrize("kwargs,exc,match", [
    ({"primary": [-0.5, 1.0]}, ParameterError, "primary.*>= 0.*-0.5"),
    ({"secondary": [1.0, np.nan]}, ParameterError, "secondary"),
    ({"primary": []}, ParameterError, "non-empty"),
    ({"case": "random"}, ParameterError, "case"),
    ({"output": "nope"}, ModelError, "nope"),
    ({"amplitude": 0.0}, ParameterError, "amplitude"),
    ({"frequency_hz": -1.0}, ParameterError, "frequency_hz"),
    ({"weighting": "Wx-unknown"}, WeightingError, "Wx-unknown"),
    ({"wheel": "z_w9"}, ParameterError, "z_w9"),
])
def test_bad_input(kwargs, exc, match):
    args = {"primary": [1.0], "secondary": [1.0], **kwargs}
    sine = {k: args.pop(k) for k in ("frequency_hz", "amplitude", "wheel") if k in args}
    with pytest.raises(exc, match=match):
        if sine:
            args["case"] = SineCase(**sine)
        sweep(**args)


def test_bad_theta_and_chunk():
    ev = ResponseEvaluator(["theta_c_ddot"], SineCase())
    with pytest.raises(ParameterError, match="shape"):
        ev.rms(np.ones((3, 2)))
    with pytest.raises(ParameterError, match=">= 0"):
        ev.rms(-np.ones((1, 4)))
    with pytest.raises(ParameterError, match="chunk_size"):
        ev.rms(np.ones((1, 4)), chunk_size=0)
    with pytest.raises(ParameterError, match="primary"):
        stage_coefficients(ev.model.base, [-1.0], [1.0])
