"""Fig. 7: Props. 2–4 with a moving reference Δx_Ref, Eq. (35), n = 10, d = 2.

Claims (Section 4): (a) x_t = 2t, Δx_Ref = t and (b) x_t = 2 sin(πt/2),
Δx_Ref = 2 sin(πt/2) − 2t: the proposed scheme has zero steady-state error
(ẍ_rRef = 0, Prop. 2), Corke's does not (Δẋ_Ref ≠ 0, Prop. 3). The PD controller
without feedforward of Ref. [13] is added: non-zero error since ẋ_rRef ≠ 0 (Prop. 4).
"""

from __future__ import annotations

from pathlib import Path

from vs_drake.figures.paper_panels import Claim, Panel, run_figure

PANELS = tuple(
    Panel(
        label,
        f"fig7{label}",
        {
            "proposed": Claim("zero steady-state error: ẍ_rRef = 0 (Prop. 2)", ("stable",), "zero"),
            "corke": Claim("non-zero error: Δẋ_Ref ≠ 0 (Prop. 3)", ("stable",), "nonzero"),
            "pd": Claim("non-zero error: ẋ_rRef ≠ 0 (Prop. 4)", ("stable",), "nonzero"),
        },
    )
    for label in ("a", "b")
)


def run(out_dir: Path, quick: bool = False) -> list[dict]:
    return run_figure(
        "fig7",
        PANELS,
        out_dir,
        quick=quick,
        title="Fig. 7 — moving reference Δx_Ref, Eq. (35), n = 10, d = 2",
    )
