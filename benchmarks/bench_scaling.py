"""How the track-sweep time grows with the number of designs, of outputs and of processes.

Usage::

    .venv/bin/python benchmarks/bench_scaling.py [--quick] [--out benchmarks/figures/scaling.png]

Coherent ERRI-low at 120 km/h, exact residue engine
(:class:`railride.analysis.batched.evaluator.ResponseEvaluator`, ``method="residue"``),
random stage weights U(0.05, 3) on the rigid-body car. Measured:

1. wall time against the number of designs (serial, and 2 processes with
   the default 1024-design chunks),
2. wall time against the number of outputs evaluated together (4096
   designs, serial),
3. serial time per design against the number of car-body bending modes
   (0, 1, 2, 3, 5: 9, 25, 45, 70, 100 Hz, 2 % damping), for the body pitch
   ``theta_c_ddot`` and the centre floor ``z_centre_ddot`` (which sees the
   symmetric bending modes; ``bench_track.py`` gives the side-by-side rates
   with their verdicts),

each beside the reference per-design python-control loop
(:mod:`_reference`) timed in the same run, and a three-panel figure.
Every time is the best of ``--repeats`` runs after a warm-up.
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _reference import REFERENCE_US, reference_us_per_design  # noqa: E402

from railride.analysis.batched.affine import AffineHalfVehicle, stage_coefficients  # noqa: E402
from railride.analysis.batched.evaluator import ResponseEvaluator  # noqa: E402
from railride.analysis.cases import TrackCase  # noqa: E402

OUTPUTS = ("theta_c_ddot", "z_c_ddot", "z_front_ddot", "z_rear_ddot", "z_b1_ddot", "theta_b1_ddot",
           "z_b2_ddot", "theta_b2_ddot")


def _best(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer and smaller runs")
    ap.add_argument("--repeats", type=int, default=2, help="runs per point (best; default 2)")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "figures" / "scaling.png"))
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    case = TrackCase("erri-low", 120.0)
    ref_before = reference_us_per_design()
    sizes = [256, 1024, 4096] if args.quick else [256, 1024, 4096, 16384]
    n_max = sizes[-1]
    ev1 = ResponseEvaluator(["theta_c_ddot"], case, method="residue")
    theta = stage_coefficients(ev1.model.base, rng.uniform(0.05, 3, n_max), rng.uniform(0.05, 3, n_max))
    ev1.rms(theta[:64])                                          # warm-up

    serial, pooled = [], []
    with ProcessPoolExecutor(max_workers=2) as ex:
        ev1.rms(theta[:2048], executor=ex)                       # start the workers
        for n in sizes:
            serial.append(_best(lambda n=n: ev1.rms(theta[:n]), args.repeats))
            pooled.append(_best(lambda n=n: ev1.rms(theta[:n], executor=ex), args.repeats))
    n_out = 4096 if not args.quick else 1024
    counts = [1, 2, 4, 8]
    by_outputs = []
    for k in counts:
        ev = ResponseEvaluator(list(OUTPUTS[:k]), case, ev1.model, method="residue")
        ev.rms(theta[:64])
        by_outputs.append(_best(lambda ev=ev: ev.rms(theta[:n_out]), args.repeats))
    from railride.vehicle.car_body import CarBody
    from railride.vehicle.parameters import VehicleParameters

    modes = [0, 1, 2, 3, 5]
    freqs = (9.0, 25.0, 45.0, 70.0, 100.0)
    n_bend = 2048 if not args.quick else 512
    by_modes = {"theta_c_ddot": [], "z_centre_ddot": []}
    for k in modes:
        p = VehicleParameters()
        if k:
            p = p.replace(car_body=CarBody(bending_frequencies=list(freqs[:k]), bending_damping=0.02))
        am = AffineHalfVehicle(p)
        th = stage_coefficients(am.base, rng.uniform(0.05, 3, n_bend), rng.uniform(0.05, 3, n_bend))
        for sig in by_modes:
            ev = ResponseEvaluator([sig], case, am, method="residue")
            ev.rms(th[:64])
            by_modes[sig].append(1e6 * _best(lambda ev=ev, th=th: ev.rms(th), args.repeats) / n_bend)
    ref_after = reference_us_per_design()
    ref = 0.5 * (ref_before + ref_after)

    print(f"reference loop: {ref:.0f} us/design here ({ref_before:.0f} before, {ref_after:.0f} after; "
          f"{REFERENCE_US:g} us on the target machine)")
    print("track sweep (ERRI-low 120 km/h, residue engine, theta_c_ddot), time against designs")
    print(f"{'designs':>8}{'serial [s]':>12}{'designs/s':>11}{'at 310 us':>11}{'2 proc [s]':>12}{'designs/s':>11}")
    for n, ts, tp in zip(sizes, serial, pooled):
        print(f"{n:8d}{ts:12.3f}{n / ts:11.0f}{n / ts * ref / REFERENCE_US:11.0f}{tp:12.3f}{n / tp:11.0f}")
    slope = np.polyfit(np.log(sizes[1:]), np.log(serial[1:]), 1)[0]
    print(f"  serial time ~ designs^{slope:.2f} (from {sizes[1]} designs up)")
    print(f"time against outputs evaluated together ({n_out} designs, serial)")
    print(f"{'outputs':>8}{'seconds':>10}{'per output':>12}")
    for k, t in zip(counts, by_outputs):
        print(f"{k:8d}{t:10.3f}{t / k:12.3f}")
    print(f"  {counts[-1]} outputs cost {by_outputs[-1] / by_outputs[0]:.2f} x one output")
    print(f"time per design against car-body bending modes ({n_bend} designs, serial) [us]")
    print(f"{'modes':>8}" + "".join(f"{sig:>16}" for sig in by_modes))
    for i, k in enumerate(modes):
        print(f"{k:8d}" + "".join(f"{by_modes[sig][i]:16.1f}" for sig in by_modes))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(14, 4))
    a1.loglog(sizes, serial, "o-", label="serial")
    a1.loglog(sizes, pooled, "s-", label="2 processes")
    a1.loglog(sizes, [s * ref / 1e6 for s in sizes], "k:", label="python-control loop (reference)")
    a1.set_xlabel("designs")
    a1.set_ylabel("wall time [s]")
    a1.set_title("time against designs (1 output)", fontsize=10)
    a1.grid(True, which="both", lw=0.3)
    a1.legend(fontsize=8)
    a2.plot(counts, by_outputs, "o-")
    a2.set_xlabel("outputs evaluated together")
    a2.set_ylabel("wall time [s]")
    a2.set_ylim(bottom=0)
    a2.set_title(f"time against outputs ({n_out} designs, serial)", fontsize=10)
    a2.grid(True, lw=0.3)
    for sig, mk in zip(by_modes, ("o-", "s--")):
        a3.plot(modes, by_modes[sig], mk, label=sig)
    a3.set_xlabel("car-body bending modes")
    a3.set_ylabel("serial time per design [us]")
    a3.set_ylim(bottom=0)
    a3.set_title(f"time against bending modes ({n_bend} designs)", fontsize=10)
    a3.grid(True, lw=0.3)
    a3.legend(fontsize=8)
    fig.suptitle(f"Track sweep, ERRI-low 120 km/h, residue engine; reference loop {ref:.0f} us/design here",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)
    print(f"figure: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
