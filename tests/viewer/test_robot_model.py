"""What the viewer draws of a robot, and the poses it looks up through tf."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.urdf import parse_urdf
from ar4sim.msgs import default_store
from ar4sim.viewer.arm_commands import claimed_joints, controller_of, move_duration_s
from ar4sim.viewer.errors import ViewerError
from ar4sim.viewer.graph_feed import ControllerRow, model_for, namespace_of
from ar4sim.viewer.robot_visuals import robot_visuals
from ar4sim.viewer.tf_buffer import TfBuffer

from .arms_rig import ar4_urdf


def test_the_ar4_is_drawn_in_yellow_with_its_movable_joints() -> None:
    visuals = robot_visuals(ar4_urdf("/left"))
    assert visuals.root == "world" and visuals.end_effector == "ee_link"
    shapes = [s for shapes in visuals.links.values() for s in shapes]
    assert {s.kind for s in shapes} == {"box", "cylinder"}
    assert all(s.rgba == (1.0, 1.0, 0.0, 1.0) for s in shapes)
    names = [j.name for j in visuals.joints]
    # The mimicking jaw follows the other one: no slider of its own.
    assert names == [f"joint_{i}" for i in range(1, 7)] + ["gripper_jaw1_joint"]
    joint_1 = visuals.joint("joint_1")
    assert joint_1 is not None and joint_1.lower == pytest.approx(-2.96706, abs=1e-4)


def test_a_bad_description_says_where() -> None:
    with pytest.raises(ViewerError, match="cannot draw the robot of /left/robot_description"):
        robot_visuals("<robot name='x'><link name='a'/><joint/></robot>",
                      "/left/robot_description")


def _tf_message(tree: KinematicTree, urdf: str, q: dict[str, float]) -> object:
    store = default_store()
    model = parse_urdf(urdf)
    poses = tree.forward(q)
    transforms = []
    for joint in model.joints.values():
        T = np.linalg.inv(poses[joint.parent]) @ poses[joint.child]
        from ar4sim.sim.pose import quat_from_matrix

        w, x, y, z = quat_from_matrix(T[:3, :3])
        transforms.append(store.new(
            "geometry_msgs/msg/TransformStamped",
            header=store.new("std_msgs/msg/Header", frame_id=joint.parent),
            child_frame_id="/" + joint.child if joint.name == "joint_3" else joint.child,
            transform=store.new(
                "geometry_msgs/msg/Transform",
                translation=store.new("geometry_msgs/msg/Vector3", x=T[0, 3], y=T[1, 3],
                                      z=T[2, 3]),
                rotation=store.new("geometry_msgs/msg/Quaternion", x=x, y=y, z=z, w=w)),
        ))
    return store.new("tf2_msgs/msg/TFMessage", transforms=transforms)


def test_tf_lookups_match_forward_kinematics() -> None:
    urdf = ar4_urdf("/left")
    tree = KinematicTree(parse_urdf(urdf))
    q = {"joint_1": 0.4, "joint_2": -0.3, "joint_3": 0.2, "joint_5": 1.0}
    buffer = TfBuffer()
    buffer.add_message(_tf_message(tree, urdf, q))
    for link in ("base_link", "link_3", "ee_link", "gripper_jaw2_link"):
        looked_up = buffer.lookup("world", link)
        assert looked_up is not None
        np.testing.assert_allclose(looked_up, tree.forward(q)[link], atol=1e-9)
    assert buffer.lookup("world", "nowhere") is None
    buffer.set("a", "b", np.eye(4))
    buffer.set("b", "a", np.eye(4))  # a loop never hangs a lookup
    assert buffer.lookup("world", "a") is None


def test_namespaces_models_and_controllers_are_matched_by_name() -> None:
    assert namespace_of("/left/robot_description") == "/left"
    assert namespace_of("/robot_description") == ""
    models = ["ground_plane", "left_arm", "right_arm"]
    assert model_for("/left", models) == "left_arm"
    assert model_for("/right", models) == "right_arm"
    assert model_for("/middle", models) is None and model_for("", models) is None
    rows = (ControllerRow("jtc", "active", "joint_trajectory_controller/JointTrajectoryController",
                          ("joint_1/position", "joint_1/velocity", "joint_2/position")),)
    assert controller_of(rows, "JointTrajectoryController", "x") == "jtc"
    assert controller_of(rows, "GripperActionController", "gripper_controller") == \
        "gripper_controller"
    assert claimed_joints(rows, "jtc") == ["joint_1", "joint_2"]
    assert move_duration_s([0.0, 0.0], [1.0, -0.1]) == pytest.approx(2.0)
    assert move_duration_s([0.0], [0.01]) == pytest.approx(0.3)
