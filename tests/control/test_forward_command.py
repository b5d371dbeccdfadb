import math

import pytest

from ar4sim.control.errors import ControlError

from .ar4_urdf import ARM_JOINTS
from .rig import Rig

FWD = "forward_command_controller/ForwardCommandController"
POS = "position_controllers/JointGroupPositionController"
VEL = "velocity_controllers/JointGroupVelocityController"


def test_position_group_writes_last_command():
    r = Rig({"pos": (POS, {"joints": ARM_JOINTS})})
    ctrl = r.controller("pos")
    r.step(2)
    assert r.state("joint_1") == 0.0  # nothing written before the first command
    assert ctrl.set_command([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]) is None
    r.step(2)
    assert [r.state(j) for j in ARM_JOINTS] == pytest.approx([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])


@pytest.mark.parametrize(("values", "needle"), [([0.1], "1 values for 6 joints"),
                                                ([math.nan] + [0.0] * 5, "not finite"),
                                                ([0.0, 2.0, 0, 0, 0, 0], "outside its URDF")])
def test_bad_commands_are_refused(values, needle):
    r = Rig({"pos": (POS, {"joints": ARM_JOINTS})})
    assert needle in r.controller("pos").set_command(values)


def test_forward_command_on_velocity_interface():
    r = Rig({"fwd": (FWD, {"joints": ["joint_1"], "interface_name": "velocity"})})
    assert r.controller("fwd").set_command([0.7]) is None
    r.step(2)
    assert r.state("joint_1", "velocity") == pytest.approx(0.7)


def test_velocity_group_and_position_group_conflict_on_nothing():
    r = Rig({"vel": (VEL, {"joints": ARM_JOINTS}), "pos": (POS, {"joints": ARM_JOINTS})})
    assert r.controller("vel").state.label == "active"


def test_forward_command_needs_interface_name():
    with pytest.raises(ControlError, match="interface_name"):
        Rig({"fwd": (FWD, {"joints": ["joint_1"]})})
