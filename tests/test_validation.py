import numpy as np
import pytest

from vs_drake.validation import check_axis_vector, check_optional_positive, check_period, check_size


def test_accepted_values():
    assert check_period("p", 2) == 2.0
    assert check_size(3) == 3
    np.testing.assert_array_equal(check_axis_vector("K", 2.0, 3), [2.0, 2.0, 2.0])
    np.testing.assert_array_equal(check_axis_vector("K", [1, 2], 2), [1.0, 2.0])
    assert check_optional_positive("s", None) is None


@pytest.mark.parametrize(
    "call,message",
    [
        (lambda: check_period("period_s", True), "period_s must be a finite number, got True"),
        (lambda: check_period("period_s", -1), "period_s must be > 0, got -1"),
        (lambda: check_size(2.0), "size must be an integer >= 1, got 2.0"),
        (lambda: check_axis_vector("K", [1, 2, 3], 2), "K must be a number or 2 numbers"),
        (lambda: check_axis_vector("K", [[1.0]], 1), "K must be a number or 1 numbers"),
        (lambda: check_axis_vector("K", True, 1), "K must be a number"),
        (lambda: check_axis_vector("K", -1.0, 1, minimum=0.0), "K must be >= 0.0"),
        (lambda: check_optional_positive("s", 0.0), "s must be > 0"),
    ],
)
def test_rejected_values_name_the_argument(call, message):
    with pytest.raises(ValueError, match=message):
        call()
