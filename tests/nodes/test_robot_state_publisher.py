"""robot_state_publisher on the graph: tf from joint states, latched tf_static and description."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.urdf import parse_urdf
from ar4sim.description.xacro import process_xacro
from ar4sim.graph import Context, Node, Parameter, SingleThreadedExecutor, qos_profile_latched
from ar4sim.nodes.registry import RunContext
from ar4sim.nodes.robot_state_publisher import node as rsp_node
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.pose import quat_to_matrix


@pytest.fixture(scope="module")
def urdf() -> str:
    path = get_package_share_directory("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro"
    return process_xacro(path, {"ar_model": "mk2", "namespace": "/left",
                                "simulation_controllers": "c.yaml"})


@pytest.fixture
def context() -> Iterator[Context]:
    ctx = Context()
    yield ctx
    ctx.close()


def _spin_until(node: Node, done: Callable[[], bool], timeout_s: float = 5.0) -> bool:
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + timeout_s
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_s=0.05)
    executor.shutdown()
    return done()


def _start(context: Context, argv: list[str]) -> tuple[RunContext, threading.Thread, list[int]]:
    run = RunContext(argv=argv, graph=context)
    code: list[int] = []
    thread = threading.Thread(target=lambda: code.append(rsp_node.main(run)), daemon=True)
    thread.start()
    return run, thread, code


def _matrix(t: Any) -> np.ndarray:
    r, p = t.transform.rotation, t.transform.translation
    m = np.eye(4)
    m[:3, :3] = quat_to_matrix(np.array([r.w, r.x, r.y, r.z]))
    m[:3, 3] = [p.x, p.y, p.z]
    return m


def _params_file(tmp_path: Path, urdf: str) -> str:
    path = tmp_path / "rsp.yaml"
    path.write_text(yaml.safe_dump(
        {"/**": {"ros__parameters": {"robot_description": urdf, "frame_prefix": "left/"}}}))
    return str(path)


def test_tf_from_joint_states_matches_forward_kinematics(
    context: Context, urdf: str, tmp_path: Path
) -> None:
    run, thread, code = _start(context, ["--ros-args", "-r", "__ns:=/left", "-r", "/tf:=tf",
                                         "-r", "/tf_static:=tf_static", "-p",
                                         "frame_prefix:=left/"])
    probe = Node(context, "probe")
    statics: list[Any] = []
    moving: list[Any] = []
    descriptions: list[str] = []
    probe.create_subscription("tf2_msgs/msg/TFMessage", "/left/tf_static",
                              lambda m: statics.append(m), qos_profile_latched)
    probe.create_subscription("tf2_msgs/msg/TFMessage", "/left/tf", lambda m: moving.append(m), 10)
    probe.create_subscription("std_msgs/msg/String", "/left/robot_description",
                              lambda m: descriptions.append(m.data), qos_profile_latched)
    try:
        # Without a robot_description the node refuses to start.
        thread.join(timeout=10)
        assert code == [1]
        # The URDF goes in the way launch passes it: in a parameter file.
        run, thread, code = _start(context, ["--ros-args", "-r", "__ns:=/left", "-r", "/tf:=tf",
                                             "-r", "/tf_static:=tf_static", "--params-file",
                                             _params_file(tmp_path, urdf)])
        assert _spin_until(probe, lambda: bool(statics) and bool(descriptions), 10)
        assert descriptions[0] == urdf
        static_pairs = {(t.header.frame_id, t.child_frame_id) for t in statics[0].transforms}
        assert ("left/world", "left/base_link") in static_pairs
        assert ("left/link_6", "left/ee_link") in static_pairs
        joints = Node(context, "joints")
        pub = joints.create_publisher("sensor_msgs/msg/JointState", "/left/joint_states", 10)
        q = {"joint_1": 0.3, "joint_2": -0.4, "joint_3": 0.5, "joint_4": 1.0, "joint_5": -0.7,
             "joint_6": 0.2, "gripper_jaw1_joint": 0.008}
        msg = context.store.new("sensor_msgs/msg/JointState")
        msg.header.stamp.sec = 12
        msg.name = list(q)
        msg.position = np.array(list(q.values()))
        for _ in range(20):
            pub.publish(msg)
            if _spin_until(probe, lambda: bool(moving), 0.2):
                break
        assert moving
        tf = moving[0]
        assert all(t.header.stamp.sec == 12 for t in tf.transforms)
        frames = {t.child_frame_id: t for t in [*statics[0].transforms, *tf.transforms]}
        # jaw2 mimics jaw1, so it is there although the joint state does not name it.
        assert "left/gripper_jaw2_link" in frames
        model = parse_urdf(urdf)
        expected = KinematicTree(model).forward(q)
        poses: dict[str, np.ndarray] = {"left/world": np.eye(4)}

        def pose(frame: str) -> np.ndarray:
            if frame not in poses:
                t = frames[frame]
                poses[frame] = pose(t.header.frame_id) @ _matrix(t)
            return poses[frame]

        for link, T in expected.items():
            np.testing.assert_allclose(pose("left/" + link), T, atol=1e-9, err_msg=link)
        # A second state with the same stamp is rate-limited away; a zero stamp never publishes.
        count = len(moving)
        pub.publish(msg)
        msg.header.stamp.sec = 0
        pub.publish(msg)
        _spin_until(probe, lambda: len(moving) > count, 0.5)
        assert len(moving) == count
    finally:
        run.shutdown.set()
        thread.join(timeout=10)
    assert code == [0]


def test_a_bad_new_description_is_refused(context: Context, urdf: str, tmp_path: Path) -> None:
    rsp = rsp_node.RobotStatePublisher(
        context, ["--ros-args", "--params-file", _params_file(tmp_path, urdf)])
    try:
        result = rsp.node.set_parameters([Parameter("robot_description", "<robot name='x'>")])
        assert not result[0].successful
        assert "does not parse" in result[0].reason
        assert rsp.node.get_parameter("robot_description").value == urdf
    finally:
        rsp.node.destroy_node()


def test_urdf_file_argument_stands_in_for_an_empty_description(
    context: Context, urdf: str, tmp_path: Path
) -> None:
    path = tmp_path / "ar4.urdf"
    path.write_text(urdf)
    rsp = rsp_node.RobotStatePublisher(context, [str(path)])
    try:
        assert rsp.node.get_parameter("robot_description").value == urdf
        assert rsp.transforms.model.name == "mk2"
    finally:
        rsp.node.destroy_node()
    with pytest.raises(rsp_node.RobotStatePublisherError, match="cannot be read"):
        rsp_node.RobotStatePublisher(context, [str(tmp_path / "absent.urdf")])
    with pytest.raises(rsp_node.RobotStatePublisherError, match="robot_description is empty"):
        rsp_node.RobotStatePublisher(context, [])
