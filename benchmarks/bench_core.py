"""Speed of the core loop (issue: core diagrams).

Prints the wall time and real-time factor of Fig. 6c (30 s, n = 10, Eq. 35) simulated
in-process (best and median of several runs, after one warm-up), and the wall time
of ``vs-drake reproduce all`` as a user runs it (a fresh process, imports included).

    python benchmarks/bench_core.py [--repeats 7] [--skip-reproduce]
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
import time

from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--skip-reproduce", action="store_true")
    args = parser.parse_args()

    for scheme in ("proposed", "corke"):
        scenario = load_scenario("fig6c", [f"scheme={scheme}"])
        simulate(scenario)  # warm-up
        walls = [simulate(scenario).wall_time_s for _ in range(args.repeats)]
        best, median = min(walls), statistics.median(walls)
        print(
            f"fig6c {scheme:9s} 30 s simulated, n = 10: wall best {best * 1e3:6.1f} ms,"
            f" median {median * 1e3:6.1f} ms; real-time factor {30 / median:6.0f}"
            f" (target: <= 200 ms, >= 150)"
        )

    if not args.skip_reproduce:
        with tempfile.TemporaryDirectory() as out:
            start = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "vs_drake.cli", "reproduce", "all", "--out", out],
                check=True,
                capture_output=True,
            )
            wall = time.perf_counter() - start
        print(f"vs-drake reproduce all: {wall:.1f} s wall (target: <= 30 s)")


if __name__ == "__main__":
    main()
