"""The map of a sweep over two fields: steady-state error, stability, the analytic limit.

Colour: the median over a cell's runs (its seeds) of max |Δx − Δx_Ref| over the last
5 s, on a log scale. Black: the runs diverged (no steady state). Hatched: judged
unstable from the free response, or marginal (dotted). Grey: the runs raised. A
white line (or, when neither axis is K, white cell borders) is the analytic
stability limit K_max of ``vs_drake.analysis`` where that module is available.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.patheffects import withStroke

from vs_drake.figures.paper_panels import plt, save_figure
from vs_drake.sweeps.heat_map import HeatMap

__all__ = ["plot_heat_map", "ERROR_FLOOR_M"]

ERROR_FLOOR_M = 1e-12  # errors below this (exact zeros included) get the lowest colour
AXIS_LABELS = {
    "K": "K (1/s)",
    "Kd": "K_d",
    "Th": "T_h (s)",
    "d": "d (samples of T_h)",
    "n": "n = T_h / T_s",
    "kv": "k_v",
    "saturation": "saturation (m/s)",
    "x_r0": "x_r(0) (m)",
    "t_final": "t_final (s)",
}
DIVERGED_COLOUR = "black"
FAILED_COLOUR = "0.75"
# White with a black outline: visible on every colour of the map and in the legend.
LIMIT_STYLE = dict(
    color="white", linewidth=2.0, path_effects=[withStroke(linewidth=4, foreground="k")]
)


def plot_heat_map(heat_map: HeatMap, path: str | Path, *, title: str = "") -> list[str]:
    """Draws ``heat_map`` into ``path`` (png, svg, pdf, …); returns notes on what it drew."""
    fig, ax = plt.subplots(figsize=(7.8, 5.4))
    x_edges, x_centres = _cells(heat_map.x_values)
    y_edges, y_centres = _cells(heat_map.y_values)
    error = np.ma.masked_invalid(np.maximum(heat_map.error_m, ERROR_FLOOR_M))
    notes = []
    if error.count():
        low, high = float(error.min()), float(error.max())
        norm = LogNorm(vmin=low, vmax=high if high > low else low * 10)
        mesh = ax.pcolormesh(x_edges, y_edges, error, cmap="viridis", norm=norm)
        fig.colorbar(mesh, ax=ax, label="median max |Δx − Δx_Ref|, last 5 s (m)")
    for (row, column), runs in np.ndenumerate(heat_map.runs):
        box = (x_edges[column], y_edges[row])
        size = (x_edges[column + 1] - box[0], y_edges[row + 1] - box[1])
        if runs and np.isnan(heat_map.error_m[row, column]):
            colour = DIVERGED_COLOUR if heat_map.diverged[row, column] else FAILED_COLOUR
            ax.add_patch(Rectangle(box, *size, facecolor=colour, edgecolor="none"))
        elif heat_map.unstable[row, column] or heat_map.marginal[row, column]:
            hatch = "////" if heat_map.unstable[row, column] else ".."
            ax.add_patch(Rectangle(box, *size, fill=False, hatch=hatch, edgecolor="0.9", lw=0))
    legend = [
        Patch(facecolor=DIVERGED_COLOUR, label="diverged"),
        Patch(facecolor="none", edgecolor="0.3", hatch="////", label="unstable (free response)"),
        Patch(facecolor="none", edgecolor="0.3", hatch="..", label="marginal"),
        Patch(facecolor=FAILED_COLOUR, label="run raised"),
    ]
    if heat_map.analytic_k_max is None:
        notes.append(heat_map.analytic_note)
    else:
        label = _draw_limit(ax, heat_map, x_edges, y_edges)
        legend.append(Line2D([], [], **LIMIT_STYLE, label=label))
        notes.append(f"{label}: {heat_map.analytic_note}")
        if heat_map.saturated:
            notes.append("the analytic limit is the linear loop's; these runs saturate")
    ax.set_xlim(x_edges[0], x_edges[-1])
    ax.set_ylim(y_edges[0], y_edges[-1])
    _label_axis(ax.xaxis, heat_map.x_field, heat_map.x_values, x_centres)
    _label_axis(ax.yaxis, heat_map.y_field, heat_map.y_values, y_centres)
    ax.legend(handles=legend, fontsize=7, loc="upper left", bbox_to_anchor=(0, -0.12), ncol=3)
    ax.set_title(title, fontsize=9)
    save_figure(fig, Path(path))
    return notes


def _draw_limit(ax, heat_map: HeatMap, x_edges, y_edges) -> str:
    """The analytic limit: a line K_max(other axis) when K is an axis, else cell borders."""
    limit = heat_map.analytic_k_max
    if "K" in (heat_map.x_field, heat_map.y_field):
        # One mark per value of the other axis, across its cell: the other field may be
        # discrete (d, n), so nothing is drawn between its values.
        along_x = heat_map.x_field == "K"
        per_line = limit if along_x else limit.T  # one row per value of the other axis
        edges = y_edges if along_x else x_edges
        for index, line in enumerate(per_line):
            k_max = _first_finite_or_nan(line)
            if np.isfinite(k_max):
                span = [edges[index], edges[index + 1]]
                ax.plot(*(([k_max] * 2, span) if along_x else (span, [k_max] * 2)), **LIMIT_STYLE)
        return "analytic K_max"
    stable = heat_map.gain < limit  # K_max itself is the first unstable gain
    for row in range(stable.shape[0]):
        for column in range(stable.shape[1]):
            if column + 1 < stable.shape[1] and stable[row, column] != stable[row, column + 1]:
                x = x_edges[column + 1]
                ax.plot([x, x], [y_edges[row], y_edges[row + 1]], **LIMIT_STYLE)
            if row + 1 < stable.shape[0] and stable[row, column] != stable[row + 1, column]:
                y = y_edges[row + 1]
                ax.plot([x_edges[column], x_edges[column + 1]], [y, y], **LIMIT_STYLE)
    return "analytic limit K < K_max (cell borders)"


def _first_finite_or_nan(values: np.ndarray) -> float:
    """K_max along a line of K (it does not depend on K); inf (unbounded) is not drawn."""
    finite = values[np.isfinite(values)]
    return float(finite[0]) if finite.size else np.nan


def _cells(values: tuple) -> tuple[np.ndarray, np.ndarray]:
    """Cell edges and centres: at the values, edges half-way between (index if text)."""
    if not all(isinstance(v, float) for v in values):
        centres = np.arange(len(values), dtype=float)
    else:
        centres = np.asarray(values, dtype=float)
    if centres.size == 1:
        half = abs(centres[0]) * 0.05 or 0.5
        return np.array([centres[0] - half, centres[0] + half]), centres
    middles = (centres[1:] + centres[:-1]) / 2
    first = centres[0] - (middles[0] - centres[0])
    last = centres[-1] + (centres[-1] - middles[-1])
    return np.concatenate([[first], middles, [last]]), centres


def _label_axis(axis, field: str, values: tuple, centres: np.ndarray) -> None:
    axis.set_label_text(AXIS_LABELS.get(field, field))
    if not all(isinstance(v, float) for v in values) or len(values) <= 12:
        axis.set_ticks(centres)
        axis.set_ticklabels([f"{v:g}" if isinstance(v, float) else str(v) for v in values])
