"""The rest of the rclpy API: goal cancel, guard conditions, rates, logging's `once` and
`throttle_duration_sec`, and the pre- and post-set parameter callbacks."""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Iterator

import pytest

from ar4sim.rclpy.action import ActionClient, ActionServer, CancelResponse
from ar4sim.rclpy.callback_groups import ReentrantCallbackGroup
from ar4sim.rclpy.context import Context
from ar4sim.rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
from ar4sim.rclpy.node import Node
from ar4sim.rclpy.parameter import Parameter
from ar4sim.rclpy.rosidl import interface_class

GripperCommand = interface_class("control_msgs/action/GripperCommand")
CANCELED = 5  # action_msgs/msg/GoalStatus STATUS_CANCELED
ERROR_NONE = 0  # action_msgs/srv/CancelGoal_Response ERROR_NONE


@pytest.fixture
def context() -> Iterator[Context]:
    ctx = Context()
    ctx.init([])
    yield ctx
    ctx.try_shutdown()


def test_a_goal_is_canceled_through_its_handle(context: Context) -> None:
    server_node, client_node = Node("gripper", context=context), Node("user", context=context)
    executor = MultiThreadedExecutor(num_threads=3, context=context)
    executor.add_node(server_node)
    executor.add_node(client_node)

    def execute(goal_handle):
        deadline = time.monotonic() + 5.0
        while not goal_handle.is_cancel_requested and time.monotonic() < deadline:
            time.sleep(0.01)
        goal_handle.canceled()
        return GripperCommand.Result(position=-1.0)

    # As in rclpy, a cancel request can only be served while the goal executes when the
    # server's callbacks may overlap: a reentrant group on a multi-threaded executor.
    ActionServer(server_node, GripperCommand, "gripper_cmd", execute,
                 callback_group=ReentrantCallbackGroup(),
                 cancel_callback=lambda _handle: CancelResponse.ACCEPT)  # fmt: skip
    client = ActionClient(client_node, GripperCommand, "gripper_cmd")
    assert client.wait_for_server(timeout_sec=3.0)
    sent = client.send_goal_async(GripperCommand.Goal())
    executor.spin_until_future_complete(sent, timeout_sec=3.0)
    handle = sent.result()
    assert handle.accepted
    cancel = handle.cancel_goal_async()
    executor.spin_until_future_complete(cancel, timeout_sec=3.0)
    answer = cancel.result()
    assert answer.return_code == ERROR_NONE
    assert [bytes(g.goal_id.uuid) for g in answer.goals_canceling] == [bytes(handle.goal_id.uuid)]
    result = handle.get_result_async()
    executor.spin_until_future_complete(result, timeout_sec=5.0)
    assert result.result().status == CANCELED
    assert result.result().result.position == -1.0
    executor.shutdown()


def test_a_guard_condition_runs_its_callback_in_the_executor(context: Context) -> None:
    node = Node("guarded", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    ran_in: list[threading.Thread] = []
    guard = node.create_guard_condition(lambda: ran_in.append(threading.current_thread()))
    threading.Thread(target=guard.trigger).start()  # triggered from another thread
    end = time.monotonic() + 3.0
    while not ran_in and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.1)
    assert ran_in == [threading.current_thread()]  # the spinning thread ran it, once
    executor.spin_once(timeout_sec=0.1)
    assert len(ran_in) == 1
    node.destroy_guard_condition(guard)
    executor.shutdown()


def test_a_rate_paces_a_loop(context: Context) -> None:
    node = Node("paced", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    rate = node.create_rate(20.0)
    start = time.monotonic()
    for _ in range(6):
        rate.sleep()
    elapsed = time.monotonic() - start
    assert 0.2 <= elapsed < 1.0, elapsed  # six periods of 50 ms, give or take the first
    node.destroy_rate(rate)
    executor.shutdown()


def test_logging_once_and_throttle(context: Context, caplog: pytest.LogCaptureFixture) -> None:
    node = Node("chatty", context=context)
    logger = node.get_logger()
    with caplog.at_level(logging.INFO, logger="ar4sim"):
        for _ in range(5):
            logger.info("only once", once=True)
            logger.warning("throttled", throttle_duration_sec=10.0)
            logger.info("skipped first", skip_first=True)
    messages = [r.getMessage() for r in caplog.records if r.name == "ar4sim.chatty"]
    assert messages.count("only once") == 1
    assert messages.count("throttled") == 1
    assert messages.count("skipped first") == 4


def test_pre_and_post_set_parameter_callbacks(context: Context) -> None:
    node = Node("tuned", context=context)
    node.declare_parameter("gain", 1.0)
    node.declare_parameter("gain_squared", 1.0)
    seen_after: list[list[tuple[str, object]]] = []

    def pre_set(parameters: list[Parameter]) -> list[Parameter]:
        # Setting the gain also sets its square, as a pre-set callback may add parameters.
        out = list(parameters)
        for p in parameters:
            if p.name == "gain":
                out.append(Parameter("gain_squared", value=p.value * p.value))
        return out

    node.add_pre_set_parameters_callback(pre_set)
    node.add_post_set_parameters_callback(
        lambda params: seen_after.append([(p.name, p.value) for p in params]))
    results = node.set_parameters([Parameter("gain", value=3.0)])
    assert [r.successful for r in results] == [True]
    assert node.get_parameter("gain_squared").value == 9.0
    assert sorted(seen_after[-1]) == [("gain", 3.0), ("gain_squared", 9.0)]
