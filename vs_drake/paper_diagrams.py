"""The committed Graphviz exports of the paper's block diagrams (``diagrams/``).

Regenerate them with ``vs-drake diagram --paper diagrams`` (SVGs too when Graphviz's
``dot`` is installed). Each .dot starts with a comment naming that command and the
Drake version that wrote it; the rest is :func:`vs_drake.graphviz.diagram_dot`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pydrake

from vs_drake.builder import build_diagram
from vs_drake.graphviz import GraphvizError, diagram_dot, render_svg
from vs_drake.scenario import load_scenario

__all__ = ["PAPER_DIAGRAMS", "paper_diagram_text", "write_paper_diagrams", "write_text_atomically"]

# file stem -> (packaged scenario, overrides)
PAPER_DIAGRAMS = {
    "fig1_corke_kinematic": ("fig5a", ["scheme=corke"]),
    "fig2_proposed_kinematic": ("fig5a", ["scheme=proposed"]),
    "fig1_corke_eq35": ("fig6c", ["scheme=corke"]),
    "fig2_proposed_eq35": ("fig6c", ["scheme=proposed"]),
    "section6_turntable_proposed": ("fig11", ["scheme=proposed"]),
    "section6_turntable_corke": ("fig11", ["scheme=corke"]),
}
REGENERATE_COMMAND = "vs-drake diagram --paper diagrams"


def drake_version() -> str:
    return getattr(pydrake, "__version__", "unknown")


def paper_diagram_text(stem: str) -> str:
    """The .dot text for one of :data:`PAPER_DIAGRAMS`, with its header comment."""
    scenario_name, overrides = PAPER_DIAGRAMS[stem]
    diagram = build_diagram(load_scenario(scenario_name, overrides))
    header = (
        f"// {stem}: scenario {scenario_name} {' '.join(overrides)};"
        f" written by `{REGENERATE_COMMAND}` with drake {drake_version()}\n"
    )
    return header + diagram_dot(diagram)


def write_paper_diagrams(folder: Path, svg: bool | None = None) -> list[Path]:
    """Writes every paper diagram as .dot, and .svg when Graphviz is available.

    ``svg``: True requires Graphviz, False skips SVGs, None renders them if possible.
    """
    written = []
    for stem in PAPER_DIAGRAMS:
        text = paper_diagram_text(stem)
        dot_path = folder / f"{stem}.dot"
        write_text_atomically(dot_path, text)
        written.append(dot_path)
        if svg is False:
            continue
        try:
            render_svg(text, folder / f"{stem}.svg")
            written.append(folder / f"{stem}.svg")
        except GraphvizError as error:
            if svg:
                raise
            print(f"note: no SVG for {stem}: {error}", file=sys.stderr)
    return written


def write_text_atomically(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.tmp")
    temporary.write_text(text, encoding="utf-8")
    temporary.replace(path)
