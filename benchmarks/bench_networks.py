"""Track sweep rate with Maxwell secondary longitudinal dampers beside the plain model's, in one run.

Usage::

    .venv/bin/python benchmarks/bench_networks.py [--designs 4096] [--repeats 5] [--wall]

In one fresh process with ``OPENBLAS_NUM_THREADS=1``, on the same random
stage designs (weights U(0.05, 3)), it times
``ResponseEvaluator(["theta_c_ddot"], TrackCase("erri-low", 120)).rms``
(the residue engine, serial) for

* ``plain``: the Table 2 vehicle (springs and dampers; symmetry blocks,
  rigid-body deflation, as in ``bench_track.py``);
* ``maxwell``: the same vehicle with
  ``secondary_longitudinal = "parallel(spring(k_2x), series(damper(c_2x), spring(5.0e6)))"``
  (a damper on end mounts of 5 MN/m: two massless internal nodes; the
  symmetry blocks of the network model, a batched descriptor realization and
  one eigendecomposition per seen block and design,
  :mod:`railride.analysis.batched._networks`),

interleaved with the reference per-design loop of :mod:`_reference`
``--repeats`` times (reference, plain, maxwell, ...), and takes the median
of each. Printed: designs/s of each, the network's rate as a fraction of
the plain model's, each rate scaled to the machine where the reference takes
310 us per design (``designs/s x reference / 310 us``), and the target
(15,000 designs/s with the Maxwell dampers on that machine) with PASS / NOT
MET. The CPU time of the process is used (``--wall``: wall times); on a
loaded machine the CPU-time ratio is the steadier.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent

#: The network of the benchmark (docs/networks.md: Maxwell damper).
MAXWELL = "parallel(spring(k_2x), series(damper(c_2x), spring(5.0e6)))"

#: Target with the Maxwell dampers on the 310 us machine, designs/s.
TARGET = 15000.0

_CHILD = r"""
import json, statistics, sys, time
import numpy as np
sys.path.insert(0, {here!r})
from _reference import reference_us_per_design
from railride.analysis.batched.evaluator import ResponseEvaluator
from railride.analysis.cases import TrackCase
from railride.analysis.batched.affine import AffineHalfVehicle, stage_coefficients
from railride.vehicle.networks import Networks
from railride.vehicle.parameters import VehicleParameters
clock = time.perf_counter if {wall!r} else time.process_time
p = VehicleParameters()
models = {{"plain": AffineHalfVehicle(p),
          "maxwell": AffineHalfVehicle(p.replace(networks=Networks({{"secondary_longitudinal": {net!r}}})))}}
case = TrackCase("erri-low", 120.0)
evs = {{k: ResponseEvaluator(["theta_c_ddot"], case, m) for k, m in models.items()}}
n = {n}
rng = np.random.default_rng(0)
wp, ws = rng.uniform(0.05, 3, n), rng.uniform(0.05, 3, n)
theta = stage_coefficients(models["plain"].base, wp, ws)
for ev in evs.values():
    ev.rms(theta[:64])
reference_us_per_design(n=20, repeats=1)
refs, times = [], {{k: [] for k in evs}}
for _ in range({repeats}):
    refs.append(reference_us_per_design(n=100, repeats=1, clock=clock))
    for k, ev in evs.items():
        t = clock()
        ev.rms(theta)
        times[k].append((clock() - t) / n * 1e6)
print(json.dumps({{"ref_us": statistics.median(refs), "ref_spread": max(refs) / min(refs),
                  "us": {{k: statistics.median(v) for k, v in times.items()}},
                  "engines": {{k: type(ev).__name__ for k, ev in evs.items()}}}}))
"""


def measure(designs=4096, repeats=5, wall=False) -> dict:
    """Run the child; returns its JSON plus the rates."""
    from _reference import REFERENCE_US

    code = _CHILD.format(here=str(HERE), n=designs, repeats=repeats, wall=wall, net=MAXWELL)
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"bench_networks: the child failed: {proc.stderr.strip().splitlines()[-1:]}")
    info = json.loads(proc.stdout.strip().splitlines()[-1])
    info["rate"] = {k: 1e6 / us for k, us in info["us"].items()}
    info["at_310"] = {k: r * info["ref_us"] / REFERENCE_US for k, r in info["rate"].items()}
    info["network_over_plain"] = info["rate"]["maxwell"] / info["rate"]["plain"]
    info["verdict"] = "PASS" if info["at_310"]["maxwell"] >= TARGET else "NOT MET"
    return info


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=4096)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--wall", action="store_true", help="wall times instead of CPU times")
    ap.add_argument("--json", action="store_true", help="print the measurement as JSON")
    args = ap.parse_args(argv)
    info = measure(args.designs, args.repeats, args.wall)
    if args.json:
        print(json.dumps(info))
        return 0
    print(f"reference: {info['ref_us']:.0f} us per design (spread {info['ref_spread']:.2f}), "
          f"{args.designs} designs, median of {args.repeats}, {'wall' if args.wall else 'CPU'} time, "
          f"load average {os.getloadavg()[0]:.2f}")
    for k in ("plain", "maxwell"):
        print(f"  {k:8s} {info['engines'][k]:24s} {info['rate'][k]:9.0f} designs/s   "
              f"{info['at_310'][k]:9.0f} at 310 us")
    print(f"  maxwell / plain: {info['network_over_plain']:.3f}; target {TARGET:.0f} designs/s at 310 us "
          f"with the Maxwell dampers: {info['verdict']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
