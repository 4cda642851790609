"""Fig. 11: the turntable experiment with K_x = 3, K_y = 4 — both schemes track.

Section 6.2: the kinematic loops (settling ~5/K) are much slower than the low-level
loops (0.33 s, 0.25 s), so stability is guaranteed and the delay d = 2 (0.08 s) is
small against the loop dynamics: "both control schemes have a very similar and
satisfactory behavior".
"""

from __future__ import annotations

from pathlib import Path

from vs_drake.figures.turntable_panels import TRACKS, run_turntable_figure

CLAIMS = {
    "proposed": ("tracks (RMS < 20 % of the radius, never saturated)", TRACKS[1]),
    "corke": ("tracks (RMS < 20 % of the radius, never saturated)", TRACKS[1]),
}


def run(out_dir: Path, quick: bool = False) -> list[dict]:
    return run_turntable_figure(
        "fig11",
        "fig11",
        CLAIMS,
        out_dir,
        quick=quick,
        title="Fig. 11 — turntable, K_x = 3, K_y = 4, d = 2 (proposed solid, Corke dashed)",
    )
