"""Fig. 5: the discrete kinematic framework, R(z) = Int(z), x_t = 2 cos(πt/2), d = 2.

Claims (Section 4): (a) T_h = 0.04, K = 1 and (b) T_h = 0.002, K = 1: both schemes
stable, the error converging; (c) K = 15.46 ≈ 0.618/T_h: Corke at its stability
limit, the proposed scheme stable; (d) K = 50 = 2/T_h (Eq. 32): the proposed scheme
at its limit, Corke unstable.
"""

from __future__ import annotations

from pathlib import Path

from vs_drake.figures.paper_panels import Claim, Panel, run_figure

STABLE = Claim("stable, error converges (Prop. 1)", ("stable",))
PANELS = (
    Panel("a", "fig5a", {"proposed": STABLE, "corke": STABLE}),
    Panel("b", "fig5b", {"proposed": STABLE, "corke": STABLE}),
    Panel(
        "c",
        "fig5c",
        {
            "proposed": Claim("stable: K·T_h = 0.618 < 2", ("stable",)),
            "corke": Claim("at the stability limit K·T_h ≈ 0.618", ("marginal",)),
        },
    ),
    Panel(
        "d",
        "fig5d",
        {
            "proposed": Claim("at the stability limit K·T_h = 2 (Eq. 32)", ("marginal",)),
            "corke": Claim("unstable: K·T_h = 2 > 0.618", ("unstable",)),
        },
    ),
)


def run(out_dir: Path, quick: bool = False) -> list[dict]:
    return run_figure(
        "fig5",
        PANELS,
        out_dir,
        quick=quick,
        title="Fig. 5 — discrete kinematic framework, x_t = 2cos(πt/2), d = 2",
    )
