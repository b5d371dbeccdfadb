"""A publisher's shape encoder gives the store's bytes exactly, whatever changes in between."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ar4sim.msgs import default_store
from ar4sim.msgs.cdr_template import MAX_RESHAPES, ShapeEncoder

from .strategies import messages

STORE = default_store()
# What the system publishes over and over, and a few types with every kind of field.
TYPES = [
    "sensor_msgs/msg/JointState",
    "control_msgs/msg/DynamicJointState",
    "control_msgs/msg/JointTrajectoryControllerState",
    "tf2_msgs/msg/TFMessage",
    "rosgraph_msgs/msg/Clock",
    "sensor_msgs/msg/CameraInfo",
    "sensor_msgs/msg/Joy",
    "trajectory_msgs/msg/JointTrajectory",
    "visualization_msgs/msg/Marker",
    "std_msgs/msg/String",
]


def _joint_state(names: list[str], positions: list[float], sec: int = 1):
    header = STORE.new("std_msgs/msg/Header", frame_id="w",
                       stamp=STORE.new("builtin_interfaces/msg/Time", sec=sec))
    return STORE.new("sensor_msgs/msg/JointState", header=header, name=names,
                     position=np.array(positions), velocity=np.zeros(len(names)),
                     effort=np.array([]))


def test_numbers_change_fast_and_a_new_shape_is_taken_up() -> None:
    encode = STORE.encoder("sensor_msgs/msg/JointState")
    first = _joint_state(["a", "b"], [0.1, 0.2])
    assert encode(first) == STORE.serialize(first, "sensor_msgs/msg/JointState")
    for step in range(5):  # the publisher's usual life: only numbers change
        msg = _joint_state(["a", "b"], [0.1 * step, -2.0 * step], sec=step)
        assert encode(msg) == STORE.serialize(msg, "sensor_msgs/msg/JointState")
    assert isinstance(encode, ShapeEncoder) and encode.fast == 5 and encode.reshapes == 1
    # A renamed joint, a longer list, plain lists instead of arrays: each still exact.
    for msg in (_joint_state(["a", "c"], [1.0, 2.0]), _joint_state(["a", "b", "c"], [1, 2, 3]),
                STORE.new("sensor_msgs/msg/JointState", name=["x"], position=[0.5])):
        assert encode(msg) == STORE.serialize(msg, "sensor_msgs/msg/JointState")
    assert encode.reshapes == 4


def test_a_type_whose_shape_never_holds_goes_back_to_the_store() -> None:
    encode = STORE.encoder("std_msgs/msg/String")
    for i in range(MAX_RESHAPES + 5):
        msg = STORE.new("std_msgs/msg/String", data="x" * i)
        assert encode(msg) == STORE.serialize(msg, "std_msgs/msg/String")
    assert isinstance(encode, ShapeEncoder) and encode.fast == 0
    assert encode.reshapes == MAX_RESHAPES + 1  # then no more attempts


def test_large_messages_are_left_to_the_store() -> None:
    encode = STORE.encoder("sensor_msgs/msg/Image")
    msg = STORE.new("sensor_msgs/msg/Image", height=240, width=320, encoding="rgb8", step=960,
                    data=np.arange(240 * 960, dtype=np.uint8))
    for _ in range(3):
        assert encode(msg) == STORE.serialize(msg, "sensor_msgs/msg/Image")
    assert isinstance(encode, ShapeEncoder) and encode.fast == 0


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_any_two_messages_in_a_row_encode_as_the_store_does(data: st.DataObject) -> None:
    name = data.draw(st.sampled_from(TYPES))
    encode = STORE.encoder(name)
    for _ in range(3):
        msg = data.draw(messages(STORE, name))
        expected = STORE.serialize(msg, name)
        assert encode(msg) == expected  # a new shape (or the store's)
        assert encode(msg) == expected  # the same shape again: the template's bytes
