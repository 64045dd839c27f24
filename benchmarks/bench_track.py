"""Track sweep rate of the residue engine (serial, one output), rigid and flexible car body, beside the reference loop.

Usage::

    .venv/bin/python benchmarks/bench_track.py [--designs 4096] [--models rigid,9,9+25+45]
                                               [--repeats 5] [--src OLD/src ...] [--wall]

For each source tree (this checkout's ``src`` first, then every ``--src``)
and each model (``rigid``: the Table 2 vehicle; ``9``: a flexible car body
with one bending mode at 9 Hz; ``9+25+45``: three modes), in a fresh
process with ``OPENBLAS_NUM_THREADS=1`` (serial means one thread), it times
``ResponseEvaluator(["theta_c_ddot"], TrackCase("erri-low", 120),
method="residue").rms`` on the same random stage designs (weights U(0.05,
3)) and the reference per-design loop of :mod:`_reference`, **interleaved**
``--repeats`` times (reference, sweep, reference, sweep, ...), and takes
the median of each. Times are CPU times of the process (``--wall``: wall
times); on an idle machine the two agree, on a loaded one the CPU-time
ratio is the steadier.

Printed per tree and model: designs/s here, the reference's time per
design here, the ratio of the two per-design times (the sweep's cost in
"reference designs"), the rate scaled to the machine where the reference
takes 310 us per design (the targets' machine: ``designs/s x reference /
310 us``), the target and PASS / NOT MET, and the largest relative
difference of the RMS values to the first tree's. Targets: 20,000
designs/s for the rigid model, 10,000 with one bending mode (three modes:
measured, no target).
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

#: Targets on the 310 us machine, designs/s (None: measured only).
TARGETS = {"rigid": 20000.0, "9": 10000.0, "9+25+45": None}

_CHILD = r"""
import json, statistics, sys, time
import numpy as np
sys.path.insert(0, {here!r})
from _reference import reference_us_per_design
from railride.analysis.batched.evaluator import ResponseEvaluator
from railride.analysis.cases import TrackCase
from railride.analysis.batched.affine import AffineHalfVehicle, stage_coefficients
from railride.vehicle.parameters import VehicleParameters
clock = time.perf_counter if {wall!r} else time.process_time
model = {model!r}
am = None
if model != "rigid":
    from railride.vehicle.car_body import CarBody
    freqs = tuple(float(f) for f in model.split("+"))
    am = AffineHalfVehicle(VehicleParameters().replace(car_body=CarBody(bending_frequencies=freqs)))
n = {n}
ev = ResponseEvaluator(["theta_c_ddot"], TrackCase("erri-low", 120.0), am, method="residue")
rng = np.random.default_rng(0)
theta = stage_coefficients(ev.model.base, rng.uniform(0.05, 3, n), rng.uniform(0.05, 3, n))
ev.rms(theta[:64])
reference_us_per_design(n=20, repeats=1)
refs, sweeps = [], []
for _ in range({repeats}):
    refs.append(reference_us_per_design(n=100, repeats=1, clock=clock))
    t = clock()
    rms = ev.rms(theta)[0]
    sweeps.append((clock() - t) / n * 1e6)
np.save({out!r}, rms)
print(json.dumps({{"sweep_us": statistics.median(sweeps), "ref_us": statistics.median(refs),
                  "ref_spread": max(refs) / min(refs), "n_dof": int(ev.model.M.shape[0])}}))
"""


def measure(models=("rigid", "9", "9+25+45"), designs=4096, repeats=5, trees=None, wall=False):
    """Run the children; returns ``[(tree, model, info, rms)]`` (info: the child's JSON plus the rates)."""
    import numpy as np

    from _reference import REFERENCE_US

    trees = trees or [str(ROOT / "src")]
    results = []
    for model in models:
        for k, tree in enumerate(trees):
            out = f"/tmp/bench_track_{os.getpid()}_{k}.npy"
            code = _CHILD.format(here=str(HERE), n=designs, out=out, model=model, repeats=repeats, wall=wall)
            env = dict(os.environ, PYTHONPATH=tree, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
            proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
            if proc.returncode != 0:
                print(f"{tree} ({model}): failed: {proc.stderr.strip().splitlines()[-1:]}")
                continue
            info = json.loads(proc.stdout.strip().splitlines()[-1])
            info["rate"] = 1e6 / info["sweep_us"]
            info["ratio"] = info["sweep_us"] / info["ref_us"]
            info["at_310"] = info["rate"] * info["ref_us"] / REFERENCE_US
            info["target"] = TARGETS.get(model)
            results.append((tree, model, info, np.load(out)))
            os.unlink(out)
    return results


def verdict(info) -> str:
    if info["target"] is None:
        return "measured"
    return "PASS" if info["at_310"] >= info["target"] else "NOT MET"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=4096)
    ap.add_argument("--models", default="rigid,9,9+25+45",
                    help="comma list: rigid, or bending frequencies joined by + (e.g. 9+25+45)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--src", action="append", default=[], help="another source tree to time beside this one")
    ap.add_argument("--wall", action="store_true", help="wall times instead of CPU times")
    args = ap.parse_args(argv)
    import numpy as np

    trees = [str(ROOT / "src")] + args.src
    models = [m.strip() for m in args.models.split(",") if m.strip()]
    results = measure(models, args.designs, args.repeats, trees, args.wall)
    clock = "wall" if args.wall else "CPU"
    print(f"{'tree':<32}{'model':>9}{'DOFs':>5}{'designs/s':>11}{'ref [us]':>9}{'ratio':>8}"
          f"{'at 310 us':>11}{'target':>8}  verdict")
    first = {}
    for tree, model, info, rms in results:
        diff = ""
        if model in first:
            diff = f"  max rel. difference to the first tree {np.abs(rms / first[model] - 1).max():.1e}"
        else:
            first[model] = rms
        target = f"{info['target']:8.0f}" if info["target"] else f"{'-':>8}"
        print(f"{tree[-32:]:<32}{model:>9}{info['n_dof']:5d}{info['rate']:11.0f}{info['ref_us']:9.0f}"
              f"{info['ratio']:8.3f}{info['at_310']:11.0f}{target}  {verdict(info)}"
              f"  (reference spread {info['ref_spread']:.2f}){diff}")
    print(f"{clock} times, medians of {args.repeats} interleaved repeats of {args.designs} designs; "
          "'ratio': sweep time per design / reference time per design; "
          "'at 310 us': designs/s x reference / 310 us")
    return 0


if __name__ == "__main__":
    sys.exit(main())
