"""Speed of ``vs-drake sweep`` (issue: parameter sweeps and Monte-Carlo runs).

A sweep of the discrete kinematic framework (Fig. 5: robot = integrator, T_h = 0.04 s,
x_t = 2cos(πt/2), 20 s each): K = 0.5 … 5 (runs/10 values) × d = 0 … 4 × scheme =
proposed, corke — every point stable, so every run goes the full 20 s. Prints

- bare: the same work done in this process, one point after the other, with nothing
  of the sweep around it: ``simulate`` and ``assess_stability``'s twin run, the two
  simulations a row needs (the like-for-like baseline), mean over a random sample;
- runs/s of the whole ``vs-drake sweep`` command (in this process, after the imports:
  planning and validating every point, the pool, the CSV) on 1 and 2 workers, the
  scaling 2 : 1 (target >= 1.8x) and the per-run overhead of 1 worker over bare
  (target <= 20 %);
- with --dask, the same on a 2-worker Dask LocalCluster on loopback.

    python benchmarks/bench_sweep.py [--runs 1000] [--workers 1,2] [--bare-sample 100] [--dask]

Wall-clock figures depend on what else the machine runs (the load average is printed
before and after; scaling needs two idle cores). The overhead is also given in CPU
time — this process's plus its worker processes' (sampled with psutil) against the
bare runs' — which other processes on the machine disturb far less.
"""

import argparse
import csv
import json
import os
import random
import statistics
import tempfile
import threading
import time
from pathlib import Path

import psutil

from vs_drake.cli import main as vs_drake
from vs_drake.scenario import scenario_from_mapping
from vs_drake.simulate import simulate
from vs_drake.simulated_stability import assess_stability
from vs_drake.sweeps.grid import parse_grid
from vs_drake.sweeps.plan import plan_sweep
from vs_drake.sweeps.run_point import run_point


def sweep_arguments(runs: int) -> list[str]:
    if runs % 10 or runs < 20:
        raise SystemExit(f"--runs must be a multiple of 10 and >= 20, got {runs}")
    return [
        "fig5a",
        "--set",
        "t_final=20",
        "--grid",
        f"K=0.5:5:{runs // 10}",
        "--grid",
        "d=0,1,2,3,4",
        "--grid",
        "scheme=proposed,corke",
    ]


def plan_of(arguments: list[str]):
    grids = [parse_grid(arguments[i + 1]) for i, a in enumerate(arguments) if a == "--grid"]
    return plan_sweep("fig5a", ["t_final=20"], grids)


def bare_seconds_per_run(arguments: list[str], sample: int) -> tuple[float, float, float]:
    """Mean wall time, mean CPU time, and the worker's own run (``run_point``) over bare,
    of simulate + the twin run in this process, over a random sample of points.

    Each point is timed bare and as ``run_point`` back to back, so the ratio of the two
    holds when other jobs make both slower."""
    plan = plan_of(arguments)
    # A seeded random sample: a stride would pick one d and one scheme (grid order).
    points = random.Random(0).sample(plan.points, min(sample, len(plan.points)))
    simulate(scenario_from_mapping(json.loads(points[0].scenario_json)))  # warm-up
    walls, rows, cpu = [], [], 0.0
    for point in points:
        scenario = scenario_from_mapping(json.loads(point.scenario_json))
        start, start_cpu = time.perf_counter(), time.process_time()
        assess_stability(scenario, simulate(scenario))
        walls.append(time.perf_counter() - start)
        cpu += time.process_time() - start_cpu
        start = time.perf_counter()
        run_point(point.task_json)
        rows.append(time.perf_counter() - start)
    return statistics.fmean(walls), cpu / len(points), sum(rows) / sum(walls) - 1


class DescendantsCpu(threading.Thread):
    """CPU seconds used by this process's descendants (the workers and their server),
    each read every 0.5 s until it ends (a worker's last 0.5 s may be missed; reading
    more often costs this process CPU the sweep would be charged for)."""

    def __init__(self):
        super().__init__(daemon=True)
        self._seen: dict[int, float] = {}
        self._done = threading.Event()

    def run(self):
        me = psutil.Process()
        while not self._done.wait(0.5):
            for child in me.children(recursive=True):
                try:
                    times = child.cpu_times()
                except psutil.Error:
                    continue
                self._seen[child.pid] = times.user + times.system

    def total(self) -> float:
        self._done.set()
        self.join()
        return sum(self._seen.values())


def sweep_seconds(arguments: list[str], where: list[str]) -> tuple[float, float, float, float]:
    """Wall time of the whole command, CPU time of this process and of its workers, and the
    mean of the rows' wall_s."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "r.csv"
        workers_cpu = DescendantsCpu()
        workers_cpu.start()
        start, start_cpu = time.perf_counter(), time.process_time()
        status = vs_drake(["sweep", *arguments, *where, "--out", str(out)])
        wall = time.perf_counter() - start
        cpu_here, cpu_workers = time.process_time() - start_cpu, workers_cpu.total()
        with out.open(newline="") as stream:
            rows = list(csv.DictReader(stream))
    if status != 0 or any(row["verdict"] != "stable" for row in rows):
        raise SystemExit(f"vs-drake sweep exited with {status} or found an unstable point")
    return wall, cpu_here, cpu_workers, statistics.fmean(float(row["wall_s"]) for row in rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--workers", default="1,2", help="worker counts to time")
    parser.add_argument("--bare-sample", type=int, default=100, help="points timed bare")
    parser.add_argument("--dask", action="store_true", help="also on a 2-worker LocalCluster")
    args = parser.parse_args()
    arguments = sweep_arguments(args.runs)
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")

    bare, bare_cpu, row_over_bare = bare_seconds_per_run(arguments, args.bare_sample)
    print(
        f"bare, in this process: {bare * 1e3:.1f} ms per run (simulate + twin, 20 s each; mean"
        f" of {args.bare_sample} sampled points; CPU {bare_cpu * 1e3:.1f} ms) ="
        f" {1 / bare:.2f} runs/s; a worker's run_point (scenario checked, then the same)"
        f" {row_over_bare * 100:+.1f} % over bare, timed back to back"
    )
    start = time.process_time()
    plan_of(arguments)
    plan_cpu = (time.process_time() - start) / args.runs
    print(f"planning (every point checked as --set would): {plan_cpu * 1e3:.1f} ms CPU per run")
    rates = {}
    for workers in (int(w) for w in args.workers.split(",")):
        wall, cpu_here, cpu_workers, in_worker = sweep_seconds(
            arguments, ["--workers", str(workers)]
        )
        cpu = cpu_here + cpu_workers
        rates[workers] = args.runs / wall
        line = f"sweep, {workers} worker{'s' if workers > 1 else ' '}: {rates[workers]:6.2f} runs/s"
        line += f" ({args.runs} runs in {wall:.1f} s; a row takes {in_worker * 1e3:.1f} ms"
        line += " in its worker)"
        cpu_overhead = cpu / args.runs / bare_cpu - 1
        line += f"; CPU {cpu / args.runs * 1e3:.1f} ms/run ({cpu_here / args.runs * 1e3:.1f} here:"
        line += f" plan, pool, CSV), {cpu_overhead * 100:+.1f} % over bare"
        if workers == 1:
            overhead = wall / args.runs / bare - 1
            line += f"; wall per-run overhead over bare {overhead * 100:+.1f} % (target <= 20 %)"
        elif 1 in rates:
            line += f"; scaling {rates[workers] / rates[1]:.2f}x over 1 worker"
            line += " (target >= 1.8x)" if workers == 2 else ""
        print(line)
    if args.dask:
        from distributed import LocalCluster

        with LocalCluster(
            n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
        ) as cluster:
            wall, *_ = sweep_seconds(arguments, ["--scheduler", cluster.scheduler_address])
        print(f"sweep, Dask LocalCluster, 2 workers: {args.runs / wall:6.2f} runs/s ({wall:.1f} s)")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
