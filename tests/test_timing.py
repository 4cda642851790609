"""T_h = n·T_s to the bit, so every kinematic instant is also a low-level instant."""

from fractions import Fraction

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from vs_drake.timing import commensurate_periods

RATIOS = [1, 2, 3, 6, 7, 10]
PERIODS = [0.04, 0.002, 0.033, 0.1, 1 / 30]


def test_naive_periods_do_not_coincide():
    """The problem being solved: fl(0.04/7) gives fast events one ulp off k·T_h."""
    fast = 0.04 / 7
    mismatches = [k for k in range(1, 2000) if 7 * k * fast != k * 0.04]
    assert mismatches, "expected the naive pair to disagree somewhere"


@pytest.mark.parametrize("ratio", RATIOS)
@pytest.mark.parametrize("period", PERIODS)
def test_every_kinematic_instant_is_a_fast_instant_to_the_bit(period, ratio):
    periods = commensurate_periods(period, ratio)
    assert Fraction(periods.kinematic_s) == ratio * Fraction(periods.low_level_s)
    assert abs(periods.kinematic_s - period) <= 8 * ratio * np.spacing(period)
    k = np.arange(0, 200_000, dtype=np.int64)
    # Drake computes event times as (double) index * period.
    slow = k.astype(float) * periods.kinematic_s
    fast = (ratio * k).astype(float) * periods.low_level_s
    assert np.array_equal(slow, fast)


@pytest.mark.parametrize("ratio", [3, 6, 7])
def test_drake_fires_both_rates_at_identical_times(ratio):
    """In a Simulator, each T_h update time is also a T_s update time, bit for bit."""
    periods = commensurate_periods(0.04, ratio)

    class Recorder(LeafSystem):
        def __init__(self, period):
            super().__init__()
            self.times = []
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._record)
            self.DeclareDiscreteState(1)

        def _record(self, context, state):
            self.times.append(context.get_time())

    builder = DiagramBuilder()
    slow = builder.AddSystem(Recorder(periods.kinematic_s))
    fast = builder.AddSystem(Recorder(periods.low_level_s))
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(200 * periods.kinematic_s)
    assert len(slow.times) == 200
    assert len(fast.times) == 200 * ratio
    assert set(slow.times) <= set(fast.times)
    assert fast.times[::ratio] == slow.times


def test_exact_quotients_keep_the_requested_period():
    assert commensurate_periods(0.04, 1).kinematic_s == 0.04
    assert commensurate_periods(0.04, 2).low_level_s == 0.02
    assert commensurate_periods(0.04, 10).kinematic_s == 0.04


def test_num_samples_counts_both_ends():
    periods = commensurate_periods(0.04, 1)
    assert periods.num_samples(30.0) == 751
    assert periods.num_samples(0.039) == 1
    assert periods.num_samples(0.04) == 2


@pytest.mark.parametrize(
    "period,ratio,message",
    [
        (0.0, 1, "Th must be > 0"),
        (-0.04, 1, "Th must be > 0"),
        (float("nan"), 1, "Th must be a finite number"),
        (float("inf"), 1, "Th must be a finite number"),
        (0.04, 0, "n must be an integer in \\[1, "),
        (0.04, 2.0, "n must be an integer in \\[1, "),
        (0.04, True, "n must be an integer in \\[1, "),
        (0.04, 1 << 21, "n must be an integer in \\[1, "),
        (5e-324, 10, "has no exact T_s"),
    ],
)
def test_bad_periods_are_rejected(period, ratio, message):
    with pytest.raises(ValueError, match=message):
        commensurate_periods(period, ratio)
