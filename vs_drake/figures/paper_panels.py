"""Shared machinery of the simulation figures (Figs. 5–7): run panels, check claims, plot.

A figure is a list of :class:`Panel` s. Each panel is a packaged scenario run once per
scheme; each run is checked against the paper's claim for it and becomes one row of
``summary.csv``. Line styles follow the paper: target thin solid, proposed thick
solid, Corke thick dashed (and PD, not in the paper's figures, thin dash-dot).
"""

from __future__ import annotations

import math
import sys
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from vs_drake.scenario import load_scenario  # noqa: E402
from vs_drake.simulate import SimulationResult, simulate  # noqa: E402
from vs_drake.simulated_stability import assess_stability  # noqa: E402

__all__ = [
    "Claim",
    "Panel",
    "run_figure",
    "save_figure",
    "SUMMARY_COLUMNS",
    "ZERO_ERROR_M",
    "QUICK_T_FINAL_S",
    "LINE_STYLES",
]

ZERO_ERROR_M = 1e-6  # a steady-state error below this counts as null
QUICK_T_FINAL_S = 6.0  # run length in quick (smoke-test) mode
SUMMARY_COLUMNS = (  # a row leaves blank the measures that do not apply to its figure
    "figure",
    "panel",
    "scheme",
    "scenario",
    "verdict",
    "growth_ratio",
    "max_abs_error_last_5s",
    "rms_error_last_revolution",  # m, turntable figures
    "saturated_fraction",  # of the last revolution, turntable figures
    "settling_time_s",  # 99 %, Fig. 10
    "diverged_at",
    "claim",
    "reproduced",
)

LINE_STYLES = {
    "proposed": dict(color="tab:blue", linewidth=2.4, linestyle="-", label="proposed (Fig. 2)"),
    "corke": dict(color="tab:red", linewidth=2.4, linestyle="--", label="Corke (Fig. 1)"),
    "corke_predictive": dict(
        color="tab:orange", linewidth=1.6, linestyle=":", label="Corke + predictor (Eq. 31)"
    ),
    "pd": dict(color="tab:green", linewidth=1.2, linestyle="-.", label="PD, no feedforward [13]"),
}
TARGET_STYLE = dict(color="black", linewidth=0.8, linestyle="-", label="target")
REFERENCE_STYLE = dict(color="grey", linewidth=0.8, linestyle=":", label="x_rRef = x_t − Δx_Ref")


@dataclass(frozen=True)
class Claim:
    """What the paper says of one scheme in one panel."""

    text: str
    verdicts: tuple[str, ...]  # acceptable stability verdicts
    steady_state_error: str | None = None  # "zero" | "nonzero" | None (not claimed)

    def holds(self, verdict: str, max_error: float) -> bool:
        if verdict not in self.verdicts:
            return False
        if self.steady_state_error == "zero":
            return max_error < ZERO_ERROR_M
        if self.steady_state_error == "nonzero":
            return max_error >= ZERO_ERROR_M
        return True


@dataclass(frozen=True)
class Panel:
    label: str  # "a", "b", ...
    scenario: str  # packaged scenario name
    claims: dict  # scheme -> Claim


def run_figure(
    figure: str, panels: Sequence[Panel], out_dir: Path, *, quick: bool = False, title: str = ""
) -> list[dict]:
    """Simulates every panel and scheme, writes ``<figure>.png``, returns summary rows."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows, runs = [], []
    for panel in panels:
        panel_runs = {}
        for scheme, claim in panel.claims.items():
            overrides = [f"scheme={scheme}"] + ([f"t_final={QUICK_T_FINAL_S}"] if quick else [])
            scenario = load_scenario(panel.scenario, overrides)
            print(f"  {figure}{panel.label} {scheme:>16s} ...", end="", file=sys.stderr, flush=True)
            result = simulate(scenario)
            stability = assess_stability(scenario, result)
            max_error = result.max_abs_error(5.0)
            reproduced = claim.holds(stability.verdict, max_error)
            print(
                f" {stability.verdict}, max|e| last 5 s = {max_error:.3g} m"
                f"{'' if reproduced else '  (claim NOT reproduced)'}",
                file=sys.stderr,
            )
            panel_runs[scheme] = (result, stability.verdict)
            rows.append(
                {
                    "figure": figure,
                    "panel": panel.label,
                    "scheme": scheme,
                    "scenario": panel.scenario,
                    "verdict": stability.verdict,
                    "growth_ratio": stability.growth_ratio,
                    "max_abs_error_last_5s": max_error,
                    "diverged_at": result.diverged_at if result.diverged else "",
                    "claim": claim.text,
                    "reproduced": "yes" if reproduced else "no",
                }
            )
        runs.append((panel, panel_runs))
    _plot(figure, runs, out_dir / f"{figure}.png", title=title)
    return rows


def _plot(figure: str, runs, path: Path, *, title: str) -> None:
    columns = len(runs)
    fig, axes = plt.subplots(2, columns, figsize=(4.2 * columns, 6.2), squeeze=False, sharex="col")
    for column, (panel, panel_runs) in enumerate(runs):
        top, bottom = axes[0][column], axes[1][column]
        first = next(iter(panel_runs.values()))[0]
        top.plot(first.t, first.x_t, **TARGET_STYLE)
        if first.dx_ref.any():
            top.plot(first.t, first.x_t - first.dx_ref, **REFERENCE_STYLE)
        for scheme, (result, _) in panel_runs.items():
            top.plot(result.t, result.x_r, **LINE_STYLES[scheme])
            bottom.plot(result.t, result.error, **LINE_STYLES[scheme])
        top.set_ylim(*_position_limits(first))
        bottom.set_ylim(*_error_limits(panel_runs.values()))
        notes = [
            f"{s}: {verdict}" + (f", diverged at t={r.diverged_at:.2f} s" if r.diverged else "")
            for s, (r, verdict) in panel_runs.items()
            if verdict != "stable"
        ]
        if notes:
            bottom.text(0.02, 0.04, "\n".join(notes), transform=bottom.transAxes, fontsize=8)
        subtitle = first.scenario.name.split(":", 1)[-1].strip()
        top.set_title(textwrap.fill(f"({panel.label}) {subtitle}", 48), fontsize=8)
        top.set_ylabel("position x (m)")
        bottom.set_ylabel("error Δx − Δx_Ref (m)")
        bottom.set_xlabel("t (s)")
        for axis in (top, bottom):
            axis.grid(True, linewidth=0.3)
    axes[0][0].legend(fontsize=7, loc="best")
    fig.suptitle(title or figure, fontsize=10)
    save_figure(fig, path)


def save_figure(fig, path: Path, *, dpi: int = 110) -> None:
    """Lays ``fig`` out and writes it (format from the suffix: png, svg, pdf, ...) to a
    temporary file beside ``path``, renamed over it when complete; closes the figure."""
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.tmp")
    try:
        fig.savefig(temporary, dpi=dpi, format=path.suffix.lstrip(".").lower() or "png")
        temporary.replace(path)
    finally:
        plt.close(fig)
        temporary.unlink(missing_ok=True)


def _position_limits(result: SimulationResult) -> tuple[float, float]:
    """The target and the robot reference with a margin; growing runs are clipped."""
    signals = np.concatenate([result.x_t, result.x_t - result.dx_ref])
    low, high = float(signals.min()), float(signals.max())
    span = max(high - low, 1.0)
    return low - 0.6 * span, high + 0.6 * span


def _error_limits(runs) -> tuple[float, float]:
    """A range that shows the errors of the bounded runs and clips the growing ones."""
    finite = [
        float(abs(r.error).max()) for r, verdict in runs if verdict != "unstable" and r.error.size
    ]
    bound = max(finite) if finite else 1.0
    bound = bound if math.isfinite(bound) and bound > 0 else 1.0
    return -1.15 * bound, 1.15 * bound
