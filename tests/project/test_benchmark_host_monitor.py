"""``benchmarks/_host.py``: the host monitor pins only its own thread, never the runs it watches.

``bench_parallel.py`` compares a serial run with a ``--workers 2`` run while a
thread of the benchmark samples each CPU's speed by pinning itself to one CPU
after the other. If the pinning reached the process (or the thread that starts
the runs), a run started during the sampling would inherit one CPU and the
parallel run would be measured on a single core. No time is asserted here.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from _host import HostMonitor  # noqa: E402

pytestmark = pytest.mark.skipif(not hasattr(os, "sched_getaffinity"), reason="no CPU affinity on this platform")


def test_runs_started_while_sampling_keep_every_cpu():
    before = os.sched_getaffinity(0)
    with HostMonitor(period_s=0.001) as host:
        seen = []
        for _ in range(20):                 # started while the monitor thread is pinned somewhere
            out = subprocess.run([sys.executable, "-c", "import os; print(sorted(os.sched_getaffinity(0)))"],
                                 capture_output=True, text=True, check=True).stdout
            seen.append(out.strip())
    assert os.sched_getaffinity(0) == before
    assert set(seen) == {str(sorted(before))}
    width = len(before) if 1 < len(before) <= 8 else 1
    assert len(host.samples) >= 2 and all(len(row) == width for row in host.samples)
    assert all(t > 0 for row in host.samples for t in row) and host.spread >= 1.0
