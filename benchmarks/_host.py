"""How fast each CPU of the host runs while a benchmark runs: a probe loop timed on each, a few times a second.

The 2-vCPU virtual machines of ``benchmarks/README.md`` share their host, and
each of their CPUs has episodes in which it runs the same code in half the
time, for a fraction of a second to tens of seconds, independently of the
other (``docs/scaling.md``, *When parallel pays*). A comparison of a serial
run (one CPU) with a parallel one (both) means something only where both CPUs
ran at one speed through both runs. :class:`HostMonitor` finds out: a thread
of the benchmark's process (idle otherwise, waiting for its child) pins
itself to each CPU in turn and times a fixed loop of ~0.4-0.9 ms there (the
faster of two), every :data:`PERIOD_S`. That takes ~0.5 % of each CPU from
the runs, the parallel run's two CPUs as much as the serial run's one, so it
can only lower a speed-up. The runs themselves are started by the main
thread, whose CPUs are never changed (on Linux the affinity is per thread,
and a child inherits the thread that forks it).
"""

from __future__ import annotations

import os
import threading
import time

#: Seconds between two samples (each: the loop on every CPU)
PERIOD_S = 0.25


def _loop_s() -> float:
    """Seconds of a fixed pure-Python loop, the faster of two."""
    best = float("inf")
    for _ in range(2):
        t = time.perf_counter()
        sum(range(40_000))
        best = min(best, time.perf_counter() - t)
    return best


class HostMonitor:
    """Samples of the probe loop on each CPU while the ``with`` block runs.

    ``samples`` is a list of tuples, one per sample, of the loop's seconds on
    each CPU this process may use (up to 8; with more, or without
    ``os.sched_setaffinity``, one figure wherever the loop ran). ``spread`` is
    the slowest over the fastest of all of them: near 1 when the host ran at
    one speed throughout, about 2 when a CPU had an episode.
    """

    def __init__(self, period_s: float = PERIOD_S):
        self.period_s = period_s
        self.samples: list = []
        self._stop = threading.Event()
        self._thread = None

    def _sample(self, cpus) -> tuple:
        if not cpus:
            return (_loop_s(),)
        times = []
        for cpu in cpus:
            os.sched_setaffinity(0, {cpu})              # this thread only
            times.append(_loop_s())
        return tuple(times)

    def _run(self):
        cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_setaffinity") else []
        cpus = cpus if 1 < len(cpus) <= 8 else []
        while True:
            self.samples.append(self._sample(cpus))
            if self._stop.wait(self.period_s):
                self.samples.append(self._sample(cpus))     # one after the block too
                return

    def __enter__(self) -> HostMonitor:
        self._thread = threading.Thread(target=self._run, name="host-monitor", daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()

    @property
    def spread(self) -> float:
        values = [t for row in self.samples for t in row]
        return max(values) / min(values)
