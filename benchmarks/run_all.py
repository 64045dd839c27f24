"""Every benchmark figure with its target and PASS / NOT MET, in one run.

Usage (from the repository root)::

    .venv/bin/python benchmarks/run_all.py [--quick] [--skip cli,startup,track,accuracy,parallel,reports,workloads,suite]

Runs, each beside the reference per-design python-control loop
(:mod:`_reference`) or the baseline it is compared with, timed in the same run:

- ``cli``: ``bench_cli.py`` (slowest ``railride [COMMAND] --help``, < 0.3 s);
- ``startup``: ``bench_startup.py`` (``railride modes`` and ``railride
  weighting Wk`` at most 0.5 x ``python -c "import control"``);
- ``track``: ``bench_track.py`` (residue-engine track sweep, serial, one
  output: rigid >= 20,000 designs/s, one bending mode >= 10,000, three
  bending modes measured), CPU times interleaved with the reference;
- ``accuracy``: residue engine against the lagged-covariance method of
  ``track_response_rms`` (independent: Lyapunov equation and matrix
  exponentials) on random designs, rigid and one bending mode, largest
  relative difference <= 1e-9;
- ``parallel``: ``bench_parallel.py`` (the 201 x 201 track sweep and the
  five-design study report, serial against ``--workers 2`` alternating
  with the host's CPUs sampled throughout, until 7 (sweep) or 5 (report)
  pairs were steady, both CPUs at one speed, or three times as many ran:
  speed-up at least 1.6 each, the serial baseline beside it, the outputs
  identical; no verdict with fewer than 3 steady pairs);
- ``reports``: ``bench_reports.py`` (the default report and
  ``examples/study.toml`` at most 25, the five-design study at most 45, in
  units of 1,000 reference designs);
- ``workloads``: ``bench_workloads.py --only lqr,optimize`` (``lqr_active.py``
  <= 20 s, ``optimize_dampers.py --case track`` <= 10 s; a few minutes);
- ``suite``: ``python -m pytest -n auto`` wall time with one BLAS thread, as
  ``make test`` runs it (one pytest-xdist process per CPU): under 5 minutes
  on 2 cores (a few minutes).

``--quick``: fewer designs and repeats (a rough check, not the figure).
On a shared machine rely on the ratios; the verdicts are meant for an idle
2-core machine.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT / "src"))          # this checkout's library, not an installed one

PARTS = ("cli", "startup", "track", "accuracy", "parallel", "reports", "workloads", "suite")


def _env():
    return dict(os.environ, PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""),
                MPLBACKEND="Agg")


def _cli(rows, quick):
    out = subprocess.run([sys.executable, str(HERE / "bench_cli.py"), "--repeats", "3" if quick else "7"],
                         env=_env(), capture_output=True, text=True).stdout
    m = re.search(r"slowest: ([0-9.]+) s \(([0-9.]+) x python -c pass\): target (met|NOT met)", out)
    if not m:
        rows.append(("CLI --help start-up (slowest command)", "< 0.3 s", "failed to run", "NOT MET"))
        return
    rows.append(("CLI --help start-up (slowest command)", "< 0.3 s",
                 f"{float(m[1]):.3f} s ({m[2]} x python -c pass)", "PASS" if m[3] == "met" else "NOT MET"))


def _track(rows, quick):
    from bench_track import measure, verdict

    for _tree, model, info, _ in measure(designs=1024 if quick else 4096, repeats=3 if quick else 5):
        label = {"rigid": "track sweep, rigid model", "9": "track sweep, 1 bending mode (9 Hz)",
                 "9+25+45": "track sweep, 3 bending modes (9, 25, 45 Hz)"}[model]
        target = f">= {info['target']:,.0f} designs/s" if info["target"] else "measured"
        rows.append((label, target,
                     f"{info['at_310']:,.0f} designs/s at 310 us ({info['rate']:,.0f} here, "
                     f"{info['ratio']:.3f} reference designs per design, reference {info['ref_us']:.0f} us)",
                     verdict(info).replace("measured", "-")))


def _accuracy(rows, quick):
    import numpy as np

    from railride.analysis.batched.affine import AffineHalfVehicle, stage_coefficients
    from railride.analysis.batched.evaluator import ResponseEvaluator
    from railride.analysis.cases import TrackCase
    from railride.analysis.random_response import track_response_rms
    from railride.vehicle.car_body import CarBody
    from railride.vehicle.model import HalfVehicle
    from railride.vehicle.parameters import VehicleParameters

    n = 8 if quick else 30
    worst = 0.0
    for body in (None, CarBody(bending_frequencies=(9.0,))):
        am = AffineHalfVehicle(VehicleParameters().replace(car_body=body)) if body else AffineHalfVehicle()
        signals = [("theta_c_ddot", None), ("z_front_ddot", "sperling-vertical"), ("z_c_ddot", None)]
        rng = np.random.default_rng(7)
        w = rng.uniform(0.0, 3.0, size=(n, 2))
        w[0] = 0.0                                       # zero weights: the rigid-body modes
        theta = stage_coefficients(am.base, w[:, 0], w[:, 1])
        # all signals in one evaluator (every block seen), and each alone (the sweep's
        # configuration: blocks the output does not see are skipped, constant ones reused)
        together = ResponseEvaluator(signals, TrackCase("erri-low", 120.0), am, method="residue").rms(theta)
        alone = np.concatenate([ResponseEvaluator([s], TrackCase("erri-low", 120.0), am, method="residue").rms(theta)
                                for s in signals])
        for k, t in enumerate(theta):
            model = HalfVehicle(am.parameters(t))
            for j, (out, wt) in enumerate(signals):
                ref = track_response_rms(model, out, "erri-low", 120.0, weighting=wt, method="covariance")
                worst = max(worst, abs(together[j, k] / ref - 1), abs(alone[j, k] / ref - 1))
    rows.append(("residue engine vs covariance method", "<= 1e-9 relative",
                 f"{worst:.1e} ({n} designs x 3 signals, together and alone, rigid and 1 bending mode)",
                 "PASS" if worst <= 1e-9 else "NOT MET"))


def _startup(rows, quick):
    from bench_startup import TARGET, measure

    m = measure(repeats=3 if quick else 7)
    base = m.pop("import control")
    for k, t in m.items():
        rows.append((f"start-up: {k}", f"<= {TARGET:g} x import control",
                     f"x{t / base:.2f} ({t:.3f} s against {base:.3f} s)", "PASS" if t / base <= TARGET else "NOT MET"))


def _parallel(rows, quick):
    from bench_parallel import TARGET, line, measure, verdict

    labels = {"sweep": "--workers 2: 201 x 201 track sweep", "report": "--workers 2: five-design study report"}
    for name in ("sweep", "report"):
        try:
            steady = 1 if quick else {"sweep": 7, "report": 5}[name]
            info = measure(name, 2, steady, max_pairs=3 * steady,
                           progress=lambda text: print(f"  {text}", file=sys.stderr, flush=True))
        except RuntimeError as exc:
            rows.append((labels[name], f">= x{TARGET:g} serial", f"failed: {exc}", "NOT MET"))
            continue
        rows.append((labels[name], f">= x{TARGET:g} serial", line(info), verdict(info)))


def _reports(rows, quick):
    from bench_reports import LABELS, line, measure, verdict

    for name in ("default", "example", "five"):
        try:
            info = measure(name)
        except RuntimeError as exc:
            rows.append((LABELS[name], "-", f"failed: {exc}", "NOT MET"))
            continue
        rows.append((LABELS[name], f"<= x{info['target']:g} (1000 reference designs)", line(info), verdict(info)))


def _workloads(rows, quick):
    out = subprocess.run([sys.executable, str(HERE / "bench_workloads.py"), "--only", "lqr,optimize"], env=_env(),
                         capture_output=True, text=True).stdout
    targets = {"report": "railride report (default)", "lqr": "analyses/lqr_active.py",
               "optimize": "analyses/optimize_dampers.py --case track"}
    for line in out.splitlines():
        name = line.split()[0] if line.split() else ""
        if name in targets:
            m = re.match(r"\S+\s+([0-9.]+)\s+([0-9]+)\s+([0-9]+)\s+([0-9.]+)s\s+([0-9]+)s\s+(.*?)  \(", line)
            if not m:
                rows.append((targets[name], "-", line.strip(), "NOT MET"))
                continue
            v = {"met": "PASS", "NOT met": "NOT MET"}.get(m[6], "no verdict (load changed)")
            rows.append((targets[name], f"<= {m[5]} s", f"{m[4]} s at 310 us ({m[1]} s here, reference {m[2]} us)", v))


def _suite(rows, quick):
    t0 = time.perf_counter()
    env = dict(_env(), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")   # as make test
    proc = subprocess.run([sys.executable, "-m", "pytest", "-n", "auto", "-rfE", "-p", "no:cacheprovider"], cwd=ROOT,
                          env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    tail = [ln for ln in proc.stdout.splitlines() if " passed" in ln or " failed" in ln]
    for ln in proc.stdout.splitlines():             # which tests failed, if any
        if ln.startswith(("FAILED ", "ERROR ")):
            print(f"  {ln}", flush=True)
    rows.append(("test suite (python -m pytest -n auto)", "< 300 s on 2 cores",
                 f"{wall:.0f} s wall ({tail[-1].strip('= ') if tail else 'exit ' + str(proc.returncode)})",
                 ("PASS" if wall < 300 else "NOT MET") if proc.returncode == 0 else "NOT MET (failures)"))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer designs and repeats (rough)")
    ap.add_argument("--skip", default="", help=f"comma list of parts to skip: {', '.join(PARTS)}")
    args = ap.parse_args(argv)
    skip = {s.strip() for s in args.skip.split(",") if s.strip()}
    rows = []
    for part in PARTS:
        if part not in skip:
            print(f"running {part} ...", flush=True)
            globals()[f"_{part}"](rows, args.quick)
    w = [max(len(r[i]) for r in rows) for i in range(2)] if rows else [0, 0]
    print()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average at the end {load:.1f} on {os.cpu_count()} CPUs"
          + (": loaded, the verdicts are meant for a quiet machine" if load > (os.cpu_count() or 1) else ""))
    for fig, target, measured, verdict in rows:
        print(f"{fig:<{w[0]}}  {target:<{w[1]}}  {verdict:<8}  {measured}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
