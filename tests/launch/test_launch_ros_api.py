"""launch_ros's API beyond Node: composition, ROS-time timers, scoped parameters, utilities."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from ar4sim.graph import Context, SingleThreadedExecutor
from ar4sim.graph import Node as GraphNode
from ar4sim.launch.actions import OpaqueFunction, Shutdown, TimerAction
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.launch_ros.actions import (
    ComposableNodeContainer,
    LoadComposableNodes,
    PushROSNamespace,
    RosTimer,
    SetParameter,
    SetParametersFromFile,
    SetUseSimTime,
)
from ar4sim.launch.launch_ros.actions.load_composable_nodes import (
    get_composable_node_load_request,
)
from ar4sim.launch.launch_ros.descriptions import ComposableNode, Parameter, ParameterValue
from ar4sim.launch.launch_ros.substitutions import Parameter as ParameterSubstitution
from ar4sim.launch.launch_ros.utilities import (
    evaluate_parameters,
    get_node_name_count,
    normalize_parameters,
    prefix_namespace,
)
from ar4sim.launch.substitutions import LaunchConfiguration, TextSubstitution

Runner = Callable[..., tuple[int, str]]


def _wait_for(predicate: Callable[[], bool], timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return predicate()


def test_container_loads_registered_executables_and_refuses_cpp_plugins(
    run_launch: Runner,
) -> None:
    """A talker and a listener composed into one container talk; a C++ class is refused."""
    heard: list[str] = []
    listed: dict[str, Any] = {}
    context = Context()
    probe = GraphNode(context, "composition_probe")
    probe.create_subscription(
        "std_msgs/msg/String", "/lab/news", lambda msg: heard.append(msg.data), 10
    )
    list_nodes = probe.create_client(
        "composition_interfaces/srv/ListNodes", "/lab/box/_container/list_nodes"
    )
    executor = SingleThreadedExecutor()
    executor.add_node(probe)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()

    def ask(launch_context: LaunchContext) -> None:
        def query() -> None:
            if _wait_for(lambda: len(heard) >= 2, 10.0):
                request = context.store.new("composition_interfaces/srv/ListNodes_Request")
                response = list_nodes.call(request, 5.0)
                listed["names"] = list(response.full_node_names)
                listed["ids"] = list(response.unique_ids)
            listed["counts"] = {
                name: get_node_name_count(launch_context, name)
                for name in ("/lab/box", "/lab/talker_a", "/lab/ear")
            }

        threading.Thread(target=query, daemon=True).start()

    container = ComposableNodeContainer(
        package="rclcpp_components",
        executable="component_container",
        name="box",
        namespace="lab",
        output="screen",
        composable_node_descriptions=[
            ComposableNode(
                package="demo_nodes",
                plugin="talker",
                name="talker_a",
                namespace="lab",
                parameters=[{"period_s": 0.05}],
                remappings=[("chatter", "news")],
            ),
        ],
    )
    loader = LoadComposableNodes(
        target_container="/lab/box",
        composable_node_descriptions=[
            ComposableNode(
                package="demo_nodes",
                plugin="demo_nodes::listener",
                name="ear",
                namespace="lab",
                remappings=[("chatter", "news")],
            ),
            ComposableNode(package="composition", plugin="composition::Talker", name="cpp"),
        ],
    )
    try:
        code, out = run_launch(
            container,
            loader,
            OpaqueFunction(function=ask),
            TimerAction(period=2.0, actions=[Shutdown(reason="test over")]),
        )
    finally:
        executor.shutdown()
        spinner.join()
        probe.destroy_node()
        context.close()
    assert code == 0, out
    assert len(heard) >= 2 and heard[0].startswith("Hello World: "), out
    assert sorted(listed["names"]) == ["/lab/ear", "/lab/talker_a"], out
    assert len(set(listed["ids"])) == 2
    assert listed["counts"] == {"/lab/box": 1, "/lab/talker_a": 1, "/lab/ear": 1}
    assert "Failed to load node 'cpp' of type 'composition::Talker'" in out
    assert "not C++ component classes" in out and "demo_nodes" in out


def test_ros_timer_counts_sim_time_once_use_sim_time_is_set(run_launch: Runner) -> None:
    """A 100 s RosTimer fires after 0.5 s of wall time when /clock runs 200 times faster."""
    fired: list[float] = []
    context = Context()
    clock = GraphNode(context, "sim_clock")
    publisher = clock.create_publisher("rosgraph_msgs/msg/Clock", "/clock", 10)
    stop = threading.Event()

    def tick() -> None:
        sim_s = 0
        while not stop.wait(0.05):
            sim_s += 10
            msg = context.store.new("rosgraph_msgs/msg/Clock")
            msg.clock.sec = sim_s
            publisher.publish(msg)

    started = time.monotonic()
    thread = threading.Thread(target=tick, daemon=True)
    thread.start()
    try:
        code, out = run_launch(
            # Set after the timer starts: the timer follows the clock it is on from then on.
            RosTimer(
                period=LaunchConfiguration("wait_s"),
                actions=[
                    OpaqueFunction(function=lambda ctx: fired.append(time.monotonic())),
                    Shutdown(reason="timer fired"),
                ],
            ),
            SetUseSimTime(True),
            TimerAction(period=8.0, actions=[Shutdown(reason="timer never fired")]),
            arguments=[("wait_s", "100")],
        )
    finally:
        stop.set()
        thread.join()
        clock.destroy_node()
        context.close()
    assert code == 0, out
    assert fired, out
    assert fired[0] - started < 3.0, out
    assert "timer never fired" not in out


def test_ros_timer_on_host_time_and_bad_period(run_launch: Runner) -> None:
    fired: list[float] = []
    started = time.monotonic()
    code, out = run_launch(
        RosTimer(period=0.3, actions=[OpaqueFunction(function=lambda c: fired.append(1.0))]),
    )
    assert code == 0, out
    assert fired and time.monotonic() - started >= 0.3
    code, out = run_launch(RosTimer(period=-1.0, actions=[]))
    assert code != 0
    assert "ROSTimer period must be > 0 s, got -1.0" in out


def test_scoped_parameters_reach_the_load_request(tmp_path: Path) -> None:
    """SetParameter, SetParametersFromFile and a pushed namespace apply inside their group."""
    params = tmp_path / "params.yaml"
    params.write_text(
        "/**:\n  ros__parameters:\n    rate: 10\n"
        "/outer/cam:\n  ros__parameters:\n    exposure: 0.5\n"
        "/other:\n  ros__parameters:\n    ignored: true\n",
        encoding="utf-8",
    )
    context = LaunchContext()
    description = ComposableNode(
        package="demo_nodes",
        plugin="talker",
        name="cam",
        parameters=[{"mode": "fast", "gains": [1, 2.5]}, Parameter("level", "3", value_type=int)],
    )
    context._push_locals()
    context._push_launch_configurations()
    PushROSNamespace("outer").execute(context)
    SetParameter("use_sim_time", True).execute(context)
    SetParametersFromFile(str(params)).execute(context)
    assert ParameterSubstitution("use_sim_time").perform(context) == "True"
    request = get_composable_node_load_request(description, context)
    context._pop_launch_configurations()
    context._pop_locals()
    values = {p.name: p.value for p in request.parameters}
    assert request.node_namespace == "/outer"
    assert values["use_sim_time"].bool_value is True
    assert values["rate"].integer_value == 10
    assert values["exposure"].double_value == 0.5
    assert "ignored" not in values
    assert values["mode"].string_value == "fast"
    assert list(values["gains"].double_array_value) == [1.0, 2.5]
    # Outside the group none of it applies any more: no namespace asked for.
    assert get_composable_node_load_request(description, context).node_namespace == ""
    with pytest.raises(Exception, match="parameter 'use_sim_time' not found"):
        ParameterSubstitution("use_sim_time").perform(context)
    assert ParameterSubstitution("use_sim_time", default=False).perform(context) == "False"


def test_parameters_normalized_and_evaluated_with_clear_errors() -> None:
    context = LaunchContext()
    normalized = normalize_parameters(
        [
            {
                "a": {"b": "1.5", "c": [True, False]},
                "d": ParameterValue(TextSubstitution(text="[1, 2]")),
            },
            "/x/p.yaml",
        ]
    )
    evaluated = evaluate_parameters(context, normalized)
    assert evaluated == ({"a.b": "1.5", "a.c": (True, False), "d": [1, 2]}, Path("/x/p.yaml"))
    with pytest.raises(TypeError, match="Expected a non-empty sequence"):
        evaluate_parameters(context, normalize_parameters([{"mixed": [True, 2.0, 3]}]))
    with pytest.raises(TypeError, match="expected a list of parameters"):
        normalize_parameters({"a": 1})
    with pytest.raises(ValueError, match="value_type"):
        ParameterValue("x", value_type=list)
    assert prefix_namespace("/", "b") == "/b"
    assert prefix_namespace("a/", None) == "a"
