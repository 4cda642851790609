"""Graphviz export of diagrams: deterministic .dot text, optional SVG through ``dot``."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

from pydrake.systems.framework import Diagram

__all__ = ["diagram_dot", "render_svg", "GraphvizError"]

# Drake names Graphviz nodes and clusters after system ids, which count every system
# created in the process, and lists edges in the order of a map keyed by pointers.
# Renumbering ids in order of appearance and sorting each run of edge lines makes the
# text depend only on the diagram.
_ID_PATTERN = re.compile(
    r"(?<![A-Za-z0-9_])(_|s|cluster|clusters)(\d+)(?=(?:in|out|diagram|subsystems)?\b|[:\s\[;{])"
)

_EDGE = re.compile(r"^\S+ -> \S+")


class GraphvizError(RuntimeError):
    """Graphviz's ``dot`` program is not installed."""


def diagram_dot(diagram: Diagram, max_depth: int = 3) -> str:
    """The diagram's Graphviz text with system ids renumbered 1, 2, … in order of appearance."""
    text = diagram.GetGraphvizString(max_depth=max_depth)
    numbers: dict[str, str] = {}

    def renumber(match: re.Match) -> str:
        original = match.group(2)
        numbers.setdefault(original, str(len(numbers) + 1))
        return match.group(1) + numbers[original]

    lines = _ID_PATTERN.sub(renumber, text).split("\n")
    result, edges = [], []
    for line in lines:
        if _EDGE.match(line):
            edges.append(line)
            continue
        result += sorted(edges)
        edges = []
        result.append(line)
    return "\n".join(result + sorted(edges))


def render_svg(dot_text: str, path: str | Path) -> None:
    """Renders ``dot_text`` to an SVG file with Graphviz, written only on success."""
    dot = shutil.which("dot")
    if dot is None:
        raise GraphvizError(
            "Graphviz 'dot' not found; install it (e.g. apt-get install graphviz) for --svg,"
            " the .dot text needs nothing"
        )
    completed = subprocess.run(
        [dot, "-Tsvg"], input=dot_text.encode(), capture_output=True, check=False, timeout=120
    )
    if completed.returncode != 0:
        message = completed.stderr.decode(errors="replace").strip().splitlines()
        raise GraphvizError(f"dot failed: {message[0] if message else completed.returncode}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.tmp")
    temporary.write_bytes(completed.stdout)
    temporary.replace(path)
