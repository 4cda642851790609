"""One axis of a sweep's grid: ``--grid FIELD=SPEC``, the values a scenario field takes.

SPEC is one of

- ``start:stop:count``: ``count`` evenly spaced numbers from ``start`` to ``stop``,
  both included (``K=1:60:60`` is 1, 2, …, 60);
- ``v1,v2,...``: a list (``d=0,1,2,4,8``, ``scheme=proposed,corke``,
  ``predictor_options.alpha=0.2,0.5``: nested fields with dots, as for ``--set``);
- ``[v1, v2, ...]``: a YAML list, for values that contain commas or colons
  (``low_level_numerator=[[0.125, 0.1057], [0.2, 0.05]]``).

Each value is kept as the text of a ``FIELD=VALUE`` override, so it goes through the
same parsing and validation as ``--set`` (:func:`vs_drake.scenario.load_scenario`):
``d=0:8:4`` fails there with "d: expected an integer, got 2.6666666666666665".
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np
import yaml

from vs_drake.scenario import ScenarioError, parse_override

__all__ = ["GridAxis", "parse_grid"]

MAX_AXIS_VALUES = 100_000  # values on one axis; more is a typo, not a sweep


@dataclass(frozen=True)
class GridAxis:
    field: str  # a Scenario field
    values: tuple[str, ...]  # override texts, in the order given

    def overrides(self) -> list[str]:
        return [f"{self.field}={value}" for value in self.values]


def parse_grid(text: str) -> GridAxis:
    """Parses ``FIELD=SPEC``; raises :class:`ScenarioError` naming the grid and the value."""
    if not isinstance(text, str) or "=" not in text:
        raise ScenarioError(f"--grid: expected FIELD=SPEC, got {text!r}")
    field, spec = (part.strip() for part in text.split("=", 1))
    try:  # the field names --set takes, nested ones with dots (predictor_options.alpha)
        parse_override(f"{field}=")
    except ScenarioError as error:
        raise ScenarioError(str(error).replace("--set:", "--grid:", 1)) from None
    if spec.startswith("["):
        values = _yaml_list(field, spec)
    elif ":" in spec:
        values = _range(field, spec)
    else:
        values = [v.strip() for v in spec.split(",")]
    if not values or any(v == "" for v in values):
        raise ScenarioError(f"--grid {field}: expected values, got {spec!r}")
    if len(values) > MAX_AXIS_VALUES:
        raise ScenarioError(f"--grid {field}: more than {MAX_AXIS_VALUES} values ({len(values)})")
    seen = set()
    for value in values:
        if value in seen:
            raise ScenarioError(f"--grid {field}: value {value!r} is given twice")
        seen.add(value)
    return GridAxis(field, tuple(values))


def _range(field: str, spec: str) -> list[str]:
    # No scenario value but free text has a colon (expressions of t have none); a text
    # with one can be given in the YAML list form.
    try:
        start, stop, count = (float(part) for part in spec.split(":"))
    except ValueError:
        raise ScenarioError(
            f"--grid {field}: expected start:stop:count (three numbers), got {spec!r}"
        ) from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise ScenarioError(f"--grid {field}: start and stop must be finite, got {spec!r}")
    if count != int(count) or count < 1:
        raise ScenarioError(f"--grid {field}: count must be an integer >= 1, got {spec!r}")
    if count == 1 and start != stop:
        raise ScenarioError(f"--grid {field}: one value needs start == stop, got {spec!r}")
    if count > MAX_AXIS_VALUES:
        raise ScenarioError(f"--grid {field}: more than {MAX_AXIS_VALUES} values, got {spec!r}")
    return [repr(float(v)) for v in np.linspace(start, stop, int(count))]


def _yaml_list(field: str, spec: str) -> list[str]:
    try:
        items = yaml.safe_load(spec)
    except yaml.YAMLError:
        items = None
    if not isinstance(items, list):
        raise ScenarioError(f"--grid {field}: expected a YAML list, got {spec!r}")
    # Texts go through as they are (an expression such as 2*sin(pi/2*t)); anything else as
    # JSON, which YAML reads back to the same value.
    return [item if isinstance(item, str) else json.dumps(item) for item in items]
