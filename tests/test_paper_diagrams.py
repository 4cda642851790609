"""The committed Graphviz exports in diagrams/ are what the code builds today."""

import re
import shutil
from pathlib import Path

import pytest

from vs_drake.builder import build_diagram
from vs_drake.graphviz import diagram_dot, render_svg
from vs_drake.paper_diagrams import PAPER_DIAGRAMS, drake_version, paper_diagram_text
from vs_drake.scenario import load_scenario

DIAGRAMS = Path(__file__).resolve().parents[1] / "diagrams"


def _structure(text):
    """System names, port labels and edges: what survives a change of Drake's layout code."""
    names = re.findall(r"name=(\w+)", text)
    ports = re.findall(r'PORT="(\w+)"[^>]*>(\w+)<', text)
    edges = re.findall(r"^(\S+) -> (\S+)", text, flags=re.MULTILINE)
    return sorted(names), sorted(ports), sorted(edges)


@pytest.mark.parametrize("stem", list(PAPER_DIAGRAMS))
def test_committed_dot_is_current(stem):
    committed = (DIAGRAMS / f"{stem}.dot").read_text(encoding="utf-8")
    current = paper_diagram_text(stem)
    if f"with drake {drake_version()}\n" in committed.splitlines(keepends=True)[0]:
        assert committed == current, (
            f"diagrams/{stem}.dot is stale: run vs-drake diagram --paper diagrams"
        )
    else:  # written by another Drake version: compare what the diagram is, not its layout
        assert _structure(committed) == _structure(current)


def test_export_does_not_depend_on_what_was_built_before():
    first = diagram_dot(build_diagram(load_scenario("fig6c")))
    for _ in range(3):
        build_diagram(load_scenario("fig5a", ["scheme=corke"]))
    assert diagram_dot(build_diagram(load_scenario("fig6c"))) == first


@pytest.mark.parametrize(
    "stem,systems",
    [
        ("fig1_corke_kinematic", ["camera_delay", "target_reconstruction", "controller", "robot"]),
        ("fig2_proposed_eq35", ["predictor", "controller", "command_hold", "low_level"]),
    ],
)
def test_exports_read_like_the_papers_figures(stem, systems):
    text = (DIAGRAMS / f"{stem}.dot").read_text(encoding="utf-8")
    for name in systems:
        assert f"name={name}" in text
    controller = "CorkeController" if "corke" in stem else "ProposedController"
    assert controller in text


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot not installed")
def test_svg_renders(tmp_path):
    render_svg(paper_diagram_text("fig2_proposed_kinematic"), tmp_path / "d.svg")
    assert (tmp_path / "d.svg").read_text().lstrip().startswith(("<?xml", "<svg", "<!--"))
