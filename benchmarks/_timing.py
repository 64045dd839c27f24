"""Shared helpers of the benchmarks: a CLI run in a fresh process, timed (wall and CPU).

``run_cli(argv, env)`` runs ``railride ARGV`` as the console script does, in a
fresh interpreter, and returns its wall time with the CPU time of the
process itself and of its children (a process pool's workers are its
children) as the process measured them (``resource.getrusage``). On a
machine shared with other jobs the wall times stretch; the CPU times show
what a run costs and, for a parallel run, how the work was split.

The tree's modules are compiled to bytecode (``__pycache__``, as
``compileall`` writes it) before its first run, so that every run reads
them as an installed railride's runs do: pip compiles a package's modules
when it installs it, and an editable install's first run writes them,
unless ``PYTHONDONTWRITEBYTECODE`` is set (then each run compiles
railride's ~100 modules again, ~0.09 s of every run's start on the machine
of ``benchmarks/README.md``).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

#: A ``railride`` process as the console script runs it (``main()``: argv from sys.argv, the script's exit path)
_ENTRY = ("import resource, sys; from railride.cli import main; sys.argv[0] = 'railride'; rc = main(); "
          "s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN); "
          "sys.stderr.write(f'\\nCPU {s.ru_utime + s.ru_stime} {c.ru_utime + c.ru_stime}\\n'); sys.exit(rc)")


@dataclass
class Run:
    wall_s: float
    self_cpu_s: float
    children_cpu_s: float
    returncode: int
    stdout: bytes

    @property
    def cpu_s(self) -> float:
        return self.self_cpu_s + self.children_cpu_s


_COMPILED: set = set()


def compiled(src: Path) -> Path:
    """``src`` with its modules compiled to bytecode (once per tree and run), as an installed package has them."""
    if src not in _COMPILED:
        import compileall

        compileall.compile_dir(str(src), quiet=1)
        _COMPILED.add(src)
    return src


def env_for(src: str | Path | None = None) -> dict:
    """The environment of a run of the tree ``src`` (default this checkout's ``src``), its bytecode compiled."""
    src = compiled(Path(src or ROOT / "src").resolve())
    return dict(os.environ, PYTHONPATH=str(src) + os.pathsep + os.environ.get("PYTHONPATH", ""), MPLBACKEND="Agg")


def run_cli(argv, env, cwd=None, keep_stdout=False) -> Run:
    """``railride ARGV`` in a fresh process: wall and CPU times. [s]"""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", _ENTRY, *argv], env=env, cwd=cwd,
                          stdout=subprocess.PIPE if keep_stdout else subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.perf_counter() - t0
    line = [ln for ln in proc.stderr.decode(errors="replace").splitlines() if ln.startswith("CPU ")]
    own, children = (float(x) for x in line[-1].split()[1:]) if line else (float("nan"), float("nan"))
    if proc.returncode != 0:
        tail = proc.stderr.decode(errors="replace").strip().splitlines()[-3:]
        raise RuntimeError(f"railride {' '.join(argv)}: exit {proc.returncode}: {tail}")
    return Run(wall, own, children, proc.returncode, proc.stdout if keep_stdout else b"")


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])
