"""tf2_ros over the rclpy layer: the buffer's math and errors, and the listener on a live graph."""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

import ar4sim.rclpy as rclpy
import ar4sim.rclpy.tf2_ros as tf2_ros
from ar4sim.rclpy.context import Context
from ar4sim.rclpy.duration import Duration
from ar4sim.rclpy.executors import SingleThreadedExecutor
from ar4sim.rclpy.node import Node
from ar4sim.rclpy.rosidl import interface_class
from ar4sim.rclpy.time import Time

TransformStamped = interface_class("geometry_msgs/msg/TransformStamped")
AUTHORITY = "test"


def rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def matrix(rotation: np.ndarray, translation: tuple[float, float, float]) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = translation
    return out


def stamped(parent: str, child: str, stamp_s: float, T: np.ndarray) -> Any:
    """Return the TransformStamped of `child` in `parent` with 4×4 pose T, stamped stamp_s."""
    msg = TransformStamped()
    msg.header.frame_id = parent
    msg.child_frame_id = child
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(round(stamp_s * 1e9), 10**9)
    t = msg.transform.translation
    t.x, t.y, t.z = (float(v) for v in T[:3, 3])
    w, x, y, z = quat_of(T[:3, :3])
    r = msg.transform.rotation
    r.x, r.y, r.z, r.w = x, y, z, w
    return msg


def quat_of(R: np.ndarray) -> tuple[float, float, float, float]:
    """Return (w, x, y, z) of a rotation matrix (written out here, not taken from the code)."""
    w = math.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, R[2, 1] - R[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])) / 2, R[0, 2] - R[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])) / 2, R[1, 0] - R[0, 1])
    return w, x, y, z


def as_matrix(msg: Any) -> np.ndarray:
    """Return the 4×4 pose of a TransformStamped."""
    r, t = msg.transform.rotation, msg.transform.translation
    x, y, z, w = r.x, r.y, r.z, r.w
    R = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
    return matrix(R, (t.x, t.y, t.z))


def at(seconds: float) -> Time:
    return Time(nanoseconds=round(seconds * 1e9))


def stamp_s(msg: Any) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


T_WORLD_BASE = matrix(rot_z(math.pi / 2), (1.0, 0.0, 0.5))
T_BASE_ARM_10 = matrix(rot_x(0.0), (0.0, 1.0, 0.0))
T_BASE_ARM_12 = matrix(rot_x(math.pi / 2), (0.0, 3.0, 0.0))
T_ARM_TOOL = matrix(rot_z(-math.pi / 4), (0.2, 0.0, 0.0))
T_BASE_CAMERA = matrix(rot_x(math.pi), (0.0, -0.5, 1.0))


@pytest.fixture
def tree() -> tf2_ros.Buffer:
    """world → base (static) → arm (at 10 s and 12 s) → tool (static); base → camera (static)."""
    buffer = tf2_ros.Buffer()
    buffer.set_transform_static(stamped("world", "base", 0, T_WORLD_BASE), AUTHORITY)
    buffer.set_transform(stamped("base", "arm", 10, T_BASE_ARM_10), AUTHORITY)
    buffer.set_transform(stamped("base", "arm", 12, T_BASE_ARM_12), AUTHORITY)
    buffer.set_transform_static(stamped("arm", "tool", 0, T_ARM_TOOL), AUTHORITY)
    buffer.set_transform_static(stamped("base", "camera", 0, T_BASE_CAMERA), AUTHORITY)
    return buffer


def test_a_chain_composes_each_frame_in_its_parent(tree: tf2_ros.Buffer) -> None:
    out = tree.lookup_transform("world", "tool", at(12))
    assert isinstance(out, TransformStamped)
    assert (out.header.frame_id, out.child_frame_id) == ("world", "tool")
    assert stamp_s(out) == 12
    np.testing.assert_allclose(as_matrix(out), T_WORLD_BASE @ T_BASE_ARM_12 @ T_ARM_TOOL,
                               atol=1e-12)


def test_the_reverse_lookup_is_the_inverse(tree: tf2_ros.Buffer) -> None:
    forward = as_matrix(tree.lookup_transform("world", "tool", at(12)))
    backward = as_matrix(tree.lookup_transform("tool", "world", at(12)))
    np.testing.assert_allclose(backward, np.linalg.inv(forward), atol=1e-12)


def test_frames_on_two_branches_meet_at_their_common_parent(tree: tf2_ros.Buffer) -> None:
    out = tree.lookup_transform("camera", "tool", at(10))
    expected = np.linalg.inv(T_BASE_CAMERA) @ T_BASE_ARM_10 @ T_ARM_TOOL
    np.testing.assert_allclose(as_matrix(out), expected, atol=1e-12)


def test_between_stamps_translation_is_linear_and_rotation_slerped(tree: tf2_ros.Buffer) -> None:
    for fraction in (0.25, 0.5):
        out = tree.lookup_transform("base", "arm", at(10 + 2 * fraction))
        assert stamp_s(out) == pytest.approx(10 + 2 * fraction)
        expected = matrix(rot_x(fraction * math.pi / 2), (0.0, 1.0 + 2.0 * fraction, 0.0))
        np.testing.assert_allclose(as_matrix(out), expected, atol=1e-12)


def test_interpolation_turns_the_short_way_whatever_the_quaternions_sign() -> None:
    buffer = tf2_ros.Buffer()
    buffer.set_transform(stamped("a", "b", 1, matrix(rot_z(0.2), (0, 0, 0))), AUTHORITY)
    later = stamped("a", "b", 2, matrix(rot_z(0.6), (0, 0, 0)))
    r = later.transform.rotation
    r.x, r.y, r.z, r.w = -r.x, -r.y, -r.z, -r.w  # the same rotation, written the other way
    buffer.set_transform(later, AUTHORITY)
    out = buffer.lookup_transform("a", "b", at(1.5))
    np.testing.assert_allclose(as_matrix(out), matrix(rot_z(0.4), (0, 0, 0)), atol=1e-12)


def test_time_zero_gives_the_latest_time_every_frame_has(tree: tf2_ros.Buffer) -> None:
    out = tree.lookup_transform("world", "tool", Time())
    assert stamp_s(out) == 12
    np.testing.assert_allclose(as_matrix(out), T_WORLD_BASE @ T_BASE_ARM_12 @ T_ARM_TOOL,
                               atol=1e-12)
    # A second moving frame that stopped earlier holds the common time back.
    tree.set_transform(stamped("arm", "finger", 11, np.eye(4)), AUTHORITY)
    assert stamp_s(tree.lookup_transform("world", "finger", Time())) == 11
    # Only static frames between the two: time 0.
    assert stamp_s(tree.lookup_transform("camera", "world", Time())) == 0


def test_static_frames_hold_at_any_time(tree: tf2_ros.Buffer) -> None:
    for seconds in (0.0, 3.5, 1e6):
        out = tree.lookup_transform("camera", "world", at(seconds))
        assert stamp_s(out) == pytest.approx(seconds)
        np.testing.assert_allclose(
            as_matrix(out), np.linalg.inv(T_WORLD_BASE @ T_BASE_CAMERA), atol=1e-12)


def test_times_outside_the_samples_are_extrapolation_errors(tree: tf2_ros.Buffer) -> None:
    with pytest.raises(tf2_ros.ExtrapolationException) as future:
        tree.lookup_transform("world", "tool", at(13))
    assert str(future.value) == (
        "Lookup would require extrapolation into the future.  Requested time 13.000000 but "
        "the latest data is at time 12.000000, when looking up transform from frame [tool] "
        "to frame [world]"
    )
    with pytest.raises(tf2_ros.ExtrapolationException, match=(
        r"into the past\.  Requested time 9\.500000 but the earliest data is at time "
        r"10\.000000, when looking up transform from frame \[arm\] to frame \[camera\]"
    )):
        tree.lookup_transform("camera", "arm", at(9.5))
    tree.set_transform(stamped("world", "drone", 5, np.eye(4)), AUTHORITY)
    with pytest.raises(tf2_ros.ExtrapolationException, match=(
        r"^Lookup would require extrapolation at time 6\.000000, but only time 5\.000000 is "
        r"in the buffer, when looking up transform from frame \[drone\] to frame \[world\]$"
    )):
        tree.lookup_transform("world", "drone", at(6))


def test_samples_older_than_the_cache_time_are_dropped() -> None:
    buffer = tf2_ros.Buffer(cache_time=Duration(seconds=1))
    for seconds in (10.0, 10.5, 11.0, 11.5):
        buffer.set_transform(
            stamped("odom", "base", seconds, matrix(np.eye(3), (seconds, 0.0, 0.0))), AUTHORITY)
    assert buffer.lookup_transform("odom", "base", at(10.75)).transform.translation.x == (
        pytest.approx(10.75))
    with pytest.raises(tf2_ros.ExtrapolationException, match="earliest data is at time 10.5"):
        buffer.lookup_transform("odom", "base", at(10.25))
    # Data older than the window behind the newest is refused, not stored.
    buffer.set_transform(stamped("odom", "base", 9.0, np.eye(4)), AUTHORITY)
    with pytest.raises(tf2_ros.ExtrapolationException):
        buffer.lookup_transform("odom", "base", at(9.0))


def test_bad_frames_raise_tf2s_errors(tree: tf2_ros.Buffer) -> None:
    with pytest.raises(tf2_ros.LookupException) as missing:
        tree.lookup_transform("world", "nowhere", Time())
    assert str(missing.value) == (
        '"nowhere" passed to lookupTransform argument source_frame does not exist. ')
    with pytest.raises(tf2_ros.InvalidArgumentException, match="cannot be empty"):
        tree.lookup_transform("", "tool", Time())
    with pytest.raises(tf2_ros.InvalidArgumentException, match="cannot start with a '/'"):
        tree.lookup_transform("/world", "tool", Time())
    tree.set_transform_static(stamped("map", "odom", 0, np.eye(4)), AUTHORITY)
    with pytest.raises(tf2_ros.ConnectivityException) as apart:
        tree.lookup_transform("world", "odom", Time())
    assert str(apart.value) == (
        "Could not find a connection between 'world' and 'odom' because they are not part of "
        "the same tree.Tf has two or more unconnected trees.")
    assert issubclass(tf2_ros.ConnectivityException, tf2_ros.TransformException)
    with pytest.raises(TypeError, match="time must be"):
        tree.lookup_transform("world", "tool", 12.0)
    # The same frame twice is the identity, whether or not it exists (as tf2).
    same = tree.lookup_transform("ghost", "ghost", at(4))
    np.testing.assert_allclose(as_matrix(same), np.eye(4))


def test_can_transform_answers_without_raising(tree: tf2_ros.Buffer) -> None:
    assert tree.can_transform("world", "tool", at(11))
    assert not tree.can_transform("world", "tool", at(20))
    ok, why = tree.can_transform("world", "nowhere", Time(), return_debug_tuple=True)
    assert (ok, why) == (False, "canTransform: source_frame nowhere does not exist.")
    assert tree.can_transform_core("tool", "camera", at(11))[0]


def test_invalid_transforms_are_refused(tree: tf2_ros.Buffer) -> None:
    self_loop = stamped("tool", "tool", 12, np.eye(4))
    denormal = stamped("world", "bad", 12, np.eye(4))
    denormal.transform.rotation.w = 2.0
    no_parent = stamped("", "orphan", 12, np.eye(4))
    for msg in (self_loop, denormal, no_parent):
        tree.set_transform(msg, AUTHORITY)
    assert not tree.can_transform("world", "bad", Time())
    assert "orphan" not in tree.all_frames_as_string()
    assert tree.all_frames_as_string().splitlines() == [
        "Frame base exists with parent world.",
        "Frame arm exists with parent base.",
        "Frame tool exists with parent arm.",
        "Frame camera exists with parent base.",
    ]
    assert "arm: \n  parent: 'base'\n  broadcaster: 'test'\n" in tree.all_frames_as_yaml()
    assert tf2_ros.Buffer().all_frames_as_yaml() == "[]"


def test_lookup_full_goes_through_a_fixed_frame() -> None:
    buffer = tf2_ros.Buffer()
    # A robot drives 2 m along x of odom between 1 s and 2 s; its camera sees what it saw.
    for seconds, x in ((1.0, 0.0), (2.0, 2.0)):
        buffer.set_transform(stamped("odom", "base", seconds, matrix(np.eye(3), (x, 0, 0))),
                             AUTHORITY)
    buffer.set_transform_static(stamped("base", "camera", 0, T_BASE_CAMERA), AUTHORITY)
    out = buffer.lookup_transform_full("camera", at(2), "camera", at(1), "odom")
    expected = (np.linalg.inv(matrix(np.eye(3), (2.0, 0, 0)) @ T_BASE_CAMERA)
                @ T_BASE_CAMERA)
    np.testing.assert_allclose(as_matrix(out), expected, atol=1e-12)
    assert buffer.can_transform_full("camera", at(2), "camera", at(1), "odom")
    assert not buffer.can_transform_full("camera", at(3), "camera", at(1), "odom")


def test_waits_end_when_the_transform_comes_or_the_timeout_passes() -> None:
    buffer = tf2_ros.Buffer()
    started = time.monotonic()
    assert not buffer.can_transform("a", "b", Time(), timeout=Duration(seconds=0.2))
    assert 0.2 <= time.monotonic() - started < 1.0
    future = buffer.wait_for_transform_async("a", "b", Time())
    assert not future.done()
    timer = threading.Timer(
        0.1, buffer.set_transform, (stamped("a", "b", 1, np.eye(4)), AUTHORITY))
    timer.start()
    started = time.monotonic()
    out = buffer.lookup_transform("a", "b", Time(), timeout=Duration(seconds=5))
    assert time.monotonic() - started < 2.0
    assert out.child_frame_id == "b"
    assert future.done() and future.result() is True
    timer.join()


# -- on a live graph ------------------------------------------------------------------------------


@pytest.fixture
def context() -> Iterator[Any]:
    ctx = Context()
    rclpy.init(context=ctx)
    try:
        yield ctx
    finally:
        rclpy.shutdown(context=ctx)


def spin_until(executor: SingleThreadedExecutor, done: Any, timeout_s: float = 10.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)


def test_listener_hears_broadcasters_and_a_late_joiner_gets_static_frames(context: Any) -> None:
    talker = Node("tf_talker", context=context)
    static = tf2_ros.StaticTransformBroadcaster(talker)
    # Sent before any listener exists: tf_static is transient local.
    static.sendTransform(stamped("world", "base", 0, T_WORLD_BASE))
    static.sendTransform([stamped("arm", "tool", 0, T_ARM_TOOL)])
    broadcaster = tf2_ros.TransformBroadcaster(talker)
    hearer = Node("tf_hearer", context=context)
    buffer = tf2_ros.Buffer(node=hearer)
    listener = tf2_ros.TransformListener(buffer, hearer)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(hearer)
    executor.add_node(talker)
    try:
        # Until the listener's subscription is matched, a published sample may not reach it.
        def heard() -> bool:
            broadcaster.sendTransform(stamped("base", "arm", 12, T_BASE_ARM_12))
            return bool(buffer.can_transform("world", "tool", Time()))

        spin_until(executor, heard)
        out = buffer.lookup_transform("world", "tool", Time())
        np.testing.assert_allclose(
            as_matrix(out), T_WORLD_BASE @ T_BASE_ARM_12 @ T_ARM_TOOL, atol=1e-9)
        listener.unregister()
    finally:
        executor.shutdown()
        talker.destroy_node()
        hearer.destroy_node()


def test_a_remapped_namespace_gets_its_own_tree(context: Any) -> None:
    remaps = ["--ros-args", "-r", "/tf:=tf", "-r", "/tf_static:=tf_static"]
    left_talker = Node("talker", namespace="left", cli_args=remaps, context=context)
    left_hearer = Node("hearer", namespace="left", cli_args=remaps, context=context)
    root_hearer = Node("root_hearer", context=context)
    left_buffer, root_buffer = tf2_ros.Buffer(), tf2_ros.Buffer()
    tf2_ros.TransformListener(left_buffer, left_hearer, spin_thread=True)
    tf2_ros.TransformListener(root_buffer, root_hearer, spin_thread=True)
    static = tf2_ros.StaticTransformBroadcaster(left_talker)
    try:
        assert static.pub_tf.topic_name == "/left/tf_static"
        static.sendTransform(stamped("left_base", "left_link", 0, T_ARM_TOOL))
        assert left_buffer.can_transform("left_base", "left_link", Time(),
                                         timeout=Duration(seconds=10))
        assert not root_buffer.can_transform("left_base", "left_link", Time(),
                                             timeout=Duration(seconds=0.3))
    finally:
        for node in (left_talker, left_hearer, root_hearer):
            node.destroy_node()
