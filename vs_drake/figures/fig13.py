"""Fig. 13: a long vision delay, d = 14 (0.56 s), with the proposed scheme on the turntable.

Section 6.2: with K_x = 3, K_y = 4, d = 14 and the fuzzy predictor the real robot went
unstable, which the paper puts down to "the inaccuracy of the predictor and the
unmodeled dynamics", adding that with a perfect predictor in the kinematic framework
the proposed scheme "should never be unstable, regardless of the value of the vision
system delay d".

Our model separates the two. When x_t(k−d) = Δx(k−d) + x_r(k−d) is rebuilt exactly
(a calibrated camera, the robot position time-stamped with the image), the predictor
sees the target alone and sits outside the feedback loop: a poor prediction is a
large error, never an instability. A calibration error k_v ≠ 1 makes the rebuilt
target depend on the robot's own motion and closes a loop through the predictor,
which a long delay can destabilise. The figure shows the fuzzy predictor at d = 14
with k_v = 1 and k_v = 0.9, beside the perfect predictor in the discrete kinematic
framework; the table finds, for each predictor and both calibrations, the first d at
which the loop becomes "virtually unstable" (Fig. 12's criterion).
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from vs_drake.figures.paper_panels import LINE_STYLES, TARGET_STYLE, save_figure  # noqa: E402
from vs_drake.figures.turntable_panels import turntable_metrics  # noqa: E402
from vs_drake.figures.turntable_runs import run_turntable_runs  # noqa: E402
from vs_drake.predictors import PREDICTORS  # noqa: E402
from vs_drake.scenario import load_scenario  # noqa: E402
from vs_drake.simulate import simulate  # noqa: E402
from vs_drake.simulated_stability import assess_stability  # noqa: E402

DELAY = 14  # frames: 0.56 s at 25 fps
CALIBRATIONS = (1.0, 0.9)  # k_v: exact, and a 10 % scale error
MAX_DELAY = 24  # the scan's upper end (0.96 s)
COARSE_DELAYS = (1, 2, 4, 6, 8, 10, 12, 14, 17, 20, 24)
CIRCLE = "0.177*cos(2*pi/2.5*t)"  # the marker's X on the turntable (Section 6.2)


def first_unstable_delays(quick: bool) -> dict[tuple[str, float], int | None]:
    """For each (predictor, k_v): the smallest d in [1, MAX_DELAY] that is virtually
    unstable, or None. A coarse scan first (instability need not grow with d, so no
    bisection over the whole range), then a bisection between the last stable and the
    first unstable d of the scan. All pairs advance together, one batch of runs a round.
    Quick mode scans two predictors."""
    t_final = 3.75 if quick else 5.0  # 1.5 or 2 revolutions; measured over the last
    predictors = ["perfect", "fuzzy"] if quick else list(PREDICTORS)
    pairs = [(p, kv) for p in predictors for kv in CALIBRATIONS]
    coarse = list(COARSE_DELAYS)

    def unstable(jobs, label):
        runs = run_turntable_runs(
            "fig11",
            [[f"predictor={p}", f"kv={kv}", f"d={d}", f"t_final={t_final}"] for (p, kv), d in jobs],
            label=label,
        )
        return {job: run.virtually_unstable for job, run in zip(jobs, runs, strict=True)}

    scan = unstable([(pair, d) for pair in pairs for d in coarse], "fig13 coarse delay scan")
    low, high = {}, {}
    for pair in pairs:
        first = next((d for d in coarse if scan[(pair, d)]), None)
        high[pair] = first
        low[pair] = max((d for d in coarse if first is not None and d < first), default=0)
    while True:
        probes = [
            (pair, (low[pair] + high[pair]) // 2)
            for pair in pairs
            if high[pair] is not None and high[pair] - low[pair] > 1
        ]
        if not probes:
            return high
        for (pair, d), is_unstable in unstable(probes, "fig13 bisection").items():
            if is_unstable:
                high[pair] = d
            else:
                low[pair] = d


def run(out_dir: Path, quick: bool = False) -> list[dict]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    t_final = 5.0 if quick else 10.0
    results = {
        kv: simulate(
            load_scenario(
                "fig11", ["predictor=fuzzy", f"d={DELAY}", f"kv={kv}", f"t_final={t_final}"]
            )
        )
        for kv in CALIBRATIONS
    }
    kinematic = load_scenario(
        None,
        [
            "robot=integrator",
            "scheme=proposed",
            "K=3",
            f"d={DELAY}",
            f"target={CIRCLE}",
            "x_r0=0.177",
            f"t_final={t_final}",
        ],
    )
    kinematic_result = simulate(kinematic)
    kinematic_verdict = assess_stability(kinematic, kinematic_result).verdict
    # "Regardless of d": with a perfect predictor the delay leaves no trace at all.
    short_delay = simulate(kinematic.replace(d=2))
    delay_free = bool(np.max(np.abs(kinematic_result.x_r - short_delay.x_r)) < 1e-12)
    unstable_at = first_unstable_delays(quick)
    _write_table(out_dir / "fig13_delays.csv", unstable_at)
    _plot(results, kinematic_result, unstable_at, out_dir / "fig13.png")

    rows = []
    for kv, result in results.items():
        metrics = turntable_metrics(result)
        unstable = any(metrics.virtually_unstable(a) for a in range(2))
        print(
            f"  fig13 fuzzy, d = {DELAY}, k_v = {kv}: rms {metrics.rms_error.round(4)} m,"
            f" saturated {np.round(100 * metrics.saturated_fraction)} %,"
            f" {'virtually unstable' if unstable else 'stable'}",
            file=sys.stderr,
        )
        rows.append(
            {
                "figure": "fig13",
                "panel": f"k_v={kv}",
                "scheme": "proposed",
                "scenario": "fig11",
                "verdict": "unstable" if unstable else "stable",
                "rms_error_last_revolution": float(np.sqrt(np.mean(metrics.rms_error**2))),
                "saturated_fraction": float(max(metrics.saturated_fraction)),
                "claim": f"fuzzy predictor, d = {DELAY}: unstable on the real robot (Fig. 13)",
                "reproduced": "yes" if unstable else "no",
            }
        )
    stable_kinematic = kinematic_verdict == "stable" and delay_free
    rows.append(
        {
            "figure": "fig13",
            "panel": "kinematic",
            "scheme": "proposed",
            "scenario": "(perfect)",
            "verdict": kinematic_verdict,
            "max_abs_error_last_5s": kinematic_result.max_abs_error(5.0),
            "claim": f"perfect predictor, kinematic framework: never unstable whatever d"
            f" (d = {DELAY} tracks exactly as d = 2)",
            "reproduced": "yes" if stable_kinematic else "no",
        }
    )
    for (predictor, kv), delay in unstable_at.items():
        print(
            f"  fig13 {predictor:>16s}, k_v = {kv}: first virtually unstable at"
            f" d = {delay if delay is not None else f'none up to {MAX_DELAY}'}",
            file=sys.stderr,
        )
    return rows


def _write_table(path: Path, unstable_at) -> None:
    temporary = path.with_name(f".{path.name}.tmp")
    with temporary.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["predictor", "kv", "first_unstable_d", "first_unstable_delay_s"])
        for (predictor, kv), delay in unstable_at.items():
            writer.writerow(
                [
                    predictor,
                    kv,
                    "" if delay is None else delay,
                    "" if delay is None else round(0.04 * delay, 3),
                ]
            )
    temporary.replace(path)


def _plot(results, kinematic, unstable_at, path: Path) -> None:
    fig, axes = plt.subplots(2, 3, figsize=(15, 6.5))
    for column, (kv, result) in enumerate(results.items()):
        for row, name in enumerate("XY"):
            axis = axes[row][column]
            axis.plot(result.t, result.x_t[:, row], **TARGET_STYLE)
            axis.plot(result.t, result.x_r[:, row], **LINE_STYLES["proposed"])
            axis.set_title(
                f"turntable, fuzzy predictor, d = {DELAY}, k_v = {kv}: {name}", fontsize=9
            )
            axis.set_ylabel(f"{name} position (m)")
            axis.grid(True, linewidth=0.3)
    top, bottom = axes[0][2], axes[1][2]
    top.plot(kinematic.t, kinematic.x_t, **TARGET_STYLE)
    top.plot(kinematic.t, kinematic.x_r, **LINE_STYLES["proposed"])
    top.set_title(f"kinematic framework, perfect predictor, d = {DELAY}", fontsize=9)
    top.grid(True, linewidth=0.3)
    names = sorted({p for p, _ in unstable_at}, key=list(PREDICTORS).index)
    for offset, kv in enumerate(CALIBRATIONS):
        delays = [unstable_at[(p, kv)] for p in names]
        heights = [d if d is not None else 0 for d in delays]
        bars = bottom.barh(
            np.arange(len(names)) + 0.4 * offset, heights, height=0.38, label=f"k_v = {kv}"
        )
        for bar, delay in zip(bars, delays, strict=True):
            if delay is None:
                bottom.text(
                    0.3,
                    bar.get_y() + 0.19,
                    f"stable up to d = {MAX_DELAY}",
                    va="center",
                    fontsize=7,
                )
    bottom.set_yticks(np.arange(len(names)) + 0.2, names, fontsize=8)
    bottom.set_xlabel("first virtually unstable d (frames of 40 ms)")
    bottom.axvline(DELAY, color="grey", linewidth=0.8, linestyle=":")
    bottom.legend(fontsize=7)
    axes[1][0].set_xlabel("t (s)")
    axes[1][1].set_xlabel("t (s)")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(
        "Fig. 13 — a 0.56 s vision delay (d = 14), proposed scheme, K_x = 3, K_y = 4", fontsize=10
    )
    save_figure(fig, path)
