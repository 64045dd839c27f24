"""Wall time of the long workloads, each beside the reference per-design loop timed in the same run.

Usage::

    .venv/bin/python benchmarks/bench_workloads.py [--only report,lqr,optimize] [--workers N]

Workloads (each a fresh process, output discarded):

- ``report``: ``railride report`` (the default report, all sections) into a
  temporary directory; target 15 s or less.
- ``lqr``: ``analyses/lqr_active.py``; target 20 s or less.
- ``optimize``: ``analyses/optimize_dampers.py --case track``; target 10 s or less.

The reference (:mod:`_reference`: the python-control loop of
``bench_sweep.py``) is timed before and after each workload and averaged, so
a machine whose load changes during the run is seen. Printed per workload:
seconds here, the ratio seconds / (reference time per design) in
"reference designs", and that ratio scaled to the machine where the
reference takes 310 us per design (the one the targets are stated for).
If the reference before and after differ by more than 30 %, the load of
the machine changed during the workload and no met / not met is printed.
``--workers N`` passes ``--workers N`` to the report and the optimization.
``--src DIR`` times another source tree (e.g. ``/path/to/main/src`` for a
before/after) with this checkout's scripts; every figure the scripts write
goes to this checkout's ``reports/figures``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _reference import REFERENCE_US, on_target_machine, reference_us_per_design  # noqa: E402
from _timing import compiled  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TARGETS_S = {"report": 15.0, "lqr": 20.0, "optimize": 10.0}

#: The reference timed before and after a workload must agree within this
#: factor; otherwise the machine's load changed and no verdict is given.
STEADY = 1.3


def _argv(name, tmp, workers):
    extra = ["--workers", str(workers)] if workers else []
    if name == "report":
        return [sys.executable, "-c", "import sys; from railride.cli import main; sys.exit(main())",
                "report", "--out", str(Path(tmp) / "report.pdf"), *extra]
    if name == "lqr":
        return [sys.executable, str(ROOT / "analyses" / "lqr_active.py")]
    return [sys.executable, str(ROOT / "analyses" / "optimize_dampers.py"), "--case", "track", *extra]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="report,lqr,optimize", help="comma list of report, lqr, optimize")
    ap.add_argument("--workers", type=int, default=None, help="pass --workers N to report and optimize")
    ap.add_argument("--src", default=str(ROOT / "src"), help="source tree to time (default this checkout's)")
    args = ap.parse_args(argv)
    names = [n.strip() for n in args.only.split(",") if n.strip()]
    env = dict(os.environ, PYTHONPATH=str(compiled(Path(args.src).resolve())) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               MPLBACKEND="Agg")
    print(f"source tree: {Path(args.src).resolve()}")
    print(f"{'workload':<10}{'seconds':>9}{'ref [us]':>10}{'ref designs':>13}{'at 310 us':>11}{'target':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            before = reference_us_per_design()
            t0 = time.perf_counter()
            proc = subprocess.run(_argv(name, tmp, args.workers), env=env, cwd=tmp,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            seconds = time.perf_counter() - t0
            after = reference_us_per_design()
            if proc.returncode != 0:
                print(f"{name}: failed (exit {proc.returncode}): {proc.stderr.strip().splitlines()[-1:]}")
                continue
            ref = 0.5 * (before + after)
            scaled = on_target_machine(seconds, ref)
            target = TARGETS_S[name]
            steady = max(before, after) / min(before, after) <= STEADY
            verdict = ("met" if scaled <= target else "NOT met") if steady else "unreliable: the load changed"
            print(f"{name:<10}{seconds:9.1f}{ref:10.0f}{seconds / ref * 1e6:13.0f}{scaled:10.1f}s"
                  f"{target:7.0f}s  {verdict}"
                  f"  (reference {before:.0f} / {after:.0f} us before / after)")
    print(f"'at 310 us': seconds x {REFERENCE_US:g} us / reference here; the targets are for that machine")
    return 0


if __name__ == "__main__":
    sys.exit(main())
