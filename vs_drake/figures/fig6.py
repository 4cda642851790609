"""Fig. 6: the dynamic framework of Eq. (35), K = 0.4/T_h, T_h = 0.04 s, d = 2.

Claims (Section 4): (a) x_t = 2t, n = 1: both unstable; (b) n = 2: Corke unstable,
the proposed scheme stable; (c) n = 10: both stable with zero steady-state
(velocity) error; (d) x_t = 2 sin(πt/2), n = 10: stable, non-zero error (Prop. 2).
"""

from __future__ import annotations

from pathlib import Path

from vs_drake.figures.paper_panels import Claim, Panel, run_figure

UNSTABLE = Claim("unstable", ("unstable",))
PANELS = (
    Panel("a", "fig6a", {"proposed": UNSTABLE, "corke": UNSTABLE}),
    Panel("b", "fig6b", {"proposed": Claim("stable", ("stable",)), "corke": UNSTABLE}),
    Panel(
        "c",
        "fig6c",
        {
            "proposed": Claim("stable, zero velocity error (Prop. 2)", ("stable",), "zero"),
            "corke": Claim("stable, zero velocity error (Prop. 3)", ("stable",), "zero"),
        },
    ),
    Panel(
        "d",
        "fig6d",
        {
            "proposed": Claim(
                "stable, non-zero error on a sinusoid (Prop. 2)", ("stable",), "nonzero"
            ),
            "corke": Claim(
                "stable, non-zero error on a sinusoid (Prop. 3)", ("stable",), "nonzero"
            ),
        },
    ),
)


def run(out_dir: Path, quick: bool = False) -> list[dict]:
    return run_figure(
        "fig6",
        PANELS,
        out_dir,
        quick=quick,
        title="Fig. 6 — Eq. (35) low level, K = 0.4/T_h, T_h = 0.04 s, T_s = T_h/n, d = 2",
    )
