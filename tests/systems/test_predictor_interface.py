"""Every predictor implements the TargetPredictor ports (the interface of E(z))."""

import pytest
from predictor_stepping import RECURSIVE_PREDICTORS

from vs_drake.systems.perfect_predictor import PerfectPredictor
from vs_drake.systems.predictor_interface import TargetPredictor

PREDICTORS = [lambda size: PerfectPredictor(period_s=0.04, size=size)] + [
    lambda size, cls=cls: cls(period_s=0.04, delay_steps=2, size=size)
    for cls in RECURSIVE_PREDICTORS.values()
]
INPUTS = {"delayed_target_position": "size", "measurement_valid": 1}
OUTPUTS = ("predicted_target_position", "predicted_target_velocity", "prediction_variance")


@pytest.mark.parametrize("make", PREDICTORS)
@pytest.mark.parametrize("size", [1, 2])
def test_predictor_has_the_interface_ports(make, size):
    predictor = make(size)
    assert isinstance(predictor, TargetPredictor)
    for name, expected in INPUTS.items():
        assert predictor.GetInputPort(name).size() == (size if expected == "size" else expected)
    for name in OUTPUTS:
        assert predictor.GetOutputPort(name).size() == size
    assert predictor.period_s == 0.04


def test_base_class_has_no_prediction():
    predictor = TargetPredictor(period_s=0.04)
    context = predictor.CreateDefaultContext()
    predictor.GetInputPort("delayed_target_position").FixValue(context, [0.0])
    predictor.GetInputPort("measurement_valid").FixValue(context, [1.0])
    with pytest.raises(NotImplementedError):
        predictor.GetOutputPort("predicted_target_position").Eval(context)


def test_bad_arguments():
    with pytest.raises(ValueError, match="period_s must be > 0"):
        TargetPredictor(period_s=0.0)
    with pytest.raises(ValueError, match="size must be an integer >= 1"):
        TargetPredictor(period_s=0.04, size=-2)
