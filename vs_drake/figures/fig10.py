"""Fig. 10: the low-level velocity loops — a 0.7 m/s step on X and on Y.

Section 6.2: "the joint velocity reference is 0.7 m/s … the settling time (99 %
criteria) is approximately 0.33 s for the X-axis … and 0.25 s for the Y-axis". The
PI gains (vs_drake/scenario.py, CartesianOptions) were tuned for these times on our
gantry model (tools/tune_velocity_loops.py); this figure measures them on the full
Drake diagram: continuous plant, quantised encoder, M(z), low-pass, saturation.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from vs_drake.cartesian_experiment import simulate_velocity_step  # noqa: E402
from vs_drake.scenario import load_scenario  # noqa: E402

STEP_MPS = 0.7
PAPER_SETTLING_S = {"x": 0.33, "y": 0.25}
TOLERANCE = 0.10  # a measured settling time within ±10 % of the paper's reproduces it


def run(out_dir: Path, quick: bool = False) -> list[dict]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    scenario = load_scenario("fig11")
    duration = 0.6 if quick else 1.0
    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    rows = []
    for column, (name, paper) in enumerate(PAPER_SETTLING_S.items()):
        step = simulate_velocity_step(
            scenario, axis=column, speed_mps=STEP_MPS, duration_s=duration
        )
        settling = step.settling_time()
        reproduced = abs(settling - paper) <= TOLERANCE * paper
        print(
            f"  fig10 {name}: 99 % settling time {settling:.3f} s (paper {paper} s)",
            file=sys.stderr,
        )
        rows.append(
            {
                "figure": "fig10",
                "panel": name,
                "scheme": "velocity_loop",
                "scenario": "fig11",
                "settling_time_s": settling,
                "claim": f"0.7 m/s step settles (99 %) in about {paper} s",
                "reproduced": "yes" if reproduced else "no",
            }
        )
        top, bottom = axes[0][column], axes[1][column]
        top.plot(
            step.t,
            step.estimated_velocity,
            color="tab:grey",
            linewidth=0.7,
            label="measured (encoder, M(z), low-pass)",
        )
        top.plot(step.t, step.velocity, color="tab:blue", linewidth=1.8, label="true velocity")
        top.axhline(STEP_MPS, color="black", linewidth=0.8, label="reference 0.7 m/s")
        for bound in (0.99, 1.01):
            top.axhline(bound * STEP_MPS, color="black", linewidth=0.4, linestyle=":")
        top.axvline(
            settling,
            color="tab:red",
            linewidth=0.8,
            linestyle="--",
            label=f"99 % settling {settling:.3f} s",
        )
        bottom.plot(step.t, step.force, color="tab:green", linewidth=1.0)
        top.set_title(f"({'ab'[column]}) {name.upper()} axis (paper: {paper} s)", fontsize=9)
        top.set_ylabel("velocity (m/s)")
        bottom.set_ylabel("actuator force (N)")
        bottom.set_xlabel("t (s)")
        for axis in (top, bottom):
            axis.grid(True, linewidth=0.3)
        top.legend(fontsize=7, loc="lower right")
    fig.suptitle("Fig. 10 — low-level velocity control, 0.7 m/s step", fontsize=10)
    fig.tight_layout()
    path = out_dir / "fig10.png"
    temporary = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(temporary, dpi=110)
    plt.close(fig)
    temporary.replace(path)
    return rows
