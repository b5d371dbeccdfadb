"""Parameter files: ROS 2 YAML layout, rcl's value typing, errors with line, patterns, merging."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ar4sim.graph.errors import GraphError
from ar4sim.graph.param_files import (
    ParamFileError,
    load_params_file,
    merge_sources,
    node_pattern_matches,
    parameters_for_node,
    params_from_dict,
    parse_params_yaml,
    parse_yaml_value,
    scalar_value,
)

CONTROLLERS = """\
/**:
  ros__parameters:
    use_sim_time: true

left:
  controller_manager:
    ros__parameters:
      update_rate: 100
      joint_trajectory_controller:
        type: joint_trajectory_controller/JointTrajectoryController

/left/joint_trajectory_controller:
  ros__parameters:
    joints: [joint_1, joint_2, joint_3]
    constraints:
      stopped_velocity_tolerance: 0.01
      joint_1: {trajectory: 0.1, goal: 0.05}

/**/gripper_controller:
  ros__parameters:
    action_monitor_rate: 20.0
"""


def test_layout_flattening_and_node_patterns() -> None:
    params = parse_params_yaml(CONTROLLERS, "controllers.yaml")
    assert list(params) == [
        "/**",
        "/left/controller_manager",
        "/left/joint_trajectory_controller",
        "/**/gripper_controller",
    ]
    assert params["/**"] == {"use_sim_time": True}
    assert params["/left/controller_manager"] == {
        "update_rate": 100,
        "joint_trajectory_controller.type": "joint_trajectory_controller/JointTrajectoryController",
    }
    assert params["/left/joint_trajectory_controller"] == {
        "joints": ["joint_1", "joint_2", "joint_3"],
        "constraints.stopped_velocity_tolerance": 0.01,
        "constraints.joint_1.trajectory": 0.1,
        "constraints.joint_1.goal": 0.05,
    }


def test_several_nodes_under_one_namespace() -> None:
    text = """
right:
  rsp: {ros__parameters: {publish_frequency: 30.0}}
  jsb:
    ros__parameters: {use_local_topics: false}
"""
    params = parse_params_yaml(text)
    assert params == {
        "/right/rsp": {"publish_frequency": 30.0},
        "/right/jsb": {"use_local_topics": False},
    }


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("true", True), ("Yes", True), ("y", True), ("ON", True),
        ("false", False), ("no", False), ("N", False), ("Off", False),
        ("3", 3), ("-7", -7), ("+4", 4), ("010", 8), ("0x1F", 31), ("0", 0),
        ("3.0", 3.0), ("1e3", 1000.0), (".5", 0.5), ("08", 8.0), ("-.inf", -math.inf),
        (".INF", math.inf), ("inf", math.inf), ("9223372036854775808", 9223372036854775808.0),
        ("hello", "hello"), ("1e999", "1e999"), ("0x", "0x"), ("~", "~"), ("null", "null"),
        ("TRUE1", "TRUE1"), ("1.2.3", "1.2.3"),
    ],
)  # fmt: skip
def test_plain_scalars_are_typed_as_rcl_types_them(text: str, value: object) -> None:
    got = scalar_value(text)
    assert type(got) is type(value)
    assert got == value


def test_nan_and_quoted_and_tagged_scalars() -> None:
    assert math.isnan(float(scalar_value(".nan")))
    assert scalar_value("3", quoted=True) == "3"
    text = "n:\n  ros__parameters:\n    a: '3'\n    b: \"yes\"\n    c: !!str 4\n"
    params = parse_params_yaml(text)
    assert params["/n"] == {"a": "3", "b": "yes", "c": "4"}


def test_arrays_of_each_type() -> None:
    params = parse_params_yaml(
        "n:\n  ros__parameters:\n    b: [true, no]\n    i: [1, 2]\n    d: [1.5, 2.0]\n"
        "    s: [a, 'b']\n    block:\n      - x\n      - z\n"
    )["/n"]
    assert params == {
        "b": [True, False],
        "i": [1, 2],
        "d": [1.5, 2.0],
        "s": ["a", "b"],
        "block": ["x", "z"],
    }


@pytest.mark.parametrize(
    ("text", "line", "says"),
    [
        ("n:\n  ros__parameters:\n    a: 1\n    b: [1, 2.5]\n", 4,
         "parameter 'b': sequence should be of same type; the first element is integer, "
         "value '2.5' is double"),
        ("n:\n  ros__parameters:\n    s: [x, true]\n", 3, "value 'true' is bool"),
        ("n:\n  ros__parameters:\n    e: []\n", 3, "an empty sequence has no element type"),
        ("n:\n  ros__parameters:\n    e:\n", 3, "no value for parameter 'e'"),
        ("n:\n  ros__parameters:\n    m: [{a: 1}]\n", 3, "found a mapping"),
        ("n:\n  ros__parameters:\n    m: [[1]]\n", 3, "found a sequence"),
        ("ros__parameters:\n  a: 1\n", 1, "there are no node names before ros__parameters"),
        ("node:\n  use_sim_time: true\n", 2,
         "expected a mapping of node names under 'node/use_sim_time', found 'true'"),
        ("n:\n  ros__parameters: 5\n", 2, "'ros__parameters' of '/n' must be a mapping"),
        ("9lives:\n  ros__parameters: {a: 1}\n", 2,
         "node name of '/9lives': node name must not start with a number"),
        ("/a//b:\n  ros__parameters: {a: 1}\n", 2, "contains repeated forward slash"),
        ("a: &anchor\n  ros__parameters: {x: 1}\nb: *anchor\n", 3, "aliases are not supported"),
        ("n:\n  ros__parameters:\n    a: [1, 2\n", 4, "not valid YAML"),
        ("just_a_string\n", 1, "expected a mapping of node names at the top of the file"),
        ("- a\n- b\n", 1, "at the top of the file, found a sequence"),
        ("n: {x: {y: {}}}\n", 1, "no 'ros__parameters' found"),
    ],
)  # fmt: skip
def test_bad_files_name_file_line_and_problem(text: str, line: int, says: str) -> None:
    with pytest.raises(ParamFileError) as caught:
        parse_params_yaml(text, "bad.yaml")
    assert caught.value.source == "bad.yaml"
    assert caught.value.line == line
    assert says in caught.value.problem
    assert str(caught.value).startswith(f"bad.yaml:{line}: ")
    assert isinstance(caught.value, GraphError)


def test_load_from_disk_and_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text(CONTROLLERS)
    assert load_params_file(path)["/**"] == {"use_sim_time": True}
    with pytest.raises(ParamFileError, match="cannot read the parameter file") as caught:
        load_params_file(tmp_path / "absent.yaml")
    assert "absent.yaml" in str(caught.value)


def test_empty_file_has_no_nodes() -> None:
    assert parse_params_yaml("") == {}


def test_params_from_dict_uses_the_same_rules() -> None:
    source = params_from_dict({"/**": {"ros__parameters": {"a": {"b": 1}, "s": "true"}}})
    assert source == {"/**": {"a.b": 1, "s": "true"}}
    with pytest.raises(ParamFileError, match="sequence should be of same type"):
        params_from_dict({"n": {"ros__parameters": {"x": [1, "a"]}}})


def test_command_line_values() -> None:
    assert parse_yaml_value("[1, 2]", "a", "-p a:=[1, 2]") == [1, 2]
    assert parse_yaml_value("hello world", "a", "-p") == "hello world"
    assert parse_yaml_value("'3'", "a", "-p") == "3"
    assert parse_yaml_value("3.0", "a", "-p") == 3.0
    with pytest.raises(ParamFileError, match="is a mapping"):
        parse_yaml_value("{a: 1}", "a", "-p")
    with pytest.raises(ParamFileError, match="no value after ':='"):
        parse_yaml_value("", "a", "-p")


@pytest.mark.parametrize(
    ("pattern", "node", "matches"),
    [
        ("/**", "/talker", True),
        ("/**", "/left/arm/talker", True),
        ("/*", "/talker", True),
        ("/*", "/left/talker", False),
        ("/left/*", "/left/jtc", True),
        ("/left/*", "/right/jtc", False),
        ("/**/jtc", "/jtc", True),
        ("/**/jtc", "/right/arm/jtc", True),
        ("/**/jtc", "/right/jtc2", False),
        ("/*/jtc", "/left/jtc", True),
        ("/*/jtc", "/jtc", False),
        ("/left/jtc", "/left/jtc", True),
        ("left/jtc", "/left/jtc", True),
        ("/left/jtc", "/left/jtc/x", False),
    ],
)
def test_node_patterns(pattern: str, node: str, matches: bool) -> None:
    assert node_pattern_matches(pattern, node) is matches


def test_later_files_win_for_the_same_pattern() -> None:
    first = parse_params_yaml("/**:\n  ros__parameters: {rate: 10, keep: 1}\n")
    second = parse_params_yaml("/**:\n  ros__parameters: {rate: 20}\n")
    assert parameters_for_node([first, second], "/n") == {"rate": 20, "keep": 1}


def test_a_later_wildcard_beats_an_earlier_exact_name() -> None:
    exact = parse_params_yaml("/left/jtc:\n  ros__parameters: {rate: 1}\n")
    wildcard = parse_params_yaml("/**:\n  ros__parameters: {rate: 2}\n")
    assert parameters_for_node([exact, wildcard], "/left/jtc") == {"rate": 2}
    assert parameters_for_node([wildcard, exact], "/left/jtc") == {"rate": 1}


def test_a_pattern_keeps_its_first_position_across_files_as_in_rcl() -> None:
    # rcl merges every file into one table: '/**' keeps the slot it got in the first file, so
    # the node's own section (after it) still wins over a '/**' that a later file repeats.
    first = parse_params_yaml(
        "/**:\n  ros__parameters: {rate: 1}\n/n:\n  ros__parameters: {rate: 2}\n"
    )
    later = parse_params_yaml("/**:\n  ros__parameters: {rate: 3, extra: true}\n")
    assert list(merge_sources([first, later])) == ["/**", "/n"]
    assert parameters_for_node([first, later], "/n") == {"rate": 2, "extra": True}
    assert parameters_for_node([first, later], "/other") == {"rate": 3, "extra": True}


def test_unmatched_node_gets_nothing() -> None:
    params = parse_params_yaml(CONTROLLERS)
    assert parameters_for_node([params], "/right/joint_trajectory_controller") == {
        "use_sim_time": True
    }
    assert parameters_for_node([params], "/right/gripper_controller") == {
        "use_sim_time": True,
        "action_monitor_rate": 20.0,
    }


# Strings that neither YAML nor rcl would read as anything but a string.
SAFE_STRINGS = st.from_regex(r"s_[a-z0-9_]{0,8}", fullmatch=True)
VALUES = st.one_of(
    st.booleans(),
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
    st.floats(allow_nan=False, allow_infinity=False),
    SAFE_STRINGS,
    st.lists(st.integers(min_value=-1000, max_value=1000), min_size=1, max_size=4),
    st.lists(SAFE_STRINGS, min_size=1, max_size=4),
)
NAMES = st.from_regex(r"[a-z][a-z0-9_]{0,6}", fullmatch=True)


@settings(max_examples=60, deadline=None)
@given(params=st.dictionaries(NAMES, VALUES, min_size=1, max_size=6))
def test_values_written_by_yaml_come_back_unchanged(params: dict[str, object]) -> None:
    source = params_from_dict({"/**": {"ros__parameters": {"group": params}}})
    assert source == {"/**": {f"group.{k}": v for k, v in params.items()}}
