"""Shared machinery of the turntable figures (Figs. 11–12): run, measure, check, plot.

Each figure runs the proposed and Corke's schemes on the Section 6 experiment and
measures, per axis, the RMS tracking error and the fraction of samples whose command
sits at the ±1.5 m/s saturation, both over the last turntable revolution. Plots follow
the paper: per axis (rows) position and velocity (columns); target thin solid,
proposed thick solid, Corke thick dashed.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from vs_drake.figures.paper_panels import LINE_STYLES, TARGET_STYLE  # noqa: E402
from vs_drake.scenario import load_scenario  # noqa: E402
from vs_drake.simulate import SimulationResult, simulate  # noqa: E402

__all__ = [
    "TurntableMetrics",
    "turntable_metrics",
    "run_turntable_figure",
    "TRACKS",
    "QUICK_T_FINAL_S",
]

QUICK_T_FINAL_S = 3.0
# "Tracks": RMS error below 20 % of the marker circle's radius (0.177 m) and no
# saturated command over the last revolution. "Virtually unstable" (Fig. 12, Corke):
# the command saturated for over a quarter of the revolution and an RMS error above
# that 20 %. The thresholds come from the claims' wording, not from our results.
TRACKING_RMS_M = 0.2 * 0.177
SATURATED_FRACTION = 0.25


@dataclass(frozen=True)
class TurntableMetrics:
    rms_error: np.ndarray  # m, per axis, over the last revolution
    saturated_fraction: np.ndarray  # per axis, over the last revolution
    diverged: bool

    def tracks(self, axis: int) -> bool:
        return (
            not self.diverged
            and self.rms_error[axis] < TRACKING_RMS_M
            and self.saturated_fraction[axis] == 0.0
        )

    def virtually_unstable(self, axis: int) -> bool:
        return self.diverged or (
            self.rms_error[axis] > TRACKING_RMS_M
            and self.saturated_fraction[axis] > SATURATED_FRACTION
        )


TRACKS = "tracks", TurntableMetrics.tracks
VIRTUALLY_UNSTABLE = "virtually unstable", TurntableMetrics.virtually_unstable


def turntable_metrics(result: SimulationResult) -> TurntableMetrics:
    scenario = result.scenario
    revolution = 2 * math.pi / abs(scenario.cartesian.turntable_speed_radps)
    window = result.t >= result.t[-1] - revolution - 1e-9
    error = result.error[window]
    limit = scenario.saturation if scenario.saturation is not None else math.inf
    saturated = np.abs(result.u[window]) >= limit * (1 - 1e-9)
    return TurntableMetrics(
        rms_error=np.sqrt(np.mean(error**2, axis=0)),
        saturated_fraction=np.mean(saturated, axis=0),
        diverged=result.diverged,
    )


def run_turntable_figure(
    figure: str,
    scenario_name: str,
    claims: dict[str, tuple[str, Callable]],
    out_dir: Path,
    *,
    quick: bool = False,
    title: str = "",
) -> list[dict]:
    """Simulates each scheme, writes ``<figure>.png``, returns one summary row per axis."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows, results = [], {}
    for scheme, (claim, check) in claims.items():
        overrides = [f"scheme={scheme}"] + ([f"t_final={QUICK_T_FINAL_S}"] if quick else [])
        scenario = load_scenario(scenario_name, overrides)
        print(f"  {figure} {scheme:>9s} ...", end="", file=sys.stderr, flush=True)
        result = simulate(scenario)
        metrics = turntable_metrics(result)
        results[scheme] = result
        summary = []
        for axis, name in enumerate(scenario.axis_names):
            reproduced = check(metrics, axis)
            summary.append(
                f"{name}: rms {metrics.rms_error[axis]:.4f} m,"
                f" saturated {100 * metrics.saturated_fraction[axis]:.0f} %"
            )
            rows.append(
                {
                    "figure": figure,
                    "panel": name,
                    "scheme": scheme,
                    "scenario": scenario_name,
                    "rms_error_last_revolution": float(metrics.rms_error[axis]),
                    "saturated_fraction": float(metrics.saturated_fraction[axis]),
                    "diverged_at": result.diverged_at if result.diverged else "",
                    "claim": claim,
                    "reproduced": "yes" if reproduced else "no",
                }
            )
        print(" " + "; ".join(summary) + f" ({result.wall_time_s:.1f} s wall)", file=sys.stderr)
    _plot(results, out_dir / f"{figure}.png", title=title or figure)
    return rows


def _plot(results: dict[str, SimulationResult], path: Path, *, title: str) -> None:
    first = next(iter(results.values()))
    axes_names = first.scenario.axis_names
    fig, axes = plt.subplots(len(axes_names), 2, figsize=(11, 3.2 * len(axes_names)), sharex=True)
    target_velocity = np.gradient(first.x_t, first.t, axis=0)
    for row, name in enumerate(axes_names):
        position, velocity = axes[row][0], axes[row][1]
        position.plot(first.t, first.x_t[:, row], **TARGET_STYLE)
        velocity.plot(first.t, target_velocity[:, row], **TARGET_STYLE)
        for scheme, result in results.items():
            position.plot(result.t, result.x_r[:, row], **LINE_STYLES[scheme])
            joint_velocity = result.extras["joint_state"][:, 3 + row]  # [q; v] of X, Y, Z
            velocity.plot(result.t, joint_velocity, **LINE_STYLES[scheme])
        limit = first.scenario.saturation
        if limit is not None:
            for sign in (-1, 1):
                velocity.axhline(sign * limit, color="grey", linewidth=0.6, linestyle=":")
        position.set_ylabel(f"{name.upper()} position (m)")
        velocity.set_ylabel(f"{name.upper()} velocity (m/s)")
        for axis in (position, velocity):
            axis.grid(True, linewidth=0.3)
    axes[-1][0].set_xlabel("t (s)")
    axes[-1][1].set_xlabel("t (s)")
    axes[0][0].legend(fontsize=7, loc="upper right")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    temporary = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(temporary, dpi=110)
    plt.close(fig)
    temporary.replace(path)
