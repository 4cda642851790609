"""Fig. 12: the turntable experiment with K_x = 15, K_y = 20 — only the proposed tracks.

Section 6.2: with the kinematic loops as fast as the low-level ones, "the approach
proposed here has clearly better performance than the one proposed by Corke, which
is virtually unstable since the robot velocities change between the saturation values
(±1.5 m/s) and the position error is permanently significant".
"""

from __future__ import annotations

from pathlib import Path

from vs_drake.figures.turntable_panels import TRACKS, VIRTUALLY_UNSTABLE, run_turntable_figure

CLAIMS = {
    "proposed": ("tracks (RMS < 20 % of the radius, never saturated)", TRACKS[1]),
    "corke": (
        "virtually unstable (saturated > 25 % of a revolution, RMS > 20 % of the radius)",
        VIRTUALLY_UNSTABLE[1],
    ),
}


def run(out_dir: Path, quick: bool = False) -> list[dict]:
    return run_turntable_figure(
        "fig12",
        "fig12",
        CLAIMS,
        out_dir,
        quick=quick,
        title="Fig. 12 — turntable, K_x = 15, K_y = 20, d = 2 (proposed solid, Corke dashed)",
    )
