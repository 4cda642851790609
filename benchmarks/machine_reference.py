"""A fixed workload that says how fast the machine is right now.

These VMs share their hosts: the same run takes 0.33 s at one moment and 0.46 s an
hour later, for every program alike. The benchmarks print the time of this workload
(pure Python arithmetic and a small numpy product, no Drake) next to their own, so
that a slow figure can be told apart from a slow moment.
"""

import statistics
import time

import numpy as np


def _workload() -> float:
    total = 0.0
    for i in range(200_000):
        total += (i % 7) * 0.5
    matrix = np.arange(40_000, dtype=float).reshape(200, 200) / 40_000
    return total + float((matrix @ matrix).sum())


def reference_ms(repeats: int = 5) -> float:
    """Median wall time of the fixed workload, in ms."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        _workload()
        times.append(time.perf_counter() - start)
    return 1e3 * statistics.median(times)
