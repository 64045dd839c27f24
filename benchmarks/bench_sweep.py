"""Timings of the batched sweep against per-design loops, side by side in one run.

Usage::

    .venv/bin/python benchmarks/bench_sweep.py [--quick]

1. Sine case, 101 x 101 grid: :func:`railride.design.sweeps.sweep` against the
   idiomatic loop (one python-control StateSpace per design, evaluated with
   ``control.frequency_response`` at 1 Hz). The loop is timed on a random
   subsample of designs and scaled to the grid (stated in the output).
2. Track case (coherent ERRI-low, 120 km/h, exact delays): designs per second
   of the batched engines on the same random designs -- the exact residue
   engine (``method="residue"``, the default for ERRI; serial and with 2
   processes) and the grid engine (``method="frequency"``, the previous
   default) -- against the per-design reference
   :func:`railride.analysis.random_response.track_response_rms` with ``method="covariance"``
   and ``method="frequency"`` (subsample, scaled), with the largest
   relative differences between them; then the whole 101 x 101 track sweep
   (zero-weight rows included) through :func:`railride.design.sweeps.sweep`. The
   rate against the 20,000 designs/s target, scaled by the reference loop,
   is ``bench_track.py``.
3. Time-domain simulation per design (the paper's way), for the sine case:
   :func:`railride.analysis.time_simulation.simulate` over 30 s at 200 Hz for a few designs,
   scaled to the grid.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import control
import numpy as np

from railride.vehicle.model import HalfVehicle
from railride.vehicle.parameters import VehicleParameters
from railride.analysis.random_response import track_response_rms
from railride.analysis.time_simulation import simulate, sine_input, time_vector
from railride.analysis.batched.evaluator import ResponseEvaluator
from railride.analysis.cases import TrackCase
from railride.analysis.batched.affine import stage_coefficients
from railride.design.sweeps import sweep


def _timed(fn, *a, **k):
    t = time.perf_counter()
    out = fn(*a, **k)
    return out, time.perf_counter() - t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller subsamples")
    args = ap.parse_args(argv)
    p = VehicleParameters()
    rng = np.random.default_rng(0)
    n_loop = 30 if args.quick else 200
    wp = ws = np.linspace(0.0, 3.0, 101)
    n_grid = wp.size * ws.size

    # 1. sine case --------------------------------------------------------
    res, t_batch = _timed(sweep, wp, ws)
    idx = rng.integers(0, 101, size=(n_loop, 2))
    t0 = time.perf_counter()
    loop_vals = []
    for i, j in idx:
        sys = HalfVehicle(p.scaled(primary=wp[i], secondary=ws[j])).statespace(
            inputs=["z_w1"], outputs=["theta_c_ddot"])
        mag = np.abs(control.frequency_response(sys, [2 * np.pi * 1.0]).complex).ravel()[0]
        loop_vals.append(mag * 0.01 / np.sqrt(2))
    t_loop = (time.perf_counter() - t0) / n_loop * n_grid
    err = max(abs(v / res.rms[i, j] - 1) for v, (i, j) in zip(loop_vals, idx))
    print("sine case, 101 x 101 weights (theta_c_ddot, 0.01 m at 1 Hz on z_w1)")
    print(f"  batched sweep          {t_batch:9.3f} s   ({n_grid / t_batch:10.0f} designs/s)")
    print(f"  python-control loop    {t_loop:9.3f} s   (timed on {n_loop} designs, scaled to {n_grid})")
    print(f"  speed-up               {t_loop / t_batch:9.1f} x   (max relative difference {err:.1e})")

    # 3. time domain (sine), a few designs --------------------------------
    n_sim = 2 if args.quick else 4
    t = time_vector(30.0, 200.0)
    z, v = sine_input(t, 0.01, 1.0)
    t0 = time.perf_counter()
    for i, j in idx[:n_sim]:
        r = simulate(HalfVehicle(p.scaled(primary=wp[i], secondary=ws[j])), t, {"z_w1": z}, {"z_w1": v},
                     outputs=["theta_c_ddot"])
        np.sqrt(np.mean(r["theta_c_ddot"][t >= 20.0] ** 2))
    t_sim = (time.perf_counter() - t0) / n_sim * n_grid
    print(f"  time simulation loop   {t_sim:9.1f} s   (30 s at 200 Hz per design; {n_sim} designs, scaled)")
    print(f"  speed-up vs simulation {t_sim / t_batch:9.0f} x")

    # 2. track case -------------------------------------------------------
    case = TrackCase("erri-low", 120.0)
    ev, t_setup = _timed(ResponseEvaluator, ["theta_c_ddot"], case, method="residue")
    ev_grid, t_setup_grid = _timed(ResponseEvaluator, ["theta_c_ddot"], case, ev.model, method="frequency")
    n_track = 2000 if args.quick else 10000
    theta = stage_coefficients(ev.model.base, rng.uniform(0.05, 3, n_track), rng.uniform(0.05, 3, n_track))
    ev.rms(theta[:64])                                      # warm-up (imports, caches)
    res, t_res = _timed(ev.rms, theta)
    with ProcessPoolExecutor(max_workers=2) as ex:
        ev.rms(theta[:16], executor=ex)                     # start the workers
        par, t_par = _timed(ev.rms, theta, executor=ex, chunk_size=max(64, n_track // 8))
    n_grid_designs = 500 if args.quick else 2000
    grid, t_grid = _timed(ev_grid.rms, theta[:n_grid_designs])
    n_ref = 3 if args.quick else 10
    t_cov = t_freq = 0.0
    err = {"res-cov": 0.0, "res-freq": 0.0, "grid-cov": 0.0}
    for k in range(n_ref):
        model = HalfVehicle(ev.model.parameters(theta[k]))
        cov, dt = _timed(track_response_rms, model, "theta_c_ddot", "erri-low", 120.0, method="covariance")
        t_cov += dt
        freq, dt = _timed(track_response_rms, model, "theta_c_ddot", "erri-low", 120.0, method="frequency")
        t_freq += dt
        err["res-cov"] = max(err["res-cov"], abs(res[0, k] / cov - 1))
        err["res-freq"] = max(err["res-freq"], abs(res[0, k] / freq - 1))
        err["grid-cov"] = max(err["grid-cov"], abs(grid[0, k] / cov - 1))
    rate = {"residue, serial": n_track / t_res, "residue, 2 processes": n_track / t_par,
            "grid, serial": n_grid_designs / t_grid,
            "track_response_rms cov": n_ref / t_cov, "track_response_rms freq": n_ref / t_freq}
    print("\ntrack case (coherent ERRI-low, 120 km/h, exact delays; theta_c_ddot; weights U(0.05, 3))")
    print(f"  residue engine (new)   {rate['residue, serial']:9.0f} designs/s   ({n_track} designs, serial; "
          f"setup {t_setup:.2f} s)")
    print(f"  residue, 2 processes   {rate['residue, 2 processes']:9.0f} designs/s   (max difference to "
          f"serial {np.abs(par / res - 1).max():.0e})")
    print(f"  grid engine (old)      {rate['grid, serial']:9.0f} designs/s   ({n_grid_designs} designs, "
          f"{ev_grid.frequency_hz.size} frequencies, setup {t_setup_grid:.2f} s)")
    print(f"  track_response_rms     {rate['track_response_rms cov']:9.1f} designs/s   (method='covariance', "
          f"{n_ref} designs)")
    print(f"  track_response_rms     {rate['track_response_rms freq']:9.1f} designs/s   (method='frequency', "
          f"{n_ref} designs)")
    print(f"  max relative difference: residue vs covariance {err['res-cov']:.1e}, residue vs "
          f"ride.py frequency {err['res-freq']:.1e}, grid vs covariance {err['grid-cov']:.1e} "
          f"({n_ref} designs)")
    print(f"  speed-up: residue / grid {rate['residue, serial'] / rate['grid, serial']:.1f} x, "
          f"residue / covariance {rate['residue, serial'] / rate['track_response_rms cov']:.0f} x")
    best = max(rate["residue, serial"], rate["residue, 2 processes"])
    print(f"  best {best:.0f} designs/s here (the 20,000 designs/s target is scaled by the reference "
          f"loop in bench_track.py)")

    wz, t_map = _timed(sweep, wp, ws, case=TrackCase())
    print(f"  sweep(case='track'), 101 x 101 weights 0..3 (zero-weight rows included): {t_map:.2f} s "
          f"({n_grid / t_map:.0f} designs/s), all finite: {bool(np.isfinite(wz.rms).all())}")


if __name__ == "__main__":
    main()
