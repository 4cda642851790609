"""Counter-based Gaussian draws: pure functions of (seed, stream, index)."""

import numpy as np
import pytest

from vs_drake.noise import gaussian_draw


def test_a_draw_depends_only_on_its_indices():
    first = gaussian_draw(seed=9, stream=0, index=100, size=4)
    np.testing.assert_array_equal(first, gaussian_draw(seed=9, stream=0, index=100, size=4))
    for other in (
        gaussian_draw(seed=10, stream=0, index=100, size=4),
        gaussian_draw(seed=9, stream=1, index=100, size=4),
        gaussian_draw(seed=9, stream=0, index=101, size=4),
    ):
        assert not np.any(np.isin(first, other))  # no shared numbers, not even shifted


def test_neighbouring_indices_share_no_random_numbers():
    draws = [gaussian_draw(seed=1, stream=0, index=k, size=8) for k in range(50)]
    values = np.concatenate(draws)
    assert np.unique(values).size == values.size


def test_large_seeds_are_exact():
    a = gaussian_draw(seed=2**64 - 1, stream=0, index=0, size=2)
    b = gaussian_draw(seed=2**64 - 2, stream=0, index=0, size=2)
    assert not np.array_equal(a, b)


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"seed": -1}, "seed must be an integer >= 0, got -1"),
        ({"seed": 2**128}, "seed must be < 2"),
        ({"stream": 1.0}, "stream must be an integer >= 0"),
        ({"index": -3}, "index must be an integer >= 0, got -3"),
        ({"index": True}, "index must be an integer >= 0, got True"),
    ],
)
def test_bad_arguments(kwargs, message):
    arguments = dict(seed=0, stream=0, index=0, size=1) | kwargs
    with pytest.raises(ValueError, match=message):
        gaussian_draw(**arguments)
