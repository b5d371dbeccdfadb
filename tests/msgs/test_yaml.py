"""YAML text of messages as ros2 topic echo prints it, and messages filled from ros2 pub text."""

from __future__ import annotations

import numpy as np
import pytest
import yaml as pyyaml
from hypothesis import given, settings
from hypothesis import strategies as st

from ar4sim.msgs import FieldError, TypeStore, default_store, fill_message, to_dict, to_yaml

from .strategies import messages


@pytest.fixture(scope="module")
def store() -> TypeStore:
    return default_store()


def test_joint_state_prints_like_ros2_topic_echo(store: TypeStore) -> None:
    msg = store.new(
        "sensor_msgs/msg/JointState",
        name=["joint_1", "joint_2"],
        position=[0.5, -1.25],
        velocity=[1e-05, 3.0],
    )
    msg.header.stamp.sec = 12
    msg.header.frame_id = "base_link"
    assert to_yaml(msg) == (
        "header:\n"
        "  stamp:\n"
        "    sec: 12\n"
        "    nanosec: 0\n"
        "  frame_id: base_link\n"
        "name:\n"
        "- joint_1\n"
        "- joint_2\n"
        "position:\n"
        "- 0.5\n"
        "- -1.25\n"
        "velocity:\n"
        "- 1.0e-05\n"
        "- 3.0\n"
        "effort: []\n"
    )
    assert to_yaml(msg, flow_style=True) == (
        "{header: {stamp: {sec: 12, nanosec: 0}, frame_id: base_link}, name: [joint_1, joint_2],"
        " position: [0.5, -1.25], velocity: [1.0e-05, 3.0], effort: []}\n"
    )


def test_empty_messages_and_quoted_strings(store: TypeStore) -> None:
    assert to_yaml(store.new("std_msgs/msg/Empty")) == "{}\n"
    assert to_yaml(store.new("std_msgs/msg/String")) == "data: ''\n"
    assert to_yaml(store.new("std_msgs/msg/String", data="yes")) == "data: 'yes'\n"
    assert to_yaml(store.new("std_msgs/msg/String", data="héllo")) == "data: héllo\n"


def test_sequences_of_messages_nest(store: TypeStore) -> None:
    msg = store.new(
        "controller_manager_msgs/srv/ListControllers_Response",
        controller=[
            store.new(
                "controller_manager_msgs/msg/ControllerState",
                name="joint_state_broadcaster",
                state="active",
                update_rate=100,
            )
        ],
    )
    text = to_yaml(msg)
    assert text.startswith(
        "controller:\n- name: joint_state_broadcaster\n  state: active\n  type: ''\n"
    )
    assert "  update_rate: 100\n" in text
    assert "  chain_connections: []\n" in text


def test_truncation_follows_ros2(store: TypeStore) -> None:
    msg = store.new("std_msgs/msg/Float64MultiArray", data=list(range(5)))
    text = to_yaml(msg, truncate_length=2)
    assert "data:\n- 0.0\n- 1.0\n- '...'\n" in text
    assert to_yaml(store.new("std_msgs/msg/String", data="abcdef"), truncate_length=3) == (
        "data: abc...\n"
    )
    long = store.new("std_msgs/msg/Float64MultiArray", data=np.arange(200.0))
    assert to_yaml(long).count("\n- ") == 128 + 1
    assert to_yaml(long, truncate_length=None).count("\n- ") == 200


def test_no_arr_and_no_str_summaries(store: TypeStore) -> None:
    msg = store.new("sensor_msgs/msg/JointState", name=["a", "b"], position=[1.0])
    text = to_yaml(msg, no_arr=True)
    assert "name: '<sequence type: string, length: 2>'\n" in text
    assert "position: '<sequence type: double, length: 1>'\n" in text
    info = store.new("service_msgs/msg/ServiceEventInfo")
    assert "client_gid: '<array type: uint8[16]>'" in to_yaml(info, no_arr=True)
    assert to_yaml(store.new("std_msgs/msg/String", data="abc"), no_str=True) == (
        "data: '<string length: <3>>'\n"
    )


def test_to_dict_gives_plain_python(store: TypeStore) -> None:
    msg = store.new("sensor_msgs/msg/JointState", name=["a"], position=[0.5])
    data = to_dict(msg)
    assert data["position"] == [0.5] and type(data["position"][0]) is float
    assert data["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}
    assert list(data) == ["header", "name", "position", "velocity", "effort"]


@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_yaml_text_fills_back_to_the_same_message(data: st.DataObject) -> None:
    store = default_store()
    name = data.draw(
        st.sampled_from(
            [
                "sensor_msgs/msg/JointState",
                "control_msgs/msg/JointTrajectoryControllerState",
                "controller_manager_msgs/msg/HardwareComponentState",
                "control_msgs/action/FollowJointTrajectory_Goal",
            ]
        )
    )
    msg = data.draw(messages(store, name, printable=True))
    text = to_yaml(msg, truncate_length=None)
    assert to_dict(fill_message(store, name, text)) == to_dict(msg)
    assert to_dict(fill_message(store, name, pyyaml.safe_load(text))) == to_dict(msg)


def test_fill_message_reads_ros2_pub_syntax(store: TypeStore) -> None:
    assert fill_message(store, "std_msgs/String", "{data: hi}").data == "hi"
    goal = fill_message(
        store,
        "control_msgs/action/FollowJointTrajectory_Goal",
        "{trajectory: {joint_names: [a], points: [{positions: [0.5], time_from_start: {sec: 3}}]}}",
    )
    point = goal.trajectory.points[0]
    assert goal.trajectory.joint_names == ["a"]
    assert point.__msgtype__ == "trajectory_msgs/msg/JointTrajectoryPoint"
    assert point.positions.dtype == np.float64 and point.positions.tolist() == [0.5]
    assert (point.time_from_start.sec, point.time_from_start.nanosec) == (3, 0)
    # Missing fields keep their defaults, and ints are fine for floats.
    pose = fill_message(store, "geometry_msgs/msg/Pose", {"position": {"x": 1}})
    assert pose.position.x == 1.0 and type(pose.position.x) is float
    assert pose.orientation.w == 1.0
    assert fill_message(store, "std_msgs/msg/Empty", "").__msgtype__ == "std_msgs/msg/Empty"
    assert fill_message(store, "std_msgs/msg/String", None).data == ""
    # ros2 topic pub turns a number given for a string into text.
    assert fill_message(store, "std_msgs/msg/String", "{data: 5}").data == "5"
    assert fill_message(store, "std_msgs/msg/Int32", "{data: 3.0}").data == 3
    # YAML 1.1 would read these as strings.
    assert fill_message(store, "std_msgs/msg/Float64", "{data: 1e-3}").data == 0.001
    assert fill_message(store, "std_msgs/msg/Float64", "{data: -2E+2}").data == -200.0
    with pytest.raises(FieldError, match="got str '1,5'"):
        fill_message(store, "std_msgs/msg/Float64", "{data: '1,5'}")
    gid = fill_message(store, "service_msgs/msg/ServiceEventInfo", {"client_gid": list(range(16))})
    assert gid.client_gid.dtype == np.uint8 and gid.client_gid[15] == 15


@pytest.mark.parametrize(
    ("name", "values", "message"),
    [
        (
            "std_msgs/msg/String",
            "{dat: hi}",
            "field 'dat' of std_msgs/msg/String: no such field; valid fields: data",
        ),
        (
            "geometry_msgs/msg/Pose",
            {"position": {"w": 1.0}},
            "field 'position.w' of geometry_msgs/msg/Point: no such field; valid fields: x, y, z",
        ),
        (
            "geometry_msgs/msg/Point",
            "{x: hello}",
            "field 'x' of geometry_msgs/msg/Point: expected float64 (a number), got str 'hello'",
        ),
        (
            "std_msgs/msg/Int8",
            "{data: 300}",
            "field 'data' of std_msgs/msg/Int8: 300 is out of range for int8 [-128, 127]",
        ),
        (
            "std_msgs/msg/UInt32",
            "{data: -1}",
            "out of range for uint32 [0, 4294967295]",
        ),
        ("std_msgs/msg/Bool", "{data: 1}", "expected bool (true or false), got int 1"),
        ("std_msgs/msg/Int32", "{data: 1.5}", "expected int32 (an integer), got float 1.5"),
        ("std_msgs/msg/Float32", "{data: 1e39}", "1e+39 is out of range for float32"),
        (
            "control_msgs/action/FollowJointTrajectory_Goal",
            "{trajectory: {points: [{positions: [0.1, x]}]}}",
            "field 'trajectory.points[0].positions[1]' of trajectory_msgs/msg/JointTrajectoryPoint",
        ),
        (
            "control_msgs/action/FollowJointTrajectory_Goal",
            "{trajectory: {points: [5]}}",
            "field 'trajectory.points[0]' of trajectory_msgs/msg/JointTrajectoryPoint: "
            "expected a mapping",
        ),
        (
            "sensor_msgs/msg/JointState",
            "{name: a}",
            "field 'name' of sensor_msgs/msg/JointState: expected a list, got str 'a'",
        ),
        (
            "service_msgs/msg/ServiceEventInfo",
            {"client_gid": [1, 2]},
            "expected exactly 16 items, got 2",
        ),
        ("std_msgs/msg/String", "[1, 2]", "expected a mapping of field names to values"),
        ("std_msgs/msg/String", "{data: [", "not valid YAML"),
    ],
)
def test_fill_message_errors_name_the_field(
    store: TypeStore, name: str, values: object, message: str
) -> None:
    with pytest.raises(FieldError) as err:
        fill_message(store, name, values)  # type: ignore[arg-type]
    assert message in str(err.value)


def test_fill_message_error_carries_path_and_type(store: TypeStore) -> None:
    with pytest.raises(FieldError) as err:
        fill_message(store, "sensor_msgs/msg/JointState", {"header": {"stamp": {"secs": 1}}})
    assert err.value.path == "header.stamp.secs"
    assert err.value.type_name == "builtin_interfaces/msg/Time"
    assert "valid fields: sec, nanosec" in str(err.value)


def test_non_messages_are_refused() -> None:
    from ar4sim.msgs import NotAMessageError

    with pytest.raises(NotAMessageError, match="expected a message"):
        to_yaml(5)
    with pytest.raises(NotAMessageError):
        to_dict({"data": "hi"})


def test_bytes_print_as_characters_like_rclpy(store: TypeStore) -> None:
    assert to_yaml(store.new("std_msgs/msg/Byte", data=65)) == "data: A\n"
    msg = store.new("std_msgs/msg/ByteMultiArray", data=[104, 105])
    assert "data:\n- h\n- i\n" in to_yaml(msg)
    assert fill_message(store, "std_msgs/msg/Byte", "{data: 200}").data == 200
    assert fill_message(store, "std_msgs/msg/Byte", "{data: A}").data == 65
    with pytest.raises(FieldError, match=r"256 is out of range for byte \[0, 255\]"):
        fill_message(store, "std_msgs/msg/Byte", "{data: 256}")


JSON_LIKE = st.recursive(
    st.none()
    | st.booleans()
    | st.integers()
    | st.floats()
    | st.text(max_size=5)
    | st.binary(max_size=3),
    lambda children: (
        st.lists(children, max_size=3)
        | st.dictionaries(st.sampled_from(["x", "data", "header", "name", "points", "a"]), children)
    ),
    max_leaves=12,
)


@settings(max_examples=300, deadline=None)
@given(
    name=st.sampled_from(
        [
            "std_msgs/msg/String",
            "geometry_msgs/msg/Pose",
            "sensor_msgs/msg/JointState",
            "trajectory_msgs/msg/JointTrajectory",
            "service_msgs/msg/ServiceEventInfo",
        ]
    ),
    values=JSON_LIKE,
)
def test_any_values_give_a_message_or_a_field_error(name: str, values: object) -> None:
    store = default_store()
    try:
        msg = fill_message(store, name, values)  # type: ignore[arg-type]
    except FieldError:
        return
    # What was accepted must also go on the wire.
    store.serialize(msg, name)


@settings(max_examples=200, deadline=None)
@given(text=st.text(max_size=40))
def test_any_text_gives_a_message_or_a_field_error(text: str) -> None:
    store = default_store()
    try:
        fill_message(store, "geometry_msgs/msg/Point", text)
    except FieldError:
        pass
