import numpy as np
import pytest

from vs_drake.systems.encoder import Encoder


def test_structure():
    encoder = Encoder(num_joints=3, resolution_m=1e-5)
    assert encoder.get_input_port().get_name() == "joint_state"
    assert encoder.get_input_port().size() == 6
    assert encoder.get_output_port().get_name() == "measured_position"
    assert encoder.get_output_port().size() == 3
    assert encoder.CreateDefaultContext().num_discrete_state_groups() == 0
    assert encoder.HasDirectFeedthrough(0, 0)


def _read(encoder, state):
    context = encoder.CreateDefaultContext()
    encoder.get_input_port().FixValue(context, state)
    return encoder.get_output_port().Eval(context)


def test_positions_are_rounded_to_whole_counts():
    r = 7.67e-6
    q = [0.1, -0.0000191, 0.25]
    out = _read(Encoder(num_joints=3, resolution_m=r), q + [1.0, 2.0, 3.0])
    np.testing.assert_allclose(out, [r * round(x / r) for x in q], rtol=0, atol=1e-18)
    assert np.all(np.abs(out - q) <= r / 2)
    assert out[1] == pytest.approx(-2 * r)  # −1.91e-5 is 2.49 counts


def test_zero_resolution_is_exact_and_velocities_are_ignored():
    np.testing.assert_array_equal(
        _read(Encoder(num_joints=2), [0.123, -4.5, 9.0, 9.0]), [0.123, -4.5]
    )


def test_read_joints_selects_and_orders_the_encoders():
    encoder = Encoder(num_joints=3, resolution_m=0.0, read_joints=[2, 0])
    assert encoder.get_output_port().size() == 2
    np.testing.assert_array_equal(_read(encoder, [0.1, 0.2, 0.3, 9.0, 9.0, 9.0]), [0.3, 0.1])


def test_bad_arguments():
    with pytest.raises(ValueError, match="resolution_m must be >= 0"):
        Encoder(num_joints=3, resolution_m=-1e-6)
    with pytest.raises(ValueError, match="resolution_m must be a finite number"):
        Encoder(num_joints=3, resolution_m=float("nan"))
    with pytest.raises(ValueError, match="size must be an integer >= 1"):
        Encoder(num_joints=0)
    for bad in ([], [3], [-1], [True], [0.5]):
        with pytest.raises(ValueError, match=r"read_joints must be a non-empty list .* \[0, 3\)"):
            Encoder(num_joints=3, read_joints=bad)
