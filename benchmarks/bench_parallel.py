"""Serial against ``--workers N``, side by side in one run: the track sweep and a study report.

Usage (repository root)::

    .venv/bin/python benchmarks/bench_parallel.py [--repeats 7] [--workers 2] [--only sweep,report]
                                                  [--study FILE.toml] [--src DIR]

Workloads (each run a fresh ``railride`` process):

- ``sweep``: ``railride sweep --primary 0:3:201 --secondary 0:3:201 --case
  track --json`` (40,401 designs, the residue engine);
- ``sweep-large`` (only when asked for): the same at 401 x 401 (160,801
  designs), without a target, to show how the speed-up grows with the work;
- ``report``: ``railride report STUDY --json`` (default STUDY:
  ``benchmarks/studies/five-designs.toml``: five designs, three speeds, an
  optimization and two active layouts).

Serial and parallel runs alternate ``--repeats`` times (default 7), so a
change of the machine's load hits both. The speed-up is the fastest serial
run over the fastest parallel one, as :mod:`timeit` advises: the slower runs
are slowed by other work on the machine, not by railride. This matters here:
the virtual machines these benchmarks run on share their host, and a fixed
pure-Python loop, timed before every run (the ``host`` figure), takes up to
1.8 times as long from one second to the next with nothing else running in
the machine, and not on both cores alike (one may run it in half the time
the other takes): a serial run needs one fast core, a parallel run two. The
median of the pairs' ratios is printed beside it.

Printed per workload: the serial baseline (fastest and median wall time,
CPU time), the parallel run (fastest and median wall time, CPU time of the
main process and of its workers), the speed-up with the target (at least
1.6 on 2 cores) and PASS / NOT MET, and whether the output is the same as
the serial one (the sweep's JSON byte for byte; the report's JSON without
its ``seconds`` and ``path``). ``--workers N`` is N processes that compute:
the command's own and N - 1 forked workers
(:class:`railride._executors.CallerRuns`). The bound from the CPU times is
serial CPU / ((main CPU + workers' CPU) / N), the speed-up if the N
processes were busy all the time; wall time above that is time a process
waited (the start, the PDF). The host figure is the slowest over the
fastest of the probe loops: near 1 on a steady host. Above 1.3
(:data:`STEADY`, the rule of ``bench_workloads.py`` and ``bench_reports.py``
for a reference timed before and after) the host's speed changed during
the series and no verdict is given (``no verdict (host unsteady)``): the
fastest serial run then is one that had a fast core to itself, which the
parallel run, needing both, seldom matches (``docs/scaling.md``). The
figures are printed all the same. On a loaded machine (load average above
the cores) no verdict is meaningful; the script says so.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import ROOT, env_for, median, run_cli  # noqa: E402

TARGET = 1.6
#: The host figure (slowest over fastest probe loop of a series) above which the series gives no
#: verdict: the host's speed changed during it (the rule of bench_workloads.py and bench_reports.py)
STEADY = 1.3
SWEEP = ["sweep", "--primary", "0:3:201", "--secondary", "0:3:201", "--case", "track", "--json"]
#: A sweep four times as large (no target: it shows how the speed-up grows with the work)
SWEEP_LARGE = ["sweep", "--primary", "0:3:401", "--secondary", "0:3:401", "--case", "track", "--json"]
STUDY = ROOT / "benchmarks" / "studies" / "five-designs.toml"


def _report_numbers(stdout: bytes) -> dict:
    d = json.loads(stdout)
    return {k: v for k, v in d.items() if k not in ("seconds", "path")}


def host_probe_s() -> float:
    """Seconds of a fixed pure-Python loop (the fastest of five): how fast the host runs right now."""
    best = float("inf")
    for _ in range(5):
        t = time.perf_counter()
        sum(range(300_000))
        best = min(best, time.perf_counter() - t)
    return best


def measure(name, workers=2, repeats=7, study=STUDY, src=None):
    """Serial and parallel runs of one workload, alternating: a dict of the figures."""
    env = env_for(src)
    with tempfile.TemporaryDirectory() as tmp:
        if name in ("sweep", "sweep-large"):
            argv, same = (SWEEP if name == "sweep" else SWEEP_LARGE), (lambda a, b: a == b)
        else:
            argv = ["report", str(Path(study).resolve()), "--out", str(Path(tmp) / "r.pdf"), "--json"]
            same = lambda a, b: _report_numbers(a) == _report_numbers(b)  # noqa: E731
        serial, pooled, probes, identical = [], [], [], True
        for _ in range(repeats):
            probes.append(host_probe_s())
            s = run_cli(argv, env, cwd=tmp, keep_stdout=True)
            probes.append(host_probe_s())
            p = run_cli(argv + ["--workers", str(workers)], env, cwd=tmp, keep_stdout=True)
            identical &= same(s.stdout, p.stdout)
            serial.append(s)
            pooled.append(p)
    sw, pw = [r.wall_s for r in serial], [r.wall_s for r in pooled]
    scpu = median([r.cpu_s for r in serial])
    own, kids = median([r.self_cpu_s for r in pooled]), median([r.children_cpu_s for r in pooled])
    return {"name": name, "workers": workers, "serial_s": min(sw), "serial_median_s": median(sw),
            "serial_cpu_s": scpu, "parallel_s": min(pw), "parallel_median_s": median(pw),
            "parallel_self_cpu_s": own, "parallel_workers_cpu_s": kids, "speedup": min(sw) / min(pw),
            "median_pair_speedup": median([a / b for a, b in zip(sw, pw)]),
            "cpu_estimate": scpu / ((own + kids) / workers), "host_spread": max(probes) / min(probes),
            "identical": identical, "repeats": repeats}


def verdict(info) -> str:
    if not info["identical"]:
        return "NOT MET (output differs)"
    if info["name"] == "sweep-large":
        return "measured"
    if info["host_spread"] > STEADY:
        return "no verdict (host unsteady)"
    return "PASS" if info["speedup"] >= TARGET else "NOT MET"


def line(info) -> str:
    return (f"serial {info['serial_s']:.2f} s (median {info['serial_median_s']:.2f}, CPU {info['serial_cpu_s']:.2f} s), "
            f"--workers {info['workers']} {info['parallel_s']:.2f} s (median {info['parallel_median_s']:.2f}, CPU "
            f"{info['parallel_self_cpu_s']:.2f} s main + {info['parallel_workers_cpu_s']:.2f} s workers): "
            f"x{info['speedup']:.2f} fastest/fastest of {info['repeats']}, x{info['median_pair_speedup']:.2f} median "
            f"pair (bound from the CPU times x{info['cpu_estimate']:.2f}; host x{info['host_spread']:.2f}); "
            f"{'identical' if info['identical'] else 'DIFFERENT'} output")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7, help="runs of each (default 7)")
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
