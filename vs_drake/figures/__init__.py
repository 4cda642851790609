"""One module per reproduced paper figure, each with ``run(out_dir, quick=False) -> rows``;
``sweep_heat_map`` draws the map of a sweep's results (``vs-drake plot-sweep``)."""

from vs_drake.figures import fig5, fig6, fig7, fig10, fig11, fig12, fig13, predictors, stability

FIGURES = {
    "fig5": fig5,
    "fig6": fig6,
    "fig7": fig7,
    "fig10": fig10,
    "fig11": fig11,
    "fig12": fig12,
    "fig13": fig13,
    "predictors": predictors,
    "stability": stability,
}

__all__ = ["FIGURES"]
