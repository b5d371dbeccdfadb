"""The interface-package finder: modules made on demand, the same classes, errors, removal."""

from __future__ import annotations

import importlib
import pickle
import sys
from collections.abc import Iterator

import pytest

from ar4sim.rclpy.rosidl import (
    InterfaceFinder,
    install_interface_finder,
    interface_class,
    remove_interface_finder,
)

# Interface packages whose modules these tests import; none may be left behind.
_PACKAGES = ("sensor_msgs", "std_srvs", "control_msgs", "std_msgs", "geometry_msgs", "shape_msgs")


def _ours() -> list[str]:
    return [n for n in sys.modules if n.split(".")[0] in _PACKAGES]


@pytest.fixture(autouse=True)
def _no_interface_modules() -> Iterator[None]:
    """Set aside interface modules other tests imported, so each test starts with none."""
    kept = {name: sys.modules.pop(name) for name in _ours()}
    try:
        yield
    finally:
        sys.modules.update(kept)


@pytest.fixture
def finder() -> Iterator[InterfaceFinder]:
    installed = install_interface_finder()
    try:
        yield installed
    finally:
        remove_interface_finder(installed)


def test_from_import_gives_the_same_class(finder: InterfaceFinder) -> None:
    assert sys.meta_path[0] is finder
    from sensor_msgs.msg import JointState
    from std_srvs.srv import SetBool, SetBool_Request

    assert JointState is interface_class("sensor_msgs/msg/JointState")
    assert SetBool is interface_class("std_srvs/srv/SetBool")
    assert SetBool_Request is SetBool.Request
    import sensor_msgs.msg._joint_state as module

    assert module.JointState is JointState
    assert module.Metaclass_JointState is type(JointState)


def test_action_module_holds_rosidl_s_members(finder: InterfaceFinder) -> None:
    from control_msgs.action import FollowJointTrajectory

    module = importlib.import_module("control_msgs.action._follow_joint_trajectory")
    names = {n for n in vars(module) if not n.startswith("__")}
    base = "FollowJointTrajectory"
    assert {base, f"{base}_Goal", f"{base}_SendGoal", f"{base}_SendGoal_Request",
            f"{base}_FeedbackMessage", f"Metaclass_{base}"} <= names
    assert module.FollowJointTrajectory is FollowJointTrajectory
    # An action package exports its actions only, as rosidl's __init__ does.
    listed = dir(importlib.import_module("control_msgs.action"))
    assert {base, "GripperCommand"} <= set(listed)
    assert f"{base}_Goal" not in listed


def test_classes_are_made_on_first_use_and_listed(finder: InterfaceFinder) -> None:
    import sensor_msgs.msg

    made = {n for n in vars(sensor_msgs.msg) if not n.startswith("__")}
    assert made == set()
    from sensor_msgs.msg import Imu  # noqa: F401

    made = {n for n in vars(sensor_msgs.msg) if not n.startswith("__")}
    assert made == {"Imu"}
    listed = dir(sensor_msgs.msg)
    assert {"JointState", "Image", "CameraInfo", "Imu"} <= set(listed)
    assert "SetBool" not in listed
    import std_srvs.srv

    assert {"SetBool", "SetBool_Request", "SetBool_Response", "SetBool_Event"} <= set(
        dir(std_srvs.srv)
    )


def test_unknown_names_say_what_is_close(finder: InterfaceFinder) -> None:
    with pytest.raises(ImportError, match="cannot import name 'JointStat' from 'sensor_msgs.msg'"
                       "; closest: JointState") as caught:
        from sensor_msgs.msg import JointStat  # type: ignore[attr-defined]  # noqa: F401
    assert caught.value.name == "sensor_msgs.msg"
    import sensor_msgs.msg

    with pytest.raises(AttributeError, match="has no attribute 'Imus'; closest: Imu"):
        sensor_msgs.msg.Imus  # noqa: B018
    with pytest.raises(ModuleNotFoundError, match="No module named 'sensor_msgs.action'"):
        importlib.import_module("sensor_msgs.action")  # the package has no actions
    with pytest.raises(ModuleNotFoundError, match="No module named 'no_such_msgs'"):
        importlib.import_module("no_such_msgs")
    assert finder.find_spec("numpy") is None  # left to the normal import system


def test_pickle_finds_classes_through_their_modules(finder: InterfaceFinder) -> None:
    from geometry_msgs.msg import Pose

    pose = Pose()
    pose.position.x = 1.5
    assert pickle.loads(pickle.dumps(pose)) == pose


def test_removal_forgets_the_modules_but_not_the_classes() -> None:
    installed = install_interface_finder()
    from shape_msgs.msg import SolidPrimitive

    assert "shape_msgs.msg" in sys.modules
    remove_interface_finder(installed)
    assert installed not in sys.meta_path
    assert _ours() == []
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("shape_msgs.msg")
    again = install_interface_finder()
    try:
        from shape_msgs.msg import SolidPrimitive as Again

        assert Again is SolidPrimitive
    finally:
        remove_interface_finder(again)
    assert _ours() == []
