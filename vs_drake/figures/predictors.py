"""The predictors compared on the turntable: prediction and tracking RMS against d.

Every predictor × scheme (proposed, Corke with a d-step predictor, Eq. 31) × delay
d ∈ {1, 2, 4, 8, 14} on the Section 6 experiment (K_x = 3, K_y = 4, synthetic
camera), without and with seeded pixel noise on the centroid (1 px ≈ 2.5 mm). Both
RMS values are over the last turntable revolution, X and Y pooled. Writes
``predictors.png`` and the full table ``predictors.csv``; the summary rows check an
expectation of ours, not a claim of the paper: each real predictor's prediction
error grows with d.

Measured, and worth knowing: the perfect predictor does *not* always track best. A
predictor that runs slightly ahead (the Singer-jerk Kalman filter at small d) makes
up for lags elsewhere in the loop — Der(z)'s backward difference and the low-level
velocity response — and tracks better than the exact target position would.
"""

from __future__ import annotations

import csv
import itertools
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from vs_drake.figures.paper_panels import save_figure  # noqa: E402
from vs_drake.figures.turntable_runs import run_turntable_runs  # noqa: E402
from vs_drake.predictors import PREDICTORS  # noqa: E402

SCHEMES = ("proposed", "corke_predictive")
DELAYS = (1, 2, 4, 8, 14)
NOISE_PX = (0.0, 1.0)
SEED = 1
TOLERANCE = 1.02  # "grows" allows 2 % for the noise of a finite run


def run(out_dir: Path, quick: bool = False) -> list[dict]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    predictors = list(PREDICTORS) if not quick else ["perfect", "alpha_beta", "fuzzy"]
    delays = DELAYS if not quick else (1, 4)
    t_final = 3.75 if not quick else 3.0  # 1.5 revolutions; RMS over the last
    grid = list(itertools.product(predictors, SCHEMES, delays, NOISE_PX))
    runs = run_turntable_runs(
        "fig11",
        [
            [
                f"predictor={p}",
                f"scheme={s}",
                f"d={d}",
                "camera=synthetic",
                f"vision.pixel_noise_std_px={noise}",
                f"seed={SEED}",
                f"t_final={t_final}",
            ]
            for p, s, d, noise in grid
        ],
        label="predictors",
    )
    table = {key: run for key, run in zip(grid, runs, strict=True)}
    _write_table(out_dir / "predictors.csv", table)
    _plot(table, predictors, delays, out_dir / "predictors.png")
    return _claims(table, predictors, delays)


def _claims(table, predictors, delays) -> list[dict]:
    rows = []
    for scheme, noise in itertools.product(SCHEMES, NOISE_PX):
        growing = all(
            table[(p, scheme, later, noise)].prediction_rms_m * TOLERANCE
            >= table[(p, scheme, earlier, noise)].prediction_rms_m
            for p in predictors
            if p != "perfect"
            for earlier, later in itertools.pairwise(delays)
        )
        rows.append(
            {
                "figure": "predictors",
                "panel": f"{scheme}, noise {noise:g} px",
                "scheme": scheme,
                "scenario": "fig11",
                "claim": "every real predictor's prediction RMS grows with d",
                "reproduced": "yes" if growing else "no",
            }
        )
    return rows


def _write_table(path: Path, table) -> None:
    temporary = path.with_name(f".{path.name}.tmp")
    with temporary.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(
            [
                "predictor",
                "scheme",
                "d",
                "pixel_noise_std_px",
                "prediction_rms_m",
                "tracking_rms_m",
                "saturated_fraction",
                "virtually_unstable",
                "diverged_at",
            ]
        )
        for (predictor, scheme, d, noise), run in table.items():
            writer.writerow(
                [
                    predictor,
                    scheme,
                    d,
                    noise,
                    repr(run.prediction_rms_m),
                    repr(run.tracking_rms_m),
                    repr(run.saturated_fraction),
                    run.virtually_unstable,
                    "" if run.diverged_at is None else run.diverged_at,
                ]
            )
    temporary.replace(path)


def _plot(table, predictors, delays, path: Path) -> None:
    columns = list(itertools.product(SCHEMES, NOISE_PX))
    fig, axes = plt.subplots(
        2, len(columns), figsize=(4.2 * len(columns), 7), sharex=True, squeeze=False
    )
    colours = plt.get_cmap("tab10")
    for column, (scheme, noise) in enumerate(columns):
        for index, predictor in enumerate(predictors):
            style = dict(
                color=colours(index),
                marker="o",
                markersize=3,
                linewidth=2.2 if predictor in ("perfect", "fuzzy") else 1.0,
                label=predictor,
            )
            runs = [table[(predictor, scheme, d, noise)] for d in delays]
            axes[0][column].plot(delays, [r.tracking_rms_m for r in runs], **style)
            axes[1][column].plot(delays, [max(r.prediction_rms_m, 1e-6) for r in runs], **style)
        left = [
            f"{p} d={d}"
            for p in predictors
            for d in delays
            if table[(p, scheme, d, noise)].diverged_at is not None
        ]
        if left:
            axes[0][column].text(
                0.02,
                0.98,
                "left the travel (not drawn):\n" + "\n".join(left),
                transform=axes[0][column].transAxes,
                fontsize=6,
                va="top",
            )
        axes[0][column].set_title(f"{scheme}, pixel noise {noise:g} px", fontsize=9)
        axes[1][column].set_xlabel("d (frames of 40 ms)")
        for row in range(2):
            axes[row][column].set_yscale("log")
            axes[row][column].grid(True, which="both", linewidth=0.3)
    axes[0][0].set_ylabel("tracking RMS, last revolution (m)")
    axes[1][0].set_ylabel("prediction RMS |x̂_t − x_t| (m)")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(
        "Predictors on the turntable (K_x = 3, K_y = 4, synthetic camera); the perfect"
        " predictor's prediction error is 0 (drawn at 1e-6)",
        fontsize=10,
    )
    save_figure(fig, path)
