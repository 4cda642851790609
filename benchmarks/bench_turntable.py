"""Speed of the Section 6 turntable experiment (issue: Cartesian robot).

10 s of the turntable experiment — two tracking axes, Z held, PI at 1 kHz, continuous
plant — simulated in-process with simulate(); prints wall time and real-time factor
(best and median of several runs after a warm-up) per scheme. Target: real-time
factor >= 25.

    python benchmarks/bench_turntable.py [--repeats 7] [--scenario fig11]
"""

import argparse
import statistics
import time

from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--scenario", default="fig11")
    args = parser.parse_args()
    for scheme in ("proposed", "corke"):
        scenario = load_scenario(args.scenario, [f"scheme={scheme}", "t_final=10"])
        simulate(scenario)  # warm-up
        walls, cpus = [], []
        for _ in range(args.repeats):
            cpu = time.process_time()
            walls.append(simulate(scenario).wall_time_s)
            cpus.append(time.process_time() - cpu)
        median = statistics.median(walls)
        print(
            f"{args.scenario} {scheme:9s} 10 s simulated: wall best {min(walls):.3f} s,"
            f" median {median:.3f} s -> real-time factor {10 / median:.1f}"
            f" (best {10 / min(walls):.1f}); process CPU median {statistics.median(cpus):.3f} s"
            " (target: real-time factor >= 25)"
        )


if __name__ == "__main__":
    main()
