"""The URDF model read from the AR4 xacro files, and the errors of bad URDF."""

from __future__ import annotations

from pathlib import Path

import pytest

from ar4sim.description.errors import (
    DescriptionFileError,
    InvalidModelError,
    MalformedDescriptionError,
)
from ar4sim.description.urdf import load_urdf, parse_urdf

from .ar4_files import expand, gazebo_urdf

ARM = [f"joint_{i}" for i in range(1, 7)]
LINKS = ["base_link"] + [f"link_{i}" for i in range(1, 7)] + ["ee_link"]
GRIPPER_LINKS = ["gripper_base_link", "gripper_jaw1_link", "gripper_jaw2_link"]


def test_names_and_tree_of_the_simulation_urdf() -> None:
    urdf = parse_urdf(gazebo_urdf("mk3"))
    assert urdf.name == "mk3"
    assert urdf.root == "world"
    assert set(urdf.links) == {"world", *LINKS, *GRIPPER_LINKS}
    assert [j.name for j in urdf.walk()] == [
        "base_joint", *ARM, "ee_joint", "gripper_base_joint", "gripper_jaw1_joint",
        "gripper_jaw2_joint",
    ]
    assert urdf.joints["base_joint"].parent == "world"
    assert {urdf.joints[j].type for j in ARM} == {"revolute"}
    assert urdf.joints["gripper_jaw1_joint"].type == "prismatic"


def test_inertials_are_the_facts() -> None:
    urdf = parse_urdf(gazebo_urdf("mk1"))
    link_2 = urdf.links["link_2"].inertial
    assert link_2 is not None
    assert link_2.mass == 0.57738
    assert link_2.origin.xyz == (0.064818, -0.11189, -0.038671)
    assert (link_2.inertia.ixx, link_2.inertia.ixy, link_2.inertia.izz) == (
        0.0047312, 0.0022624, 0.0056129
    )
    jaw2 = urdf.links["gripper_jaw2_link"].inertial
    assert jaw2 is not None and jaw2.mass == 0.01 and jaw2.inertia.iyy == 1.1e-06
    assert urdf.links["ee_link"].inertial is None


def test_every_shape_is_a_yellow_primitive_without_meshes() -> None:
    urdf = parse_urdf(gazebo_urdf("mk2"))
    for name in LINKS[:-1] + GRIPPER_LINKS:
        link = urdf.links[name]
        assert link.visuals, name
        assert link.collisions, name
        for shape in link.visuals:
            assert shape.geometry.kind in ("box", "cylinder", "capsule", "sphere")
            assert shape.rgba == (1.0, 1.0, 0.0, 1.0), name
        for shape in link.collisions:
            assert shape.geometry.kind in ("box", "cylinder", "capsule", "sphere")


def test_prefix_without_gripper() -> None:
    urdf = parse_urdf(
        expand(
            "ar.urdf.xacro",
            (("ar_model", "mk2"), ("include_gripper", "false"), ("tf_prefix", "left_")),
        )
    )
    assert set(urdf.links) == {"world"} | {f"left_{name}" for name in LINKS}
    assert all(name.startswith("left_") for name in urdf.joints)
    assert urdf.joints["left_base_joint"].parent == "world"
    assert not any("gripper" in name for name in [*urdf.links, *urdf.joints])
    assert [s.name for s in urdf.ros2_control] == ["mk2"]
    system = urdf.ros2_control[0]
    assert [j.name for j in system.joints] == [f"left_{j}" for j in ARM]
    assert system.hardware_params["tf_prefix"] == "left_"


def test_ros2_control_blocks_of_the_simulation_urdf() -> None:
    urdf = parse_urdf(gazebo_urdf("mk3"))
    arm, gripper = urdf.ros2_control
    assert (arm.name, arm.type, arm.plugin) == ("mk3", "system", "gz_ros2_control/GazeboSimSystem")
    assert set(arm.hardware_params) == {
        "ar_model", "serial_port", "calibrate", "calib_sequence", "velocity_control_enabled",
        "tf_prefix",
    }
    assert arm.hardware_params["ar_model"] == "mk3"
    assert arm.hardware_params["calib_sequence"] == "0012345"
    offsets = {"joint_1": 170.0, "joint_2": -42.0, "joint_3": -89.0, "joint_4": -180.0,
               "joint_5": -105.0, "joint_6": -180.0}
    for joint in arm.joints:
        assert joint.command_names() == ["position", "velocity"]
        assert joint.state_names() == ["position", "velocity"]
        assert [i.params for i in joint.state_interfaces] == [{"initial_value": "0.0"}] * 2
        limit = urdf.joints[joint.name].limit
        assert limit is not None
        assert float(joint.command_interfaces[0].params["min"]) == limit.lower
        assert float(joint.command_interfaces[0].params["max"]) == limit.upper
        assert float(joint.params["position_offset"]) == offsets[joint.name]
    assert gripper.name == "ARGripperGazeboSystem"
    assert set(gripper.hardware_params) == {
        "serial_port", "use_overcurrent_protection", "ACS712_version_current",
        "closed_servo_angle", "open_servo_angle", "tf_prefix",
    }
    assert gripper.hardware_params["open_servo_angle"] == "35"
    jaw1, jaw2 = gripper.joints
    assert (jaw1.name, jaw1.command_names(), jaw1.state_names()) == (
        "gripper_jaw1_joint", ["position"], ["position", "velocity"]
    )
    assert (jaw2.command_names(), jaw2.state_names()) == ([], ["position", "velocity"])
    assert jaw2.params == {"mimic": "gripper_jaw1_joint", "multiplier": "1"}


def test_mk1_offsets_and_plugin_block() -> None:
    urdf = parse_urdf(gazebo_urdf("mk1", namespace="/right"))
    arm = urdf.ros2_control[0]
    assert {j.name: float(j.params["position_offset"]) for j in arm.joints} == {
        "joint_1": 170.0, "joint_2": -42.0, "joint_3": -89.0, "joint_4": -165.0,
        "joint_5": -105.0, "joint_6": -155.0,
    }
    (plugin,) = urdf.gazebo_plugins
    assert plugin.name == "gz_ros2_control::GazeboSimROS2ControlPlugin"
    assert plugin.filename == "libgz_ros2_control-system"
    assert plugin.parameters == ("/tmp/c.yaml",)
    assert plugin.namespace == "/right"


def test_the_real_hardware_urdf_has_no_gazebo_block() -> None:
    urdf = parse_urdf(expand("ar.urdf.xacro", (("ar_model", "mk3"),)))
    assert urdf.gazebo_plugins == ()
    assert set(urdf.links) >= set(GRIPPER_LINKS)
    assert urdf.ros2_control[0].hardware_params["calibrate"] == "True"


ROBOT = """<?xml version="1.0"?>
<robot name="r">
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0"
    izz="1"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0"
    izz="1"/></inertial></link>
  {joint}
</robot>
"""


def test_a_revolute_joint_without_limits_is_refused_with_its_line() -> None:
    text = ROBOT.format(joint='<joint name="j" type="revolute"><parent link="a"/>'
                              '<child link="b"/></joint>')
    with pytest.raises(InvalidModelError) as caught:
        parse_urdf(text, source="arm.urdf")
    message = str(caught.value)
    assert message.startswith("arm.urdf:7:")
    assert "revolute joint 'j'" in message and "<limit" in message and "no <limit>" in message


def test_a_mimic_of_a_missing_joint_is_refused() -> None:
    text = ROBOT.format(
        joint='<joint name="j" type="prismatic"><parent link="a"/><child link="b"/>'
        '<limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="ghost"/></joint>'
    )
    with pytest.raises(InvalidModelError, match=r"mimic of joint 'j'.*'ghost', which does not"):
        parse_urdf(text)


def test_unknown_links_and_types_are_refused() -> None:
    bad_link = ROBOT.format(joint='<joint name="j" type="fixed"><parent link="a"/>'
                                  '<child link="c"/></joint>')
    with pytest.raises(InvalidModelError, match="child link of joint 'j'.*'c'"):
        parse_urdf(bad_link)
    bad_type = ROBOT.format(joint='<joint name="j" type="hinge"><parent link="a"/>'
                                  '<child link="b"/></joint>')
    with pytest.raises(MalformedDescriptionError, match="expected one of revolute.*found hinge"):
        parse_urdf(bad_type)
    two_roots = ROBOT.format(joint="")
    with pytest.raises(InvalidModelError, match="root links: expected exactly one, found a, b"):
        parse_urdf(two_roots)


def test_malformed_xml_names_the_line() -> None:
    with pytest.raises(MalformedDescriptionError) as caught:
        parse_urdf('<robot name="r">\n<link name="a">\n</robot>', source="x.urdf")
    assert str(caught.value).startswith("x.urdf:3:")
    assert "not well-formed" in str(caught.value)


def test_bad_numbers_are_refused() -> None:
    text = ROBOT.format(
        joint='<joint name="j" type="revolute"><origin xyz="0 0" rpy="0 0 0"/><parent link="a"/>'
        '<child link="b"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>'
    )
    with pytest.raises(MalformedDescriptionError, match=r"<origin xyz>: expected 3 numbers"):
        parse_urdf(text)


def test_a_missing_file_is_named(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere.urdf"
    with pytest.raises(DescriptionFileError, match=r"nowhere\.urdf: cannot read the URDF file"):
        load_urdf(missing)


def test_prefix_reaches_every_name_of_the_simulation_urdf() -> None:
    urdf = parse_urdf(expand("ar_gazebo.urdf.xacro", (("ar_model", "mk1"), ("tf_prefix", "r_"))))
    assert set(urdf.links) == {"world"} | {f"r_{n}" for n in LINKS + GRIPPER_LINKS}
    assert all(name.startswith("r_") for name in urdf.joints)
    jaw2 = urdf.joints["r_gripper_jaw2_joint"]
    assert jaw2.mimic is not None and jaw2.mimic.joint == "r_gripper_jaw1_joint"
    control = [j.name for s in urdf.ros2_control for j in s.joints]
    assert control == [f"r_{j}" for j in ARM] + ["r_gripper_jaw1_joint", "r_gripper_jaw2_joint"]
    assert urdf.control_joint("r_gripper_jaw2_joint").params["mimic"] == "r_gripper_jaw1_joint"
    assert {s.hardware_params["tf_prefix"] for s in urdf.ros2_control} == {"r_"}
    assert urdf.gazebo_plugins[0].namespace == ""
