import pytest
from sweep_cases import as_written, small_plan

from vs_drake.sweeps.run_point import run_point


@pytest.fixture(scope="session")
def plan():
    return small_plan()


@pytest.fixture(scope="session")
def in_process_figures(plan):
    """The reference: every run of the plan done here, one after the other."""
    return {p.key: as_written(run_point(p.scenario_json)) for p in plan.points}
