"""A node takes its identity and parameters from `--ros-args`, as rcl gives them."""

import pytest

from ar4sim.graph import Context, Node


def test_ros_args_rename_remap_and_set_parameters(ctx: Context, tmp_path) -> None:
    params = tmp_path / "params.yaml"
    params.write_text(
        "/arm/renamed:\n  ros__parameters:\n    rate: 50.0\n    joints: [j1, j2]\n"
        "/**:\n  ros__parameters:\n    frame: base_link\n"
    )
    node = Node(
        ctx,
        "original",
        cli_args=[
            "--ros-args",
            "-r", "__node:=renamed",
            "-r", "__ns:=/arm",
            "-r", "chatter:=/remapped/chatter",
            "-p", "rate:=100.0",
            "--params-file", str(params),
        ],
    )  # fmt: skip
    assert node.get_fully_qualified_name() == "/arm/renamed"
    assert (node.get_name(), node.get_namespace()) == ("renamed", "/arm")
    assert node.get_logger().name == "arm.renamed"
    assert node.declare_parameter("rate", 1.0).value == 50.0  # the file comes after -p
    assert list(node.declare_parameter("joints", ["x"]).value) == ["j1", "j2"]
    assert node.declare_parameter("frame", "world").value == "base_link"
    assert node.declare_parameter("untouched", 3).value == 3
    pub = node.create_publisher("std_msgs/msg/String", "chatter", 10)
    assert pub.topic_name == "/remapped/chatter"
    assert node.create_publisher("std_msgs/msg/String", "~/status", 1).topic_name == (
        "/arm/renamed/status"
    )
    assert ctx.graph.wait_for(
        lambda g: ("/remapped/chatter", ["std_msgs/msg/String"]) in g.topic_names_and_types(), 2.0
    )
    assert ("renamed", "/arm") in ctx.graph.node_names_and_namespaces()
    assert ("/remapped/chatter", ["std_msgs/msg/String"]) in (
        ctx.graph.publisher_names_and_types_by_node("renamed", "/arm")
    )


def test_global_arguments_of_the_context_apply_to_every_node(tmp_path) -> None:
    with Context(args=["--ros-args", "-p", "use_sim_time:=true", "-r", "/tf:=/left/tf"]) as ctx:
        a = Node(ctx, "a")
        b = Node(ctx, "b", cli_args=["--ros-args", "-p", "use_sim_time:=false"])
        assert a.get_parameter("use_sim_time").value is True
        assert b.get_parameter("use_sim_time").value is False  # the node's own come last
        assert a.create_publisher("tf2_msgs/msg/TFMessage", "/tf", 10).topic_name == "/left/tf"


def test_bad_ros_arguments_are_clear_errors(ctx: Context) -> None:
    from ar4sim.graph.ros_args import RosArgsError

    with pytest.raises(RosArgsError, match="'novalue'.*valid forms: 'name:=value'"):
        Node(ctx, "n", cli_args=["--ros-args", "-p", "novalue"])
    with pytest.raises(Exception, match="node name"):
        Node(ctx, "bad name")
    assert ctx.nodes() == []


def test_parameter_callbacks_and_services(ctx: Context) -> None:
    from ar4sim.graph import Parameter, SetResult

    node = Node(ctx, "tunable")
    node.declare_parameter("gain", 1.0)

    def only_positive(params: list[Parameter]) -> SetResult:
        ok = all(p.value > 0 for p in params if p.name == "gain")
        return SetResult(successful=ok, reason="" if ok else "gain must be > 0")

    node.add_on_set_parameters_callback(only_positive)
    assert node.set_parameters([Parameter("gain", 2.5)])[0].successful
    refused = node.set_parameters([Parameter("gain", -1.0)])[0]
    assert not refused.successful and "gain must be > 0" in refused.reason
    assert node.get_parameter("gain").value == 2.5
    services = dict(ctx.graph.service_names_and_types_by_node("tunable", "/"))
    assert services["/tunable/set_parameters"] == ["rcl_interfaces/srv/SetParameters"]
