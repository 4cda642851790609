"""Figure scripts, smoke-tested with quick=True under the Agg backend."""

import pytest

from vs_drake.figures import FIGURES
from vs_drake.figures.paper_panels import SUMMARY_COLUMNS


@pytest.mark.parametrize("name", list(FIGURES))
def test_figure_runs_quickly_and_writes_its_png(tmp_path, name):
    rows = FIGURES[name].run(tmp_path, quick=True)
    assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    assert rows and all(set(row) <= set(SUMMARY_COLUMNS) for row in rows)
    assert all({"figure", "panel", "scheme", "claim", "reproduced"} <= set(row) for row in rows)
    assert {row["figure"] for row in rows} == {name}
    assert all(row["reproduced"] in ("yes", "no") for row in rows)
