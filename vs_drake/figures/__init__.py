"""One module per reproduced paper figure, each with ``run(out_dir, quick=False) -> rows``."""

from vs_drake.figures import fig5, fig6, fig7, stability

FIGURES = {"fig5": fig5, "fig6": fig6, "fig7": fig7, "stability": stability}

__all__ = ["FIGURES"]
