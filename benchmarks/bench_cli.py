"""Start-up time of ``railride --help`` and of every ``railride COMMAND --help``.

Usage::

    .venv/bin/python benchmarks/bench_cli.py [--repeats 7] [--src DIR]

Each command is run as a fresh process (``python -c 'from railride.cli
import main; main()' ...``, what the console script does) ``--repeats``
times; the median wall time is printed beside the median of ``python -c
pass`` (bare interpreter start) timed in the same run, as an absolute time
and as a ratio to it. Target: under 0.3 s for every ``--help``, with none of
python-control, scipy, matplotlib, cvxpy loaded (``tests/cli/test_cli_help.py``
checks the modules; no timing is asserted in the tests). ``--src`` times
another source tree (e.g. an older checkout's ``src``) for a before/after.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import compiled  # noqa: E402

TARGET_S = 0.3
ENTRY = "import sys; from railride.cli import main; sys.argv[0] = 'railride'; sys.exit(main())"


def _time(argv, env, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def commands(env) -> list[str]:
    code = ("from railride.cli import build_parser; "
            "print(' '.join(sorted(build_parser()._subparsers._group_actions[0].choices)))")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return out.stdout.split()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7, help="runs per command (median; default 7)")
    ap.add_argument("--src", default=str(Path(__file__).resolve().parents[1] / "src"),
                    help="source tree to time (default this checkout's src)")
    args = ap.parse_args(argv)
    env = dict(os.environ, PYTHONPATH=str(compiled(Path(args.src).resolve())))     # read as installed: bytecode
    base = _time([sys.executable, "-c", "pass"], env, args.repeats)
    print(f"python -c pass: {base:.3f} s (median of {args.repeats}); source {args.src}")
    print(f"{'command':<28}{'seconds':>9}{'ratio':>8}  target < {TARGET_S:g} s")
    worst = 0.0
    for cmd in [None] + commands(env):
        argv_ = [sys.executable, "-c", ENTRY] + ([cmd] if cmd else []) + ["--help"]
        t = _time(argv_, env, args.repeats)
        worst = max(worst, t)
        label = f"railride {cmd + ' ' if cmd else ''}--help"
        print(f"{label:<28}{t:9.3f}{t / base:8.1f}  {'met' if t < TARGET_S else 'NOT met'}")
    print(f"slowest: {worst:.3f} s ({worst / base:.1f} x python -c pass): "
          f"target {'met' if worst < TARGET_S else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
