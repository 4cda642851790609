import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.sensors import ImageRgba8U

from vs_drake.systems.frame_tap import FrameTap


def test_structure():
    tap = FrameTap(period_s=0.04, callback=lambda frame: None)
    names = [tap.get_input_port(i).get_name() for i in range(tap.num_input_ports())]
    assert names == ["color_image", "centroid_px", "valid", "true_px"]
    assert tap.num_output_ports() == 0


def test_every_kth_frame_reaches_the_callback_at_its_instant():
    frames = []
    tap = FrameTap(period_s=0.04, callback=frames.append, every=3)
    simulator = Simulator(tap)
    context = simulator.get_mutable_context()
    image = ImageRgba8U(4, 2)
    image.mutable_data[:] = 7
    tap.GetInputPort("color_image").FixValue(context, AbstractValue.Make(image))
    tap.GetInputPort("centroid_px").FixValue(context, [1.5, 2.5])
    tap.GetInputPort("valid").FixValue(context, [1.0])
    tap.GetInputPort("true_px").FixValue(context, [1.0, 2.0])
    simulator.AdvanceTo(0.4)
    assert [f.index for f in frames] == [0, 3, 6, 9]
    assert [f.time_s for f in frames] == pytest.approx([0.0, 0.12, 0.24, 0.36])
    assert frames[0].rgba.shape == (2, 4, 4) and np.all(frames[0].rgba == 7)
    assert frames[0].valid and list(frames[0].centroid_px) == [1.5, 2.5]


def test_bad_arguments():
    with pytest.raises(ValueError, match="every must be an integer >= 1"):
        FrameTap(period_s=0.04, callback=print, every=0)
    with pytest.raises(ValueError, match="callback must be callable"):
        FrameTap(period_s=0.04, callback=None)
