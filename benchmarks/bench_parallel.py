"""Serial against ``--workers N``, side by side in one run: the track sweep and a study report.

Usage (repository root)::

    .venv/bin/python benchmarks/bench_parallel.py [--repeats 3] [--workers 2] [--only sweep,report]
                                                  [--study FILE.toml] [--src DIR]

Workloads (each run a fresh ``railride`` process):

- ``sweep``: ``railride sweep --primary 0:3:201 --secondary 0:3:201 --case
  track --json`` (40,401 designs, the residue engine);
- ``sweep-large`` (only when asked for): the same at 401 x 401 (160,801
  designs), without a target, to show how the speed-up grows with the work;
- ``report``: ``railride report STUDY --json`` (default STUDY:
  ``benchmarks/studies/five-designs.toml``: five designs, three speeds, an
  optimization and two active layouts).

Serial and parallel runs alternate ``--repeats`` times, so a change of the
machine's load hits both. Printed per workload: the serial baseline (median
wall time and CPU time), the parallel run (median wall time, CPU time of the
main process and of its workers), the speed-up (serial / parallel wall
time) with the target (at least 1.6 on 2 cores) and PASS / NOT MET, and
whether the output is the same as the serial one (the sweep's JSON byte for
byte; the report's JSON without its ``seconds`` and ``path``). ``--workers
N`` is N processes that compute: the command's own and N - 1 forked
workers (:class:`railride._executors.CallerRuns`). The last column bounds
the speed-up on N idle cores from the CPU times: serial CPU / ((main CPU +
workers' CPU) / N), the speed-up if the N processes were busy all the time;
wall time above that is time a process waited (the start, the document, the
PDF). On a loaded machine (load average above the cores) the wall-time
verdict is not meaningful; the script says so.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import ROOT, env_for, median, run_cli  # noqa: E402

TARGET = 1.6
SWEEP = ["sweep", "--primary", "0:3:201", "--secondary", "0:3:201", "--case", "track", "--json"]
#: A sweep four times as large (no target: it shows how the speed-up grows with the work)
SWEEP_LARGE = ["sweep", "--primary", "0:3:401", "--secondary", "0:3:401", "--case", "track", "--json"]
STUDY = ROOT / "benchmarks" / "studies" / "five-designs.toml"


def _report_numbers(stdout: bytes) -> dict:
    d = json.loads(stdout)
    return {k: v for k, v in d.items() if k not in ("seconds", "path")}


def measure(name, workers=2, repeats=3, study=STUDY, src=None):
    """Serial and parallel runs of one workload, alternating: a dict of the figures."""
    env = env_for(src)
    with tempfile.TemporaryDirectory() as tmp:
        if name in ("sweep", "sweep-large"):
            argv, same = (SWEEP if name == "sweep" else SWEEP_LARGE), (lambda a, b: a == b)
        else:
            argv = ["report", str(Path(study).resolve()), "--out", str(Path(tmp) / "r.pdf"), "--json"]
            same = lambda a, b: _report_numbers(a) == _report_numbers(b)  # noqa: E731
        serial, pooled, identical = [], [], True
        for _ in range(repeats):
            s = run_cli(argv, env, cwd=tmp, keep_stdout=True)
            p = run_cli(argv + ["--workers", str(workers)], env, cwd=tmp, keep_stdout=True)
            identical &= same(s.stdout, p.stdout)
            serial.append(s)
            pooled.append(p)
    sw, pw = median([r.wall_s for r in serial]), median([r.wall_s for r in pooled])
    scpu = median([r.cpu_s for r in serial])
    own, kids = median([r.self_cpu_s for r in pooled]), median([r.children_cpu_s for r in pooled])
    return {"name": name, "workers": workers, "serial_s": sw, "serial_cpu_s": scpu, "parallel_s": pw,
            "parallel_self_cpu_s": own, "parallel_workers_cpu_s": kids, "speedup": sw / pw,
            "cpu_estimate": scpu / ((own + kids) / workers), "identical": identical, "repeats": repeats}


def verdict(info) -> str:
    if not info["identical"]:
        return "NOT MET (output differs)"
    if info["name"] == "sweep-large":
        return "measured"
    return "PASS" if info["speedup"] >= TARGET else "NOT MET"


def line(info) -> str:
    return (f"serial {info['serial_s']:.2f} s (CPU {info['serial_cpu_s']:.2f} s), --workers {info['workers']} "
            f"{info['parallel_s']:.2f} s (CPU {info['parallel_self_cpu_s']:.2f} s main + "
            f"{info['parallel_workers_cpu_s']:.2f} s workers): x{info['speedup']:.2f} "
            f"(bound from the CPU times x{info['cpu_estimate']:.2f}); "
            f"{'identical' if info['identical'] else 'DIFFERENT'} output")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3, help="runs of each (median; default 3)")
    ap.add_argument("--workers", type=int, default=2, help="the parallel runs' --workers (default 2)")
    ap.add_argument("--only", default="sweep,report", help="comma list of sweep, report, sweep-large")
    ap.add_argument("--study", default=str(STUDY), help="the study of the report workload")
    ap.add_argument("--src", default=None, help="source tree to time (default this checkout's src)")
    args = ap.parse_args(argv)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average {load:.1f} on {os.cpu_count()} CPUs"
          + ("  (loaded: the wall-time verdicts need a quiet machine)" if load > (os.cpu_count() or 1) else ""))
    for name in [n.strip() for n in args.only.split(",") if n.strip()]:
        info = measure(name, args.workers, args.repeats, args.study, args.src)
        print(f"{name:<11} target {'-' if name == 'sweep-large' else f'x{TARGET:g}':<5} {verdict(info):<8}  {line(info)}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
