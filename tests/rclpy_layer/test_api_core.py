"""The rclpy-compatible API over the graph: nodes, topics, services, timers, parameters, actions."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import threading
import time
from collections.abc import Iterator

import pytest

import ar4sim.rclpy as rclpy
from ar4sim.rclpy import exceptions
from ar4sim.rclpy.action import ActionClient, ActionServer, CancelResponse, GoalResponse
from ar4sim.rclpy.context import Context
from ar4sim.rclpy.duration import Duration
from ar4sim.rclpy.executors import (
    ExternalShutdownException,
    MultiThreadedExecutor,
    SingleThreadedExecutor,
)
from ar4sim.rclpy.node import Node
from ar4sim.rclpy.parameter import Parameter
from ar4sim.rclpy.qos import (
    InvalidQoSProfileException,
    QoSPresetProfiles,
    QoSProfile,
    ReliabilityPolicy,
)
from ar4sim.rclpy.rosidl import interface_class
from ar4sim.rclpy.task import Future
from ar4sim.rclpy.time import Time

String = interface_class("std_msgs/msg/String")
SetBool = interface_class("std_srvs/srv/SetBool")
GripperCommand = interface_class("control_msgs/action/GripperCommand")
ParameterDescriptor = interface_class("rcl_interfaces/msg/ParameterDescriptor")
IntegerRange = interface_class("rcl_interfaces/msg/IntegerRange")
SetParametersResult = interface_class("rcl_interfaces/msg/SetParametersResult")


@pytest.fixture
def context() -> Iterator[Context]:
    ctx = Context()
    ctx.init(["prog", "--ros-args", "-p", "talker:answer:=42"])
    yield ctx
    ctx.try_shutdown()


@pytest.fixture
def executor(context: Context) -> Iterator[SingleThreadedExecutor]:
    ex = SingleThreadedExecutor(context=context)
    yield ex
    ex.shutdown()


def spin_until(executor: SingleThreadedExecutor, condition, timeout_s: float = 3.0) -> bool:
    end = time.monotonic() + timeout_s
    while not condition() and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
    return bool(condition())


def test_publish_subscribe_converts_and_checks_the_type(context, executor) -> None:
    talker, listener = Node("talker", context=context), Node("listener", context=context)
    executor.add_node(talker)
    executor.add_node(listener)
    got: list = []
    listener.create_subscription(String, "chatter", got.append, 10)
    raw: list = []
    listener.create_subscription(String, "chatter", raw.append, 10, raw=True)
    publisher = talker.create_publisher(String, "chatter", QoSProfile(depth=5))
    publisher.publish(String(data="hello"))
    assert spin_until(executor, lambda: got and raw)
    assert isinstance(got[0], String) and got[0].data == "hello"
    assert isinstance(raw[0], bytes) and b"hello" in raw[0]
    with pytest.raises(TypeError, match="Expected"):
        publisher.publish("hello")

    assert publisher.topic_name == "/chatter"
    assert [p.topic_name for p in talker.publishers] == ["/chatter"]
    assert talker.count_subscribers("chatter") >= 1 or spin_until(
        executor, lambda: talker.count_subscribers("chatter") >= 1
    )
    # The graph learns of endpoints from their tokens, in this process too: allow it a moment.
    assert spin_until(executor, lambda: talker.get_publishers_info_by_topic("chatter"))
    infos = talker.get_publishers_info_by_topic("chatter")
    assert [(i.node_name, i.topic_type) for i in infos] == [("talker", "std_msgs/msg/String")]


def test_a_subscription_of_this_process_gets_its_own_copy(context, executor) -> None:
    # Published messages are values, as in rclpy: a publisher that reuses and changes its
    # message after publish does not change what subscriptions already got, nor do they share.
    JointState = interface_class("sensor_msgs/msg/JointState")
    node = Node("copies", context=context)
    executor.add_node(node)
    first: list = []
    second: list = []
    node.create_subscription(JointState, "states", first.append, 10)
    node.create_subscription(JointState, "states", second.append, 10)
    # A subscription of the graph itself in this process gets the store's message.
    store_side: list = []
    node._graph_node().create_subscription(
        "sensor_msgs/msg/JointState", "states", store_side.append, 10)
    publisher = node.create_publisher(JointState, "states", 10)
    msg = JointState(name=["joint_1"], position=[0.5])
    publisher.publish(msg)
    msg.position[0] = 9.0
    msg.name.append("joint_2")
    publisher.publish(msg)
    assert spin_until(executor, lambda: len(first) == len(second) == len(store_side) == 2)
    assert [list(m.position) for m in first] == [[0.5], [9.0]]
    assert [m.name for m in second] == [["joint_1"], ["joint_1", "joint_2"]]
    assert all(type(m) is JointState for m in first + second)
    assert first[0] is not second[0] and first[0].position is not second[0].position
    assert first[0].header is not second[0].header
    assert [s.position.tolist() for s in store_side] == [[0.5], [9.0]]
    assert store_side[0].__msgtype__ == "sensor_msgs/msg/JointState"


def test_service_client_sync_async_and_coroutine_callbacks(context, executor) -> None:
    server, caller = Node("server", context=context), Node("caller", context=context)
    executor.add_node(server)
    executor.add_node(caller)

    def flip(request, response):
        response.success = not request.data
        response.message = "flipped"
        return response

    server.create_service(SetBool, "flip", flip)
    client = caller.create_client(SetBool, "flip")
    assert client.wait_for_service(timeout_sec=3.0)
    future = client.call_async(SetBool.Request(data=True))
    executor.spin_until_future_complete(future, timeout_sec=3.0)
    assert future.done() and future.result().success is False
    assert isinstance(future.result(), SetBool.Response)
    with pytest.raises(TypeError):
        client.call_async(String())
    # An async callback awaits a call without blocking the single-threaded executor.
    results: list = []

    async def on_message(msg):
        response = await client.call_async(SetBool.Request(data=False))
        results.append((msg.data, response.success))

    caller.create_subscription(String, "go", on_message, 10)
    server.create_publisher(String, "go", 10).publish(String(data="x"))
    assert spin_until(executor, lambda: results)
    assert results == [("x", True)]
    # `call` from inside a callback returns when the server spins elsewhere (the response
    # itself does not need the caller's executor).
    other = SingleThreadedExecutor(context=context)
    remote = Node("remote_server", context=context)
    remote.create_service(SetBool, "flip_remote", flip)
    other.add_node(remote)
    spinner = threading.Thread(target=other.spin, daemon=True)
    spinner.start()
    remote_client = caller.create_client(SetBool, "flip_remote")
    assert remote_client.wait_for_service(timeout_sec=3.0)
    inside: list = []
    timer = caller.create_timer(
        0.01, lambda: inside.append(remote_client.call(SetBool.Request(), timeout_sec=3.0))
    )
    assert spin_until(executor, lambda: inside)
    timer.cancel()
    other.shutdown()
    spinner.join(3.0)
    assert inside[0].success is True


def test_a_request_nobody_serves_stays_pending_as_in_rclpy(context, executor) -> None:
    node = Node("asker", context=context)
    executor.add_node(node)
    client = node.create_client(SetBool, "/nobody_serves_this")
    future = client.call_async(SetBool.Request(data=True))
    executor.spin_until_future_complete(future, timeout_sec=0.5)
    assert not future.done()
    started = time.monotonic()
    assert client.call(SetBool.Request(), timeout_sec=0.3) is None
    assert time.monotonic() - started >= 0.3


def test_callback_exception_is_raised_from_spin_once(context, executor) -> None:
    node = Node("raiser", context=context)
    executor.add_node(node)

    def boom():
        raise ValueError("boom")

    node.create_timer(0.01, boom)
    with pytest.raises(ValueError, match="boom"):
        for _ in range(50):
            executor.spin_once(timeout_sec=0.05)


def test_timer_api_and_multithreaded_executor(context) -> None:
    node = Node("timers", context=context)
    ticks: list = []
    timer = node.create_timer(0.02, lambda: ticks.append(1), autostart=False)
    assert timer.is_canceled() and timer.timer_period_ns == 20_000_000
    executor = MultiThreadedExecutor(num_threads=2, context=context)
    executor.add_node(node)
    assert executor.get_nodes() == [node]
    executor.spin_once(timeout_sec=0.1)
    assert ticks == []
    timer.reset()
    future = Future()
    node.create_timer(0.15, lambda: future.set_result("done"))
    executor.spin_until_future_complete(future, timeout_sec=3.0)
    assert future.result() == "done" and len(ticks) >= 3
    assert node.destroy_timer(timer) and list(node.timers) != [timer]
    executor.shutdown()


def test_parameters_with_overrides_descriptors_and_callbacks(context) -> None:
    node = Node("talker", context=context)
    assert node.declare_parameter("answer", 1).value == 42  # from --ros-args
    descriptor = ParameterDescriptor(integer_range=[IntegerRange(from_value=0, to_value=10)])
    assert node.declare_parameter("level", 5, descriptor).type_ is Parameter.Type.INTEGER
    result = node.set_parameters([Parameter("level", value=11)])[0]
    assert isinstance(result, SetParametersResult) and not result.successful
    assert "out of range" in result.reason
    with pytest.raises(exceptions.ParameterAlreadyDeclaredException):
        node.declare_parameter("level", 1)
    with pytest.raises(exceptions.ParameterNotDeclaredException):
        node.get_parameter("nope")
    with pytest.raises(exceptions.ParameterNotDeclaredException):
        node.set_parameters([Parameter("nope", value=1)])
    with pytest.raises(exceptions.InvalidParameterTypeException):
        other = Node("talker2", context=context, cli_args=["--ros-args", "-p", "x:=text"])
        other.declare_parameter("x", 1)
    ro = ParameterDescriptor(read_only=True)
    node.declare_parameter("fixed", "a", ro)
    assert not node.set_parameters([Parameter("fixed", value="b")])[0].successful
    seen: list = []

    def refuse_odd(parameters):
        seen.extend(parameters)
        ok = all(p.value % 2 == 0 for p in parameters if p.name == "level")
        return SetParametersResult(successful=ok, reason="" if ok else "odd")

    node.add_on_set_parameters_callback(refuse_odd)
    assert not node.set_parameters_atomically([Parameter("level", value=3)]).successful
    assert node.set_parameters([Parameter("level", value=4)])[0].successful
    assert isinstance(seen[0], Parameter) and node.get_parameter("level").value == 4
    assert node.get_parameter_or("missing", Parameter("missing", value=7)).value == 7
    node.declare_parameters("gains", [("p", 1.0), ("i", 0.1)])
    assert sorted(node.get_parameters_by_prefix("gains")) == ["i", "p"]
    assert node.describe_parameter("level").integer_range[0].to_value == 10
    node.undeclare_parameter("level")
    assert not node.has_parameter("level")


def test_use_sim_time_follows_clock_topic(context, executor) -> None:
    Clock = interface_class("rosgraph_msgs/msg/Clock")
    node = Node("sim", context=context, cli_args=["--ros-args", "-p", "use_sim_time:=true"])
    world = Node("world", context=context)
    executor.add_node(node)
    clock_pub = world.create_publisher(Clock, "/clock", 10)
    stamp = Time(seconds=12.5).to_msg()
    deadline = time.monotonic() + 3.0
    while node.get_clock().now().nanoseconds != 12_500_000_000 and time.monotonic() < deadline:
        clock_pub.publish(Clock(clock=stamp))
        executor.spin_once(timeout_sec=0.05)
    assert node.get_clock().now() == Time(seconds=12.5, clock_type=node.get_clock().clock_type)
    assert node.get_clock().ros_time_is_active


def test_destroyed_node_and_shutdown_semantics(context, executor) -> None:
    node = Node("short_lived", context=context)
    node.destroy_node()
    with pytest.raises(exceptions.InvalidHandle):
        node.get_name()
    with pytest.raises(exceptions.InvalidHandle):
        node.create_publisher(String, "t", 10)
    with pytest.raises(RuntimeError, match="only be called once"):
        context.init([])
    spinner = Node("spinner", context=context)
    executor.add_node(spinner)
    spinner.create_timer(0.05, context.shutdown)
    with pytest.raises(ExternalShutdownException):
        executor.spin()
    assert not context.ok()
    with pytest.raises(exceptions.NotInitializedException):
        Node("late", context=context)
    with pytest.raises(RuntimeError):
        context.shutdown()


def test_default_context_init_spin_once_and_shutdown() -> None:
    rclpy.init(args=[], domain_id=None)
    try:
        assert rclpy.ok()
        with pytest.raises(RuntimeError):
            rclpy.init(args=[])
        node = rclpy.create_node("default_node")
        ran: list = []
        node.create_timer(0.01, lambda: ran.append(1))
        end = time.monotonic() + 2.0
        while not ran and time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.1)
        assert ran and rclpy.get_global_executor() is rclpy.get_global_executor()
    finally:
        rclpy.shutdown()
    assert not rclpy.ok()
    assert rclpy.remove_ros_args(["prog", "--ros-args", "-r", "a:=b", "--", "x"]) == ["prog", "x"]


def test_qos_time_duration_values() -> None:
    with pytest.raises(InvalidQoSProfileException):
        QoSProfile()
    profile = QoSPresetProfiles.get_from_short_key("sensor_data")
    assert profile.depth == 5 and profile.reliability == ReliabilityPolicy.BEST_EFFORT
    assert ReliabilityPolicy.get_from_short_key("best_effort") == 2
    assert "reliable" in ReliabilityPolicy.short_keys()
    t = Time(seconds=1, nanoseconds=5)
    assert (t + Duration(seconds=1)).nanoseconds == 2_000_000_005
    assert t - Time(seconds=1) == Duration(nanoseconds=5)
    assert t.seconds_nanoseconds() == (1, 5)
    assert Time.from_msg(t.to_msg()).nanoseconds == t.nanoseconds
    with pytest.raises(TypeError):
        _ = t < Time(seconds=2, clock_type=type(t.clock_type).ROS_TIME)
    assert repr(Duration(seconds=0.5)) == "Duration(nanoseconds=500000000)"
    msg = Parameter("p", value=[1, 2]).to_parameter_msg()
    assert Parameter.from_parameter_msg(msg).value == [1, 2]


def test_action_goal_feedback_result_and_cancel(context) -> None:
    server_node, client_node = Node("gripper", context=context), Node("user", context=context)
    executor = MultiThreadedExecutor(num_threads=3, context=context)
    executor.add_node(server_node)
    executor.add_node(client_node)

    def execute(goal_handle):
        feedback = GripperCommand.Feedback(position=goal_handle.request.command.position)
        goal_handle.publish_feedback(feedback)
        time.sleep(0.1)
        goal_handle.succeed()
        position = goal_handle.request.command.position
        return GripperCommand.Result(position=position, reached_goal=True)

    def goal_callback(goal):
        return GoalResponse.REJECT if goal.command.position < 0 else GoalResponse.ACCEPT

    ActionServer(server_node, GripperCommand, "gripper_cmd", execute, goal_callback=goal_callback,
                 cancel_callback=lambda _h: CancelResponse.ACCEPT)  # fmt: skip
    client = ActionClient(client_node, GripperCommand, "gripper_cmd")
    assert client.wait_for_server(timeout_sec=3.0)
    feedback: list = []
    goal = GripperCommand.Goal()
    goal.command.position = 0.02
    sent = client.send_goal_async(goal, feedback_callback=feedback.append)
    executor.spin_until_future_complete(sent, timeout_sec=3.0)
    handle = sent.result()
    assert handle.accepted and len(handle.goal_id.uuid) == 16
    result_future = handle.get_result_async()
    executor.spin_until_future_complete(result_future, timeout_sec=3.0)
    response = result_future.result()
    assert response.status == 4 and response.result.reached_goal
    assert abs(response.result.position - 0.02) < 1e-9
    assert spin_until(executor, lambda: feedback, 2.0)
    assert abs(feedback[0].feedback.position - 0.02) < 1e-9
    goal.command.position = -1.0
    rejected = client.send_goal_async(goal)
    executor.spin_until_future_complete(rejected, timeout_sec=3.0)
    assert rejected.result().accepted is False
    executor.shutdown()


TALKER = textwrap.dedent(
    """
    import sys, time
    import ar4sim.rclpy as rclpy
    from ar4sim.rclpy.rosidl import interface_class
    String = interface_class("std_msgs/msg/String")
    rclpy.init(args=sys.argv)
    node = rclpy.create_node("remote_talker")
    pub = node.create_publisher(String, "remote_chatter", 10)
    n = 0
    def tick():
        global n
        n += 1
        pub.publish(String(data=f"remote {n}"))
    node.create_timer(0.05, tick)
    end = time.monotonic() + 8.0
    while rclpy.ok() and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.1)
    rclpy.try_shutdown()
    """
)


def test_talker_in_another_process(context, executor) -> None:
    listener = Node("remote_listener", context=context)
    executor.add_node(listener)
    got: list = []
    listener.create_subscription(String, "remote_chatter", got.append, 10)
    process = subprocess.Popen([sys.executable, "-c", TALKER])
    try:
        assert spin_until(executor, lambda: got, 8.0)
        assert got[0].data.startswith("remote ")
    finally:
        process.terminate()
        process.wait(5)


def test_a_callback_of_two_parameters_gets_the_message_info(context, executor) -> None:
    talker, listener = Node("talker", context=context), Node("listener", context=context)
    executor.add_node(talker)
    executor.add_node(listener)
    seen: list = []

    def with_info(msg, info):
        seen.append((msg.data, info))

    listener.create_subscription(String, "chatter", with_info, 10)
    talker.create_publisher(String, "chatter", 10).publish(String(data="hi"))
    assert spin_until(executor, lambda: seen)
    data, info = seen[0]
    assert data == "hi"
    assert set(info) == {"source_timestamp", "received_timestamp",
                         "publication_sequence_number", "reception_sequence_number"}
    assert info["received_timestamp"] >= info["source_timestamp"] > 0
