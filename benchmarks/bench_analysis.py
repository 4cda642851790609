"""Speed of the analysis (issue: analysis): K_max tables and single calls.

Prints the wall time of ``k_max_table`` for a 16 × 200 table (d = 0…15, n = 1…200,
Eq. 35) per scheme, from a cold start (the resampled robots not cached yet) and warm,
and of one scalar ``k_max`` call. Best and median of several runs.

    python benchmarks/bench_analysis.py [--repeats 7]

(from a source checkout without installing it: PYTHONPATH=. python benchmarks/…)
"""

import argparse
import statistics
import time

import numpy as np

from vs_drake.analysis import k_max, k_max_table
from vs_drake.analysis.loops import _robot_polynomials

D = np.arange(16)[:, None]
N = np.arange(1, 201)


def _timed(call, repeats, *, cold):
    walls = []
    for _ in range(repeats):
        if cold:
            _robot_polynomials.cache_clear()
        start = time.perf_counter()
        call()
        walls.append(time.perf_counter() - start)
    return min(walls), statistics.median(walls)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    points = D.size * N.size
    for scheme in ("proposed", "corke", "pd"):
        kwargs = dict(Th=0.04, d=D, n=N, robot="transfer_function", Kd=0.3 if scheme == "pd" else 0)
        table = k_max_table(scheme, **kwargs)  # warm-up (imports, caches)
        assert table.shape == (16, 200) and np.all(table > 0)
        for cold in (True, False):
            best, median = _timed(
                lambda s=scheme, k=kwargs: k_max_table(s, **k), args.repeats, cold=cold
            )
            print(
                f"k_max_table {scheme:8s} {points} (d, n) points, {'cold' if cold else 'warm'}:"
                f" best {best * 1e3:6.1f} ms, median {median * 1e3:6.1f} ms"
                f" ({points / median:,.0f} points/s; target: well under 1 s)"
            )
    best, median = _timed(
        lambda: k_max("corke", Th=0.04, d=2, n=10, robot="transfer_function"), 50, cold=True
    )
    print(
        f"k_max scalar, corke Eq. (35) n = 10, cold: best {best * 1e6:.0f} µs,"
        f" median {median * 1e6:.0f} µs"
    )


if __name__ == "__main__":
    main()
