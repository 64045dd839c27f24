"""The reference workload every benchmark is timed against, in the same run.

The idiomatic per-design python-control loop of ``bench_sweep.py``: one
:class:`control.StateSpace` per design (z_w1 -> theta_c_ddot of the Table 2
vehicle with random stage weights), evaluated with
``control.frequency_response`` at 1 Hz. On the 2-core machine the targets
are stated for it takes about :data:`REFERENCE_US` per design; a workload's
time divided by the reference's time per design is a machine-independent
size ("reference designs"), and that ratio times :data:`REFERENCE_US` is
the workload's time on the target machine.
"""

from __future__ import annotations

import time

#: Reference time per design on the machine the absolute targets are stated for. [us]
REFERENCE_US = 310.0


def reference_us_per_design(n: int = 200, seed: int = 0, repeats: int = 3, clock=time.perf_counter) -> float:
    """Median time per design of the python-control loop over ``repeats`` runs of ``n`` designs. [us]

    ``clock``: ``time.perf_counter`` (wall, default) or ``time.process_time``
    (CPU time of this process: on a machine shared with other jobs it counts
    only the time this process ran, so a ratio of two CPU times taken in the
    same run is steadier than one of wall times; on an idle machine the two
    agree for this single-threaded loop).
    """
    import control
    import numpy as np

    from railride.vehicle.model import HalfVehicle
    from railride.vehicle.parameters import VehicleParameters

    p = VehicleParameters()
    rng = np.random.default_rng(seed)
    w = rng.uniform(0.0, 3.0, size=(n, 2))
    times = []
    for _ in range(repeats):
        t0 = clock()
        for wp, ws in w:
            sys = HalfVehicle(p.scaled(primary=wp, secondary=ws)).statespace(inputs=["z_w1"],
                                                                             outputs=["theta_c_ddot"])
            abs(control.frequency_response(sys, [2 * np.pi * 1.0]).complex).ravel()
        times.append((clock() - t0) / n * 1e6)
    return float(sorted(times)[len(times) // 2])


def on_target_machine(seconds: float, reference_us: float) -> float:
    """``seconds`` measured here, scaled to the machine where the reference takes REFERENCE_US. [s]"""
    return seconds / reference_us * REFERENCE_US
