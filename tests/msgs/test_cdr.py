"""CDR on the wire: exact bytes, round trips of every control type, and bad payloads refused."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ar4sim.msgs import (
    DeserializationError,
    SerializationError,
    TypeStore,
    UnknownTypeError,
    default_store,
    to_dict,
)

from .strategies import filled, messages

STORE = default_store()
CONTROL_TYPES = [
    name
    for name in STORE.names("msg", derived=True)
    if name.split("/")[0] in ("control_msgs", "controller_manager_msgs")
]
# A sample of the larger planning types, whose nesting is deepest.
PLANNING_TYPES = [
    "moveit_msgs/msg/DisplayTrajectory",
    "moveit_msgs/msg/PlanningScene",
    "moveit_msgs/action/MoveGroup_SendGoal_Request",
    "moveit_msgs/srv/GetPositionIK_Response",
]


@pytest.fixture(scope="module")
def store() -> TypeStore:
    return STORE


def test_string_hi_is_the_bytes_rmw_sends(store: TypeStore) -> None:
    msg = store.new("std_msgs/msg/String", data="hi")
    assert store.serialize(msg, "std_msgs/msg/String").hex() == "0001000003000000686900"


def test_empty_message_carries_one_dummy_byte(store: TypeStore) -> None:
    data = store.serialize(store.new("std_msgs/msg/Empty"), "std_msgs/msg/Empty")
    assert data == bytes.fromhex("0001000000")
    assert store.deserialize(data, "std_msgs/msg/Empty").__msgtype__ == "std_msgs/msg/Empty"
    trigger = store.service("std_srvs/srv/Trigger")
    assert store.serialize(store.new(trigger.request), trigger.request) == data


def test_alignment_counts_from_after_the_header(store: TypeStore) -> None:
    srv = store.service("example_interfaces/srv/AddTwoInts")
    data = store.serialize(store.new(srv.request, a=1, b=-2), srv.request)
    assert data.hex() == "00010000" + "0100000000000000" + "feffffffffffffff"
    # bool then an 8-byte int: seven padding bytes after the bool.
    state = store.new("rcl_interfaces/msg/ParameterValue", type=2, bool_value=True, integer_value=7)
    raw = store.serialize(state, "rcl_interfaces/msg/ParameterValue")
    assert raw[4:20].hex() == "0201" + "000000000000" + "0700000000000000"


def test_returns_bytes(store: TypeStore) -> None:
    data = store.serialize(store.new("std_msgs/msg/String"), "std_msgs/msg/String")
    assert type(data) is bytes


@pytest.mark.parametrize("name", CONTROL_TYPES)
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_control_types_round_trip(store: TypeStore, name: str, data: st.DataObject) -> None:
    msg = data.draw(messages(store, name))
    raw = store.serialize(msg, name)
    assert raw[:4] == b"\x00\x01\x00\x00"
    back = store.deserialize(raw, name)
    assert type(back) is type(msg)
    assert to_dict(back) == to_dict(msg)
    assert store.serialize(back, name) == raw


@pytest.mark.parametrize("name", CONTROL_TYPES + PLANNING_TYPES)
def test_filled_messages_round_trip(store: TypeStore, name: str) -> None:
    msg = filled(store, name)
    raw = store.serialize(msg, name)
    back = store.deserialize(raw, name)
    assert to_dict(back) == to_dict(msg)
    assert to_dict(back) != to_dict(store.new(name)) or not store.fields(name)


def test_control_type_list_is_complete() -> None:
    # The parametrised round trip must cover the action and service parts too.
    assert "control_msgs/action/FollowJointTrajectory_SendGoal_Request" in CONTROL_TYPES
    assert "control_msgs/action/FollowJointTrajectory_FeedbackMessage" in CONTROL_TYPES
    assert "controller_manager_msgs/srv/ListControllers_Response" in CONTROL_TYPES
    assert "controller_manager_msgs/srv/SwitchController_Event" in CONTROL_TYPES
    assert len(CONTROL_TYPES) > 60


def test_deserialized_arrays_are_writable_and_independent(store: TypeStore) -> None:
    name = "sensor_msgs/msg/JointState"
    raw = store.serialize(store.new(name, name=["a"], position=[1.0]), name)
    first, second = store.deserialize(raw, name), store.deserialize(raw, name)
    first.position[0] = 5.0
    assert second.position[0] == 1.0


def test_big_endian_payloads_are_read(store: TypeStore) -> None:
    name = "sensor_msgs/msg/JointState"
    msg = store.new(name, name=["a", "b"], position=[1.5, -2.0], effort=[3.0])
    big = bytes(store._rb.serialize_cdr(msg, name, little_endian=False))  # noqa: SLF001
    assert big[:4] == b"\x00\x00\x00\x00"
    assert to_dict(store.deserialize(big, name)) == to_dict(msg)


def _joint_state(store: TypeStore) -> bytes:
    name = "sensor_msgs/msg/JointState"
    msg = store.new(name, name=["joint_1", "joint_2"], position=[0.25, 0.5], velocity=[1.0, 2.0])
    msg.header.frame_id = "base_link"
    return store.serialize(msg, name)


def test_every_truncation_is_refused(store: TypeStore) -> None:
    raw = _joint_state(store)
    for length in range(len(raw)):
        with pytest.raises(DeserializationError, match="sensor_msgs/msg/JointState"):
            store.deserialize(raw[:length], "sensor_msgs/msg/JointState")


def test_trailing_bytes_beyond_padding_are_refused(store: TypeStore) -> None:
    raw = store.serialize(store.new("std_msgs/msg/String", data="hi"), "std_msgs/msg/String")
    # Up to three bytes of alignment padding may follow the last field.
    assert store.deserialize(raw + b"\x00" * 3, "std_msgs/msg/String").data == "hi"
    with pytest.raises(DeserializationError, match="left over"):
        store.deserialize(raw + b"\x00" * 8, "std_msgs/msg/String")


def test_bad_headers_are_refused(store: TypeStore) -> None:
    for data in (b"", b"\x00", b"\x01\x00\x00\x00hi", b"\x00\x07\x00\x00\x00"):
        with pytest.raises(DeserializationError, match="CDR header"):
            store.deserialize(data, "std_msgs/msg/String")


def test_wrong_lengths_and_bad_text_are_refused(store: TypeStore) -> None:
    with pytest.raises(DeserializationError):
        store.deserialize(bytes.fromhex("00010000ffffff7f6869"), "std_msgs/msg/String")
    with pytest.raises(DeserializationError):
        store.deserialize(bytes.fromhex("0001000003000000ffff00"), "std_msgs/msg/String")
    with pytest.raises(DeserializationError):
        # A sequence count far beyond the payload.
        store.deserialize(
            bytes.fromhex(
                "00010000" + "00000000" + "00000000" + "01000000" + "00" * 4 + "ffffff0f"
            ),
            "sensor_msgs/msg/JointState",
        )


@settings(max_examples=400, deadline=None)
@given(
    name=st.sampled_from(["sensor_msgs/msg/JointState", *CONTROL_TYPES, *PLANNING_TYPES]),
    payload=st.binary(max_size=96),
)
def test_garbage_never_escapes_as_another_error(name: str, payload: bytes) -> None:
    for data in (payload, b"\x00\x01\x00\x00" + payload, b"\x00\x00\x00\x00" + payload):
        try:
            msg = STORE.deserialize(data, name)
        except DeserializationError:
            continue
        assert msg.__msgtype__ == name


@settings(max_examples=100, deadline=None)
@given(name=st.sampled_from(CONTROL_TYPES), cut=st.integers(0, 10_000), flip=st.integers(0, 255))
def test_damaged_real_payloads_never_escape(name: str, cut: int, flip: int) -> None:
    raw = bytearray(STORE.serialize(filled(STORE, name), name))
    index = 4 + cut % max(1, len(raw) - 4)
    if index < len(raw):
        raw[index] ^= flip
    try:
        STORE.deserialize(bytes(raw), name)
    except DeserializationError:
        pass


def test_deserialize_unknown_or_non_message_types(store: TypeStore) -> None:
    with pytest.raises(UnknownTypeError, match="closest known"):
        store.deserialize(b"\x00\x01\x00\x00", "std_msgs/msg/Strin")
    with pytest.raises(UnknownTypeError, match="service"):
        store.deserialize(b"\x00\x01\x00\x00", "std_srvs/srv/Trigger")


def test_serialize_repairs_lists_and_reports_bad_values(store: TypeStore) -> None:
    name = "sensor_msgs/msg/JointState"
    msg = store.new(name, name=["a"])
    msg.position = [1.0, 2.0]
    back = store.deserialize(store.serialize(msg, name), name)
    assert back.position.tolist() == [1.0, 2.0]
    msg.position = ["x"]
    with pytest.raises(SerializationError, match="position"):
        store.serialize(msg, name)
    msg.position = np.zeros(1)
    msg.name = [3]
    with pytest.raises(SerializationError, match=r"field 'name\[0\]' of sensor_msgs.*got int 3"):
        store.serialize(msg, name)
    msg.name = ["a"]
    msg.header.stamp.sec = "soon"
    with pytest.raises(SerializationError, match=r"field 'header.stamp.sec' of builtin_interfaces"):
        store.serialize(msg, name)
    msg.header.stamp.sec = 2**40
    with pytest.raises(SerializationError, match=r"out of range for int32"):
        store.serialize(msg, name)


def test_serialize_refuses_another_type(store: TypeStore) -> None:
    with pytest.raises(SerializationError, match="std_msgs/msg/String.*as sensor_msgs"):
        store.serialize(store.new("std_msgs/msg/String"), "sensor_msgs/msg/JointState")
    with pytest.raises(UnknownTypeError):
        store.serialize(store.new("std_msgs/msg/String"), "std_msgs/msg/Nope")


def test_rosbags_typestore_reads_what_the_store_writes(store: TypeStore) -> None:
    rb = store.rosbags_typestore
    act = store.action("control_msgs/action/FollowJointTrajectory")
    msg = store.new(act.feedback_message)
    msg.feedback.joint_names = ["joint_1"]
    raw = store.serialize(msg, act.feedback_message)
    assert rb.deserialize_cdr(raw, act.feedback_message).feedback.joint_names == ["joint_1"]


def test_bytes_are_unsigned_as_in_ros2(store: TypeStore) -> None:
    # rosbags alone would read these back as int8 (-56).
    name = "std_msgs/msg/Byte"
    raw = store.serialize(store.new(name, data=200), name)
    assert raw == bytes.fromhex("00010000c8")
    assert store.deserialize(raw, name).data == 200
    value = "rcl_interfaces/msg/ParameterValue"
    msg = store.new(value, type=5, byte_array_value=bytes([200, 0, 255]))
    back = store.deserialize(store.serialize(msg, value), value)
    assert back.byte_array_value.dtype == np.uint8
    assert back.byte_array_value.tolist() == [200, 0, 255]
    # The hash still sees byte (octet), not uint8.
    assert store.fields(name) == (("data", (1, ("byte", 0))),)


def test_every_message_type_builds_and_round_trips(store: TypeStore) -> None:
    names = store.names("msg", derived=True)
    assert len(names) > 400
    for name in names:
        for msg in (store.new(name), filled(store, name)):
            back = store.deserialize(store.serialize(msg, name), name)
            assert to_dict(back) == to_dict(msg), name
