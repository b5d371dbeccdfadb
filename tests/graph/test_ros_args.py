"""ROS arguments: blocks, flags, rules, typed -p values, unparsed argv, errors naming the flag."""

from __future__ import annotations

from pathlib import Path

import pytest

from ar4sim.graph.errors import GraphError
from ar4sim.graph.names import InvalidNameError, RemapKind
from ar4sim.graph.ros_args import (
    ParameterRule,
    ParamsFileRule,
    RosArgsError,
    parameter_overrides,
    parse_ros_args,
    remove_ros_args,
    resolve_node,
)


def test_launch_style_argv() -> None:
    argv = [
        "/usr/bin/robot_state_publisher",
        "--ros-args",
        "-r", "__node:=robot_state_publisher",
        "-r", "__ns:=/left",
        "-p", "use_sim_time:=true",
        "-r", "/tf:=tf",
        "-r", "/tf_static:=tf_static",
    ]  # fmt: skip
    args = parse_ros_args(argv)
    assert args.node_name == "robot_state_publisher"
    assert args.namespace == "/left"
    assert args.parameters == {"use_sim_time": True}
    assert [(r.match, r.replacement) for r in args.remaps if r.match] == [
        ("/tf", "tf"),
        ("/tf_static", "tf_static"),
    ]
    assert args.unparsed == ["/usr/bin/robot_state_publisher"]


@pytest.mark.parametrize(
    ("rule", "value"),
    [
        ("flag:=true", True),
        ("count:=3", 3),
        ("rate:=3.0", 3.0),
        ("ids:=[1,2]", [1, 2]),
        ("gains:=[0.5, 1.0]", [0.5, 1.0]),
        ("joints:=[joint_1, joint_2]", ["joint_1", "joint_2"]),
        ("name:=hello", "hello"),
        ("quoted:='3'", "3"),
        ("phrase:=hello world", "hello world"),
        ("url:=http://x:80", "http://x:80"),
        ("nested.name:=1", 1),
        ("with/slash.x:=1", 1),
    ],
)
def test_param_values_are_yaml_typed(rule: str, value: object) -> None:
    args = parse_ros_args(["--ros-args", "-p", rule])
    (name,) = args.parameters
    assert name == rule.split(":=", 1)[0]
    assert type(args.parameters[name]) is type(value)
    assert args.parameters[name] == value


def test_node_targeted_param() -> None:
    args = parse_ros_args(["--ros-args", "-p", "talker:rate:=5", "--param", "x:=1"])
    assert args.node_parameters == {"talker": {"rate": 5}}
    assert args.parameters == {"x": 1}
    assert args.overrides == [ParameterRule("rate", 5, "talker"), ParameterRule("x", 1)]
    assert args.parameter_overrides("/talker") == {"rate": 5, "x": 1}
    assert args.parameter_overrides("/listener") == {"x": 1}


def test_several_blocks_and_unparsed_keeps_order() -> None:
    argv = [
        "prog", "a", "--ros-args", "-r", "x:=y", "--", "b", "--ros-args", "--log-level",
        "debug", "--", "c", "--", "d", "--ros-args", "-e", "/enc",
    ]  # fmt: skip
    args = parse_ros_args(argv)
    assert args.unparsed == ["prog", "a", "b", "c", "--", "d"]
    assert args.log_level == "debug"
    assert args.enclave == "/enc"
    assert len(args.remaps) == 1
    assert remove_ros_args(argv) == args.unparsed


def test_repeated_ros_args_flag_inside_a_block_is_ignored() -> None:
    args = parse_ros_args(["--ros-args", "--ros-args", "-p", "a:=1"])
    assert args.parameters == {"a": 1}
    assert args.unparsed == []


def test_log_levels_and_switches() -> None:
    args = parse_ros_args(
        [
            "--ros-args",
            "--log-level", "WARN",
            "--log-level", "rclcpp.node:=Debug",
            "--disable-stdout-logs",
            "--enable-rosout-logs",
            "--log-file-name", "my_log",
            "--log-config-file", "conf.cfg",
        ]
    )  # fmt: skip
    assert args.log_level == "warn"
    assert args.logger_levels == {"rclcpp.node": "debug"}
    assert args.log_switches == {"stdout-logs": False, "rosout-logs": True}
    assert (args.log_file_name, args.log_config_file) == ("my_log", "conf.cfg")


def test_deprecated_remap_outside_a_block_is_taken_like_rcl() -> None:
    args = parse_ros_args(["prog", "__node:=renamed", "input.txt", "not a rule:=x"])
    assert args.node_name == "renamed"
    assert args.deprecated_remaps == ["__node:=renamed"]
    assert args.unparsed == ["prog", "input.txt", "not a rule:=x"]


def test_params_files_are_read_with_the_argument(tmp_path: Path) -> None:
    path = tmp_path / "cm.yaml"
    path.write_text(
        "/**:\n  ros__parameters:\n    use_sim_time: true\n"
        "left:\n  controller_manager:\n    ros__parameters:\n      update_rate: 100\n"
    )
    args = parse_ros_args(["--ros-args", "--params-file", str(path), "-p", "update_rate:=50"])
    assert args.params_files == [str(path)]
    assert isinstance(args.overrides[0], ParamsFileRule)
    # The -p rule is a '/**' entry: '/**' was first seen in the file, so it keeps that slot and
    # the node's own section, later in the file, still wins, as in rcl.
    assert args.parameter_overrides("/left/controller_manager") == {
        "use_sim_time": True,
        "update_rate": 100,
    }
    assert args.parameter_overrides("/right/controller_manager") == {
        "use_sim_time": True,
        "update_rate": 50,
    }


def test_param_before_file_is_overwritten_by_the_file(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("/**:\n  ros__parameters:\n    rate: 7\n")
    args = parse_ros_args(["--ros-args", "-p", "rate:=1", "--params-file", str(path)])
    assert args.parameter_overrides("/n") == {"rate": 7}
    args = parse_ros_args(["--ros-args", "--params-file", str(path), "-p", "rate:=1"])
    assert args.parameter_overrides("/n") == {"rate": 1}


def test_global_then_local_then_constructor_overrides() -> None:
    global_args = parse_ros_args(["--ros-args", "-p", "a:=1", "-p", "b:=1"])
    local_args = parse_ros_args(["--ros-args", "-p", "b:=2"])
    assert parameter_overrides("/n", [global_args, local_args]) == {"a": 1, "b": 2}
    assert parameter_overrides(
        "/n", [global_args, local_args], {"/**": {"a": 9}}
    ) == {"a": 9, "b": 2}


def test_node_specific_name_and_namespace_rules() -> None:
    args = parse_ros_args(
        ["--ros-args", "-r", "talker:__node:=speaker", "-r", "speaker:__ns:=/left"]
    )
    assert args.node_name is None and args.namespace is None
    assert args.remapped_node_name("talker") == "speaker"
    assert args.remapped_node_name("listener") == "listener"
    assert args.remapped_namespace("/", "speaker") == "/left"
    assert args.remaps[0].kind is RemapKind.NODE_NAME


@pytest.mark.parametrize(
    ("argv", "argument", "says"),
    [
        (["--ros-args", "--bogus"], "--bogus", "unknown ROS argument; known flags: -r/--remap"),
        (["--ros-args", "-x", "1"], "-x", "unknown ROS argument"),
        (["--ros-args", "-r"], "-r", "the flag is the last argument; it needs a value"),
        (["--ros-args", "-p", "a:=1", "--params-file"], "--params-file", "needs a value"),
        (["--ros-args", "-r", "chatter"], "-r chatter", "expected '/' or ':='"),
        (["--ros-args", "-r", "a:=b:=c"], "-r a:=b:=c", "invalid remap rule"),
        (["--ros-args", "-p", "novalue"], "novalue", "expected '.' or ':='"),
        (["--ros-args", "-p", ":=3"], ":=3", "expected a parameter name at index 0"),
        (["--ros-args", "-p", "a..b:=3"], "a..b:=3", "expected a parameter name at index 2"),
        (["--ros-args", "-p", "*:=3"], "*:=3", "wildcard '*' is not implemented"),
        (["--ros-args", "-p", "a:={b: 1}"], "a:={b: 1}", "is a mapping"),
        (["--ros-args", "-p", "a:=[1, x]"], "a:=[1, x]", "sequence should be of same type"),
        (["--ros-args", "-p", "a:="], "a:=", "no value after ':='"),
        (["--ros-args", "--log-level", "loud"], "loud", "'loud' is not a log level; valid: "),
        (["--ros-args", "--log-level", ":=info"], ":=info", "logger name before ':=' is empty"),
    ],
)
def test_errors_name_the_argument(argv: list[str], argument: str, says: str) -> None:
    with pytest.raises(RosArgsError) as caught:
        parse_ros_args(argv)
    assert caught.value.argument == argument
    assert says in str(caught.value)
    assert isinstance(caught.value, GraphError)


def test_bad_params_file_error_names_file(tmp_path: Path) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text("n:\n  ros__parameters:\n    a: [1, 2.0]\n")
    with pytest.raises(RosArgsError) as caught:
        parse_ros_args(["--ros-args", "--params-file", str(path)])
    assert f"{path}:3" in str(caught.value)
    assert "sequence should be of same type" in str(caught.value)
    with pytest.raises(RosArgsError, match="cannot read the parameter file"):
        parse_ros_args(["--ros-args", "--params-file", str(tmp_path / "missing.yaml")])


def test_resolve_node_like_rcl_node_init() -> None:
    local = parse_ros_args(["--ros-args", "-r", "__ns:=/left", "-r", "/tf:=tf", "-r", "x:=a"])
    global_args = parse_ros_args(["--ros-args", "-r", "__node:=rsp", "-r", "x:=b", "-r", "y:=c"])
    node = resolve_node("robot_state_publisher", "", local, global_args)
    assert (node.name, node.namespace) == ("rsp", "/left")
    assert node.fully_qualified_name == "/left/rsp"
    assert node.resolve_topic("/tf") == "/left/tf"
    assert node.resolve_topic("x") == "/left/a"  # the node's own rule before the global one
    assert node.resolve_topic("y") == "/left/c"
    assert node.resolve_service("~/get_parameters") == "/left/rsp/get_parameters"
    assert resolve_node("talker", "ns").namespace == "/ns"
    with pytest.raises(InvalidNameError, match="node 'my-node'"):
        resolve_node("my-node", "/")
    with pytest.raises(InvalidNameError, match="in node '/left/rsp'"):
        node.resolve_topic("bad topic")
