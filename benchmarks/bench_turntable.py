"""Speed of the Section 6 turntable experiment (issue: Cartesian robot).

10 s of the turntable experiment — two tracking axes, Z held, PI at 1 kHz, continuous
plant — simulated in-process with simulate(); prints wall time and real-time factor
(best and median of several runs after a warm-up) per scheme. Target: real-time
factor >= 25.

Wall times on a shared VM swing by ±30 % between identical runs; ``--instructions``
also counts the instructions one simulated second costs (valgrind's callgrind, the
difference of a 1.04 s and a 0.04 s run, so that building the diagram cancels out):
a figure that does not move with the machine's load. It takes about two minutes.

    python benchmarks/bench_turntable.py [--repeats 7] [--scenario fig11] [--instructions]
"""

import argparse
import shutil
import statistics
import subprocess
import sys
import time

from machine_reference import reference_ms

from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate

# Run by callgrind: simulate() inside sorted(), so that collection can be toggled on
# the C function builtin_sorted and covers the whole run, Python between steps included.
_COUNTED_RUN = """
import sys
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate
warm = load_scenario(sys.argv[1], ["scheme=" + sys.argv[2], "t_final=0.04"])
simulate(warm)  # imports, the first build: not counted
scenario = load_scenario(sys.argv[1], ["scheme=" + sys.argv[2], "t_final=" + sys.argv[3]])
sorted([0], key=lambda _: simulate(scenario))
"""


def counted_instructions(scenario_name: str, scheme: str, t_final: float) -> int:
    result = subprocess.run(
        [
            "valgrind",
            "--tool=callgrind",
            "--callgrind-out-file=/dev/null",
            "--collect-atstart=no",
            "--toggle-collect=builtin_sorted",
            sys.executable,
            "-c",
            _COUNTED_RUN,
            scenario_name,
            scheme,
            str(t_final),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    for line in result.stderr.splitlines():
        if "Collected :" in line:
            return int(line.split(":")[1])
    raise RuntimeError(f"callgrind printed no count:\n{result.stderr[-2000:]}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--scenario", default="fig11")
    parser.add_argument(
        "--instructions", action="store_true", help="also count instructions (needs valgrind)"
    )
    args = parser.parse_args()
    if args.instructions and shutil.which("valgrind") is None:
        parser.error("--instructions needs valgrind (apt-get install valgrind)")
    print(f"machine reference (benchmarks/machine_reference.py): {reference_ms():.1f} ms")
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
        print(f"machine reference after: {reference_ms():.1f} ms")
        if args.instructions:
            per_second = counted_instructions(args.scenario, scheme, 1.04) - counted_instructions(
                args.scenario, scheme, 0.04
            )
            millions = per_second / 1e6
            print(f"{args.scenario} {scheme:9s} {millions:.0f} M instructions per simulated second")


if __name__ == "__main__":
    main()
