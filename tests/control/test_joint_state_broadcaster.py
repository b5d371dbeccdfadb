import math

import pytest

from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint

from .ar4_urdf import ARM_JOINTS
from .rig import JTC, Rig, jtc_params

JSB = "joint_state_broadcaster/JointStateBroadcaster"


def test_all_moving_urdf_joints_sorted_by_name_with_nan_effort():
    r = Rig({"jsb": (JSB, {})})
    r.step()
    js = r.controller("jsb").joint_state
    assert js.name == sorted([*ARM_JOINTS, "gripper_jaw1_joint", "gripper_jaw2_joint"])
    assert js.frame_id == "base_link"
    assert len(js.position) == len(js.velocity) == len(js.effort) == len(js.name)
    assert all(math.isnan(e) for e in js.effort)
    assert js.position == [0.0] * len(js.name)
    assert js.stamp_s == pytest.approx(r.time_s - r.cm.period_s)


def test_joint_states_follow_motion_commanded_by_another_controller():
    r = Rig({"jtc": (JTC, jtc_params()), "jsb": (JSB, {})})
    point = TrajectoryPoint([0.1] * 6, [], [], [], 0.0)
    assert r.controller("jtc").submit_trajectory(JointTrajectory(ARM_JOINTS, [point])) is None
    r.step(4)
    js = r.controller("jsb").joint_state
    assert js.position[js.name.index("joint_4")] == pytest.approx(0.1)


def test_joints_and_interfaces_give_order_and_extra_joints_are_zero():
    r = Rig({"jsb": (JSB, {"joints": ["joint_3", "joint_1"], "interfaces": ["position"],
                           "extra_joints": ["fake"]})})
    r.step()
    jsb = r.controller("jsb")
    assert jsb.joint_state.name == ["joint_3", "joint_1", "fake"]
    assert math.isnan(jsb.joint_state.velocity[0]) and jsb.joint_state.velocity[2] == 0.0
    claimed_states = r.cm.required_interfaces(r.cm.get("jsb"))[1]
    assert claimed_states == ["joint_3/position", "joint_1/position"]


def test_dynamic_joint_states_hold_every_interface():
    r = Rig({"jsb": (JSB, {})})
    r.step()
    dyn = r.controller("jsb").dynamic_joint_state
    assert set(dyn.joint_names) == {*ARM_JOINTS, "gripper_jaw1_joint", "gripper_jaw2_joint"}
    row = dyn.joint_names.index("joint_2")
    assert dyn.interface_names[row] == ["position", "velocity"]
    assert dyn.values[row] == [0.0, 0.0]


def test_interface_mapping_shows_a_custom_interface_as_position():
    r = Rig({"jsb": (JSB, {"map_interface_to_joint_state.position": "velocity",
                           "use_urdf_to_filter": False})})
    r.step()
    js = r.controller("jsb").joint_state
    k = js.name.index("joint_1")
    assert js.position[k] == 0.0 and js.velocity[k] == 0.0
