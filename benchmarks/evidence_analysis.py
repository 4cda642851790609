"""Evidence that vs_drake.analysis describes the simulated Drake diagrams (issue: analysis).

Prints, with the exact numbers:

1. the paper's limits: K·T_h = 2 (proposed, Eq. 32) and 0.618 (Corke, Fig. 5c) at d = 2;
2. analytic K_max against a bisection on the simulated Drake diagram (its free
   response decays / grows; started from K = 0.7/T_h, independent of the analysis) for
   the (scheme, robot, d, n) points below, required within 0.5 %;
3. the analytic steady-state error amplitude on the sinusoids of Figs. 5a, 5b and 6d
   against the simulated one (least-squares fit over the last 8 s), within 1 %;
4. the analytic poles against the eigenvalues of the diagram's one-period map
   (finite differences over its full state), within 1e-7.

Exit status 1 if any check fails. Takes about a minute (bisections of ~15 runs each).

    python benchmarks/evidence_analysis.py [--samples 2000]

(from a source checkout without installing it: PYTHONPATH=. python benchmarks/…)
"""

import argparse
import math
import sys
import time

import numpy as np
from scipy.optimize import linear_sum_assignment

from vs_drake.analysis import k_max, loop_spec_from_scenario, sinusoid_error_amplitude_of
from vs_drake.period_map import one_period_map
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate
from vs_drake.simulated_stability import simulated_gain_limit

TH = 0.04
LIMIT_POINTS = [
    # scheme, robot, d, n, Kd, kv
    ("corke", "integrator", 0, 1, 0.0, 1.0),
    ("corke", "integrator", 2, 1, 0.0, 1.0),
    ("corke", "integrator", 5, 1, 0.0, 1.0),
    ("corke", "integrator", 10, 1, 0.0, 1.0),
    ("proposed", "integrator", 2, 1, 0.0, 1.0),
    ("proposed", "transfer_function", 2, 1, 0.0, 1.0),
    ("proposed", "transfer_function", 2, 2, 0.0, 1.0),
    ("proposed", "transfer_function", 2, 9, 0.0, 1.0),
    ("proposed", "transfer_function", 2, 10, 0.0, 1.0),
    ("corke", "transfer_function", 2, 2, 0.0, 1.0),
    ("corke", "transfer_function", 4, 10, 0.0, 0.8),
    ("corke_predictive", "transfer_function", 3, 5, 0.0, 1.0),
    ("pd", "transfer_function", 1, 3, 0.3, 1.0),
]
POLE_CASES = [
    (scheme, robot, d, n)
    for scheme in ("proposed", "corke", "corke_predictive", "pd")
    for robot, n in (
        ("integrator", 1),
        ("transfer_function", 1),
        ("transfer_function", 2),
        ("transfer_function", 10),
    )
    for d in (0, 2, 5)
]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=2000, help="periods per simulated run")
    args = parser.parse_args()
    failures = 0

    print("1. the paper's limits, discrete kinematic framework, d = 2")
    for scheme, paper, tolerance in (("proposed", 2.0, 1e-9), ("corke", 0.618, 5e-4)):
        value = k_max(scheme, Th=TH, d=2) * TH
        ok = abs(value - paper) <= tolerance
        failures += not ok
        print(f"   {scheme:9s} K_max·T_h = {value:.9f}  paper {paper}  {'PASS' if ok else 'FAIL'}")

    print(f"2. analytic K_max vs bisection on the simulated diagram ({args.samples} periods/run)")
    print(
        "   scheme           robot               d   n   analytic K·T_h  simulated bracket"
        "        difference  runs  wall"
    )
    worst = 0.0
    for scheme, robot, d, n, Kd, kv in LIMIT_POINTS:
        overrides = [
            f"scheme={scheme}",
            f"robot={robot}",
            f"d={d}",
            f"n={n}",
            f"Kd={Kd}",
            f"kv={kv}",
        ]
        scenario = load_scenario(None, overrides)
        analytic = k_max(scheme, Th=TH, d=d, n=n, robot=robot, Kd=Kd, kv=kv)
        start = time.perf_counter()
        limit = simulated_gain_limit(scenario, k_guess=0.7 / TH, rel_tol=1e-3, samples=args.samples)
        wall = time.perf_counter() - start
        difference = limit.estimate / analytic - 1
        inside = limit.low <= analytic <= limit.high
        ok = abs(difference) <= 0.005
        failures += not ok
        worst = max(worst, abs(difference))
        print(
            f"   {scheme:16s} {robot:18s} {d:2d} {n:3d}   {analytic * TH:.6f}"
            f"       [{limit.low * TH:.6f}, {limit.high * TH:.6f}]  {difference * 100:+7.3f} %"
            f"  {limit.runs:4d}  {wall:4.1f} s  {'PASS' if ok else 'FAIL'}"
            f"{'' if inside else ' (analytic outside the bracket)'}"
        )
    print(
        f"   worst |difference| {worst * 100:.3f} % over {len(LIMIT_POINTS)} points"
        " (required <= 0.5 %)"
    )

    print("3. steady-state error amplitude on x_t = 2 cos/sin(πt/2): analytic vs simulated")
    worst = 0.0
    for name in ("fig5a", "fig5b", "fig6d"):
        for scheme in ("proposed", "corke", "corke_predictive", "pd"):
            scenario = load_scenario(name, [f"scheme={scheme}"])
            analytic = sinusoid_error_amplitude_of(
                loop_spec_from_scenario(scenario),
                scenario.K[0],
                omega_rad_s=math.pi / 2,
                target_amplitude_m=2.0,
            )
            simulated = simulate(scenario).error_amplitude(math.pi / 2, last_s=8.0)
            difference = simulated / analytic - 1
            ok = abs(difference) <= 0.01
            failures += not ok
            worst = max(worst, abs(difference))
            print(
                f"   {name} {scheme:16s} analytic {analytic:.6f} m  simulated {simulated:.6f} m"
                f"  {difference * 100:+.4f} %  {'PASS' if ok else 'FAIL'}"
            )
    print(f"   worst |difference| {worst * 100:.4f} % (required <= 1 %)")

    print("4. poles vs eigenvalues of the diagram's one-period map at T_h")
    worst = 0.0
    for scheme, robot, d, n in POLE_CASES:
        K = 0.6 * k_max(scheme, Th=TH, d=d, n=n, robot=robot, Kd=0.2)
        scenario = load_scenario(
            None, [f"scheme={scheme}", f"robot={robot}", f"d={d}", f"n={n}", f"K={K}", "Kd=0.2"]
        )
        eigenvalues = one_period_map(scenario).eigenvalues()
        poles = loop_spec_from_scenario(scenario).poles(K)
        distance = np.abs(poles[:, None] - eigenvalues[None, :])
        rows, columns = linear_sum_assignment(distance)
        error = float(np.max(distance[rows, columns]))
        worst = max(worst, error)
        failures += error > 1e-7
    print(
        f"   {len(POLE_CASES)} loops (4 schemes × Int(z), Eq. 35 at n = 1, 2, 10 × d = 0, 2, 5,"
        f" K = 0.6·K_max): worst |pole − eigenvalue| = {worst:.2e} (required <= 1e-7)"
    )
    print("all checks passed" if not failures else f"{failures} checks FAILED")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
