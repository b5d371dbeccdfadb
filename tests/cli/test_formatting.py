"""The text the graph verbs print, checked on real rosbags messages without a graph."""

from __future__ import annotations

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from ar4sim.cli import _graph
from ar4sim.cli.topic import RateMeter, format_rate


@pytest.fixture(scope="module")
def types():  # type: ignore[no-untyped-def]
    return get_typestore(Stores.ROS2_JAZZY).types


def _joint_state(types, n: int, name: str = "j"):  # type: ignore[no-untyped-def]
    time = types["builtin_interfaces/msg/Time"](sec=3, nanosec=4)
    header = types["std_msgs/msg/Header"](stamp=time, frame_id="base")
    return types["sensor_msgs/msg/JointState"](
        header=header,
        name=[name],
        position=np.arange(n, dtype=np.float64),
        velocity=np.array([], dtype=np.float64),
        effort=np.array([], dtype=np.float64),
    )


def test_yaml_keeps_field_order_and_nesting(types) -> None:  # type: ignore[no-untyped-def]
    text = _graph.message_to_yaml(_joint_state(types, 2), 128)
    assert text == (
        "header:\n  stamp:\n    sec: 3\n    nanosec: 4\n  frame_id: base\nname:\n- j\n"
        "position:\n- 0.0\n- 1.0\nvelocity: []\neffort: []\n"
    )


def test_long_arrays_and_strings_are_cut_as_ros2_does(types) -> None:  # type: ignore[no-untyped-def]
    msg = _joint_state(types, 200, name="x" * 130)
    cut = _graph.to_plain(msg, 128)
    assert len(cut["position"]) == 129 and cut["position"][-1] == "..."
    assert cut["name"] == ["x" * 128 + "..."]
    full = _graph.to_plain(msg, None)
    assert len(full["position"]) == 200 and full["name"] == ["x" * 130]


def test_repr_reads_like_rclpy(types) -> None:  # type: ignore[no-untyped-def]
    msg = types["std_msgs/msg/String"](data="hi")
    assert _graph.message_repr(msg) == "std_msgs.msg.String(data='hi')"
    js = _graph.message_repr(_joint_state(types, 2))
    assert js.startswith(
        "sensor_msgs.msg.JointState(header=std_msgs.msg.Header(stamp=builtin_interfaces.msg.Time("
        "sec=3, nanosec=4), frame_id='base'), name=['j'], position=[0.0, 1.0], velocity=[]"
    )


def test_select_field_walks_and_names_the_valid_fields(types) -> None:  # type: ignore[no-untyped-def]
    msg = _joint_state(types, 1)
    assert _graph.select_field(msg, ["header", "frame_id"], "header.frame_id") == "base"
    with pytest.raises(_graph.UsageError, match="has no field 'nope'; its fields: stamp, frame_id"):
        _graph.select_field(msg, ["header", "nope"], "header.nope")
    with pytest.raises(_graph.UsageError, match="is not a message"):
        _graph.select_field(msg, ["header", "frame_id", "x"], "header.frame_id.x")


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("{data: hi", "not valid YAML at line 1"),
        ("[1, 2]", "must be a YAML mapping"),
        ("hello", "must be a YAML mapping"),
    ],
)
def test_malformed_values_say_what_is_wrong(text: str, problem: str) -> None:
    with pytest.raises(_graph.UsageError, match=problem) as info:
        _graph.parse_values(text, "VALUES")
    assert info.value.exit_code == 2


def test_values_parse_to_a_mapping() -> None:
    assert _graph.parse_values("{data: hi}", "VALUES") == {"data": "hi"}
    assert _graph.parse_values("", "VALUES") == {}


@pytest.mark.parametrize(
    ("name", "expected"), [("chatter", "/chatter"), ("/left/joint_states", "/left/joint_states")]
)
def test_names_are_made_absolute(name: str, expected: str) -> None:
    assert _graph.absolute_name(name) == expected


@pytest.mark.parametrize("name", ["", "/", "/a b", "/1abc", "/a//b", "/a/"])
def test_bad_names_are_usage_errors(name: str) -> None:
    with pytest.raises(_graph.UsageError, match="invalid topic name"):
        _graph.absolute_name(name)


def test_rate_meter_reports_the_rate_once_a_second() -> None:
    meter = RateMeter(window_size=100)
    reports = []
    for i in range(31):  # 3 s of messages at 10 Hz, 1 ms of jitter on every other one
        meter.add(i * 100_000_000 + (1_000_000 if i % 2 else 0))
        report = meter.due()
        if report is not None:
            reports.append(report)
    assert len(reports) == 2
    rate, min_s, max_s, std_s, window = reports[-1]
    # 21 intervals (11 of 101 ms, 10 of 99 ms) since the first message, as ros2 counts them.
    assert rate == pytest.approx(1e9 / ((11 * 101 + 10 * 99) * 1e6 / 21))
    assert (min_s, max_s) == (pytest.approx(0.099), pytest.approx(0.101))
    assert std_s == pytest.approx(0.001, rel=1e-2)
    assert window == 21
    assert format_rate(*reports[-1]) == (
        "average rate: 9.995\n\tmin: 0.099s max: 0.101s std dev: 0.00100s window: 21"
    )


def test_rate_meter_window_keeps_the_newest_intervals() -> None:
    meter = RateMeter(window_size=3)
    for t in (0, 10, 20, 30, 1030):
        meter.add(t)
    assert meter.stats()[4] == 3
    assert meter.stats()[2] == pytest.approx(1000 * 1e-9)


def test_pub_expands_header_auto_and_stamp_now() -> None:
    from ar4sim.cli.topic import expand_stamps
    from ar4sim.msgs import default_store

    store = default_store()
    values = {"header": "auto", "points": []}
    assert expand_stamps(store, "trajectory_msgs/msg/JointTrajectory", values) == [
        ["header", "stamp"]
    ]
    assert values["header"] == {}
    nested = {"header": {"stamp": "now", "frame_id": "base"}}
    assert expand_stamps(store, "sensor_msgs/msg/JointState", nested) == [["header", "stamp"]]
    assert nested == {"header": {"stamp": {}, "frame_id": "base"}}


def test_echo_summaries_and_flow_style(types) -> None:  # type: ignore[no-untyped-def]
    msg = _joint_state(types, 3)
    summary = _graph.message_to_yaml(msg, 128, no_arr=True)
    assert "position: '<sequence type: double, length: 3>'" in summary
    flow = _graph.message_to_yaml(msg, 128, flow_style=True)
    assert flow.startswith("{header: {stamp: {sec: 3, nanosec: 4}, frame_id: base}, name: [j]")
    assert _graph.message_to_yaml(np.arange(3.0), 2) == "- 0.0\n- 1.0\n- '...'\n"


def test_csv_flattens_fields_in_order(types) -> None:  # type: ignore[no-untyped-def]
    msg = _joint_state(types, 3)
    assert _graph.message_to_csv(msg) == "3,4,base,j,0.0,1.0,2.0,,"
    assert _graph.message_to_csv(msg, 2) == "3,4,ba...,j,0.0,1.0,...,,"
