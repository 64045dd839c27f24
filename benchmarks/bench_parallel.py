"""Serial against ``--workers N``, side by side in one run: the track sweep and a study report.

Usage (repository root)::

    .venv/bin/python benchmarks/bench_parallel.py [--repeats 7] [--max-pairs 21] [--workers 2]
                                                  [--only sweep,report] [--study FILE.toml] [--src DIR]

Workloads (each run a fresh ``railride`` process):

- ``sweep``: ``railride sweep --primary 0:3:201 --secondary 0:3:201 --case
  track --json`` (40,401 designs, the residue engine);
- ``sweep-large`` (only when asked for): the same at 401 x 401 (160,801
  designs), without a target, to show how the speed-up grows with the work;
- ``report``: ``railride report STUDY --json`` (default STUDY:
  ``benchmarks/studies/five-designs.toml``: five designs, three speeds, an
  optimization and two active layouts).

Serial and parallel runs alternate, a pair at a time, while a thread of this
process samples how fast each CPU runs (:class:`_host.HostMonitor`: a fixed
loop on each CPU every 0.25 s). The virtual machines these benchmarks run
on share their host, and each CPU has episodes, from a fraction of a
second to tens of seconds, in which it runs the same code in half the time,
independently of the other: a serial run needs one fast CPU, a parallel run
two, so a pair means something only where both CPUs ran at one speed
through both runs. Such a pair is *steady*: the slowest sample over the
fastest at most 1.3 (:data:`STEADY`, the ratio ``bench_workloads.py`` and
``bench_reports.py`` allow between their reference loops). Pairs are run
until ``--repeats`` (default 7) are steady or ``--max-pairs`` (default 3 x
``--repeats``) have run; which pairs count depends on the samples only,
never on railride's times. The speed-up is the fastest serial run over the
fastest parallel one of the steady pairs, as :mod:`timeit` advises (a
slower run was slowed by other work), with the median of their ratios
beside it; fewer than 3 steady pairs (or ``--repeats``, if fewer) give no
verdict (``no verdict (host unsteady)``, ``docs/scaling.md``). The figures
of all pairs are printed too, and each pair as it ends (on stderr).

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
waited (the start, the PDF). The host figure is the largest spread of a
pair. On a loaded machine (load average above the cores) no verdict is
meaningful; the script says so.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _host import HostMonitor  # noqa: E402
from _timing import ROOT, env_for, median, run_cli  # noqa: E402

TARGET = 1.6
#: The host figure of a pair (slowest over fastest probe loop on the CPUs during its two runs) above
#: which the pair is not steady: the host's speed changed during it (the ratio bench_workloads.py and
#: bench_reports.py allow between their reference loops)
STEADY = 1.3
SWEEP = ["sweep", "--primary", "0:3:201", "--secondary", "0:3:201", "--case", "track", "--json"]
#: A sweep four times as large (no target: it shows how the speed-up grows with the work)
SWEEP_LARGE = ["sweep", "--primary", "0:3:401", "--secondary", "0:3:401", "--case", "track", "--json"]
STUDY = ROOT / "benchmarks" / "studies" / "five-designs.toml"


def _report_numbers(stdout: bytes) -> dict:
    d = json.loads(stdout)
    return {k: v for k, v in d.items() if k not in ("seconds", "path")}


def measure(name, workers=2, repeats=7, study=STUDY, src=None, max_pairs=None, progress=None):
    """Serial and parallel runs of one workload, alternating, until ``repeats`` steady pairs: a dict of the figures.

    A pair is a serial run and a parallel run with the host's CPUs sampled
    throughout (:class:`_host.HostMonitor`); it is steady when the slowest of those
    samples over the fastest is at most :data:`STEADY`. Pairs are run until ``repeats`` of
    them are steady or ``max_pairs`` (default ``3 * repeats``) have run; which pairs
    count depends on the samples only, never on railride's times. ``progress``, if
    given, is called with a line of text after each pair.
    """
    env = env_for(src)
    max_pairs = 3 * repeats if max_pairs is None else max_pairs
    with tempfile.TemporaryDirectory() as tmp:
        if name in ("sweep", "sweep-large"):
            argv, same = (SWEEP if name == "sweep" else SWEEP_LARGE), (lambda a, b: a == b)
        else:
            argv = ["report", str(Path(study).resolve()), "--out", str(Path(tmp) / "r.pdf"), "--json"]
            same = lambda a, b: _report_numbers(a) == _report_numbers(b)  # noqa: E731
        pairs, identical = [], True
        while len(pairs) < max_pairs and sum(p["steady"] for p in pairs) < repeats:
            with HostMonitor() as host:
                s = run_cli(argv, env, cwd=tmp, keep_stdout=True)
                p = run_cli(argv + ["--workers", str(workers)], env, cwd=tmp, keep_stdout=True)
            identical &= same(s.stdout, p.stdout)
            spread = host.spread
            pairs.append({"serial": s, "parallel": p, "spread": spread, "steady": spread <= STEADY})
            if progress:
                progress(f"{name} pair {len(pairs)}: serial {s.wall_s:.2f} s, --workers {workers} {p.wall_s:.2f} s, "
                         f"host x{spread:.2f} ({'steady' if spread <= STEADY else 'unsteady'})")
    steady = [q for q in pairs if q["steady"]]
    use = steady or pairs                       # the figures of the steady pairs; of all when none was steady
    sw, pw = [q["serial"].wall_s for q in use], [q["parallel"].wall_s for q in use]
    aw, apw = [q["serial"].wall_s for q in pairs], [q["parallel"].wall_s for q in pairs]
    scpu = median([q["serial"].cpu_s for q in use])
    own = median([q["parallel"].self_cpu_s for q in use])
    kids = median([q["parallel"].children_cpu_s for q in use])
    return {"name": name, "workers": workers, "pairs": len(pairs), "steady_pairs": len(steady),
            "serial_s": min(sw), "serial_median_s": median(sw),
            "serial_cpu_s": scpu, "parallel_s": min(pw), "parallel_median_s": median(pw),
            "parallel_self_cpu_s": own, "parallel_workers_cpu_s": kids, "speedup": min(sw) / min(pw),
            "median_pair_speedup": median([a / b for a, b in zip(sw, pw)]),
            "all_pairs_speedup": min(aw) / min(apw),
            "cpu_estimate": scpu / ((own + kids) / workers),
            "host_spread": max(q["spread"] for q in pairs), "identical": identical, "repeats": repeats}


def verdict(info) -> str:
    if not info["identical"]:
        return "NOT MET (output differs)"
    if info["name"] == "sweep-large":
        return "measured"
    if info["steady_pairs"] < min(3, info["repeats"]):
        return "no verdict (host unsteady)"
    return "PASS" if info["speedup"] >= TARGET else "NOT MET"


def line(info) -> str:
    which = (f"{info['steady_pairs']} steady pairs of {info['pairs']}" if info["steady_pairs"]
             else f"{info['pairs']} pairs, none steady")
    # the verdict's figures to three decimals: at two, x1.595 (NOT MET) would print as x1.60
    return (f"serial {info['serial_s']:.3f} s (median {info['serial_median_s']:.2f}, CPU {info['serial_cpu_s']:.2f} s), "
            f"--workers {info['workers']} {info['parallel_s']:.3f} s (median {info['parallel_median_s']:.2f}, CPU "
            f"{info['parallel_self_cpu_s']:.2f} s main + {info['parallel_workers_cpu_s']:.2f} s workers): "
            f"x{info['speedup']:.3f} fastest/fastest of {which}, x{info['median_pair_speedup']:.3f} median "
            f"pair (x{info['all_pairs_speedup']:.3f} over all pairs; bound from the CPU times "
            f"x{info['cpu_estimate']:.2f}; host up to x{info['host_spread']:.2f} in a pair); "
            f"{'identical' if info['identical'] else 'DIFFERENT'} output")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7, help="steady pairs wanted of each workload (default 7)")
    ap.add_argument("--max-pairs", type=int, default=None, help="pairs run at most (default 3 x --repeats)")
    ap.add_argument("--workers", type=int, default=2, help="the parallel runs' --workers (default 2)")
    ap.add_argument("--only", default="sweep,report", help="comma list of sweep, report, sweep-large")
    ap.add_argument("--study", default=str(STUDY), help="the study of the report workload")
    ap.add_argument("--src", default=None, help="source tree to time (default this checkout's src)")
    args = ap.parse_args(argv)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average {load:.1f} on {os.cpu_count()} CPUs"
          + ("  (loaded: the wall-time verdicts need a quiet machine)" if load > (os.cpu_count() or 1) else ""))
    for name in [n.strip() for n in args.only.split(",") if n.strip()]:
        info = measure(name, args.workers, args.repeats, args.study, args.src, args.max_pairs,
                       progress=lambda text: print(f"  {text}", file=sys.stderr, flush=True))
        print(f"{name:<11} target {'-' if name == 'sweep-large' else f'x{TARGET:g}':<5} {verdict(info):<8}  {line(info)}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
