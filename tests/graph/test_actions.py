import contextlib
import threading
import time
from collections.abc import Iterator
from typing import Any

import pytest

from ar4sim.graph import (
    ActionClient,
    ActionServer,
    CancelResponse,
    Context,
    GoalResponse,
    GoalStatus,
    MultiThreadedExecutor,
    Node,
    ReentrantCallbackGroup,
)
from ar4sim.graph.action import CancelReturnCode
from ar4sim.graph.action.server import uuid_bytes
from ar4sim.graph.qos import qos_profile_action_status_default

from .conftest import Peer, until

FIB = "example_interfaces/action/Fibonacci"

# A Fibonacci server in another process: 20 ms per step, feedback each step, cancel accepted,
# negative orders rejected, and a new goal preempts (aborts) the one executing, as JTC does.
SERVER = """
    import sys, threading, time
    from ar4sim.graph import (ActionServer, CancelResponse, Context, GoalResponse,
                              MultiThreadedExecutor, Node, ReentrantCallbackGroup)
    FIB = "example_interfaces/action/Fibonacci"
    with Context() as ctx:
        node = Node(ctx, "fibonacci_server", namespace="/far")
        active = []
        lock = threading.Lock()

        def execute(goal):
            seq = [0, 1]
            for _ in range(goal.request.order):
                if goal.is_cancel_requested:
                    goal.canceled()
                    return ctx.store.new(FIB + "_Result", sequence=seq)
                if not goal.is_active:  # preempted: aborted by the accept of a newer goal
                    return ctx.store.new(FIB + "_Result", sequence=seq)
                seq.append(seq[-1] + seq[-2])
                goal.publish_feedback(ctx.store.new(FIB + "_Feedback", sequence=seq))
                time.sleep(0.02)
            goal.succeed()
            return ctx.store.new(FIB + "_Result", sequence=seq)

        def accepted(goal):
            with lock:
                for old in active:
                    if old.is_active:
                        old.abort()
                active[:] = [goal]
            goal.execute()

        ActionServer(
            node, FIB, "fibonacci", execute,
            callback_group=ReentrantCallbackGroup(),
            goal_callback=lambda g: GoalResponse.REJECT if g.order < 0 else GoalResponse.ACCEPT,
            cancel_callback=lambda g: CancelResponse.ACCEPT,
            handle_accepted_callback=accepted,
        )
        executor = MultiThreadedExecutor(num_threads=4)
        executor.add_node(node)
        threading.Thread(target=lambda: (sys.stdin.read(), executor.shutdown()),
                         daemon=True).start()
        print("ready", flush=True)
        executor.spin()
        print("stopped", flush=True)
"""


class Remote:
    def __init__(self, ctx: Context, server: Peer) -> None:
        self.ctx = ctx
        self.server = server
        self.node = Node(ctx, "fibonacci_client")
        self.client = ActionClient(self.node, FIB, "/far/fibonacci")
        self.statuses: dict[bytes, list[int]] = {}
        self._lock = threading.Lock()
        self.node.create_subscription(
            "action_msgs/msg/GoalStatusArray",
            "/far/fibonacci/_action/status",
            self._on_status,
            qos_profile_action_status_default,
        )
        self.executor = MultiThreadedExecutor(num_threads=2)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def _on_status(self, msg) -> None:
        with self._lock:
            for status in msg.status_list:
                seen = self.statuses.setdefault(uuid_bytes(status.goal_info.goal_id), [])
                if not seen or seen[-1] != status.status:
                    seen.append(int(status.status))

    def seen(self, goal_id: bytes, final: int, timeout_s: float = 3.0) -> list[int]:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self._lock:
                seen = list(self.statuses.get(goal_id, []))
            if seen and seen[-1] == final:
                return seen
            time.sleep(0.01)
        return seen

    def goal(self, order: int, feedback=None):
        future = self.client.send_goal_async(
            self.ctx.store.new(FIB + "_Goal", order=order), feedback_callback=feedback
        )
        assert future.wait(5.0), "no answer to send_goal"
        return future.result()


@pytest.fixture(scope="module")
def remote() -> Iterator[Remote]:
    context = Context()
    server = Peer(SERVER)
    try:
        server.wait_line("ready")
        remote = Remote(context, server)
        assert remote.client.wait_for_server(10.0), "the action server never appeared"
        yield remote
        remote.executor.shutdown()
        remote.thread.join(2.0)
        server.close_stdin()
        assert "stopped" in server.finish()
    finally:
        server.kill()
        context.close()


def ordered(statuses: list[int], expected: list[int]) -> bool:
    """Return whether `statuses` is `expected` with possibly some of its leading states skipped."""
    return statuses == expected[len(expected) - len(statuses) :]


def test_goal_completes_with_feedback_and_status_values(remote: Remote) -> None:
    feedback: list[list[int]] = []
    handle = remote.goal(6, lambda m: feedback.append(list(m.feedback.sequence)))
    assert handle.accepted and len(handle.goal_id) == 16
    response = handle.get_result(5.0)
    assert response.status == GoalStatus.SUCCEEDED == 4
    assert list(response.result.sequence) == [0, 1, 1, 2, 3, 5, 8, 13]
    assert len(feedback) == 6 and feedback[-1] == [0, 1, 1, 2, 3, 5, 8, 13]
    seen = remote.seen(handle.goal_id, 4)
    assert ordered(seen, [1, 2, 4]) and 2 in seen, seen
    # One result per goal: asking again gives the same kept result.
    again = handle._client._get_result_async(handle)
    assert again.wait(5.0) and list(again.result().result.sequence) == list(
        response.result.sequence
    )


def test_goal_is_cancelled_and_cancel_codes(remote: Remote) -> None:
    handle = remote.goal(500)
    assert remote.seen(handle.goal_id, 2)[-1:] == [2]
    cancel = handle.cancel_goal(5.0)
    assert cancel.return_code == CancelReturnCode.ERROR_NONE
    assert [uuid_bytes(g.goal_id) for g in cancel.goals_canceling] == [handle.goal_id]
    response = handle.get_result(5.0)
    assert response.status == GoalStatus.CANCELED == 5
    assert ordered(remote.seen(handle.goal_id, 5), [1, 2, 3, 5])
    assert handle.cancel_goal(5.0).return_code == CancelReturnCode.ERROR_GOAL_TERMINATED


def test_new_goal_preempts_the_executing_one(remote: Remote) -> None:
    first = remote.goal(500)
    assert remote.seen(first.goal_id, 2)[-1:] == [2]
    second = remote.goal(3)
    old = first.get_result(5.0)
    assert old.status == GoalStatus.ABORTED == 6
    assert second.get_result(5.0).status == GoalStatus.SUCCEEDED
    assert ordered(remote.seen(first.goal_id, 6), [1, 2, 6])


def test_rejected_goal_and_unknown_goal(remote: Remote) -> None:
    handle = remote.goal(-1)
    assert handle.accepted is False
    unknown = remote.client._get_result_async(handle)
    assert unknown.wait(5.0) and unknown.result().status == GoalStatus.UNKNOWN == 0
    cancel = handle.cancel_goal(5.0)
    assert cancel.return_code == CancelReturnCode.ERROR_UNKNOWN_GOAL_ID


def test_action_in_graph_of_other_process(remote: Remote) -> None:
    graph = remote.ctx.graph
    assert graph.actions()["/far/fibonacci"] == [FIB]
    assert graph.action_servers("/far/fibonacci") == ["/far/fibonacci_server"]
    assert "/fibonacci_client" in graph.action_clients("/far/fibonacci")


@contextlib.contextmanager
def _served(node: Node, name: str, execute: Any, result_timeout: float,
            **callbacks: Any) -> Iterator[tuple[ActionServer, ActionClient]]:
    """Yield an in-process Fibonacci server and a client of it, spun by a three-thread executor."""
    server = ActionServer(node, FIB, name, execute, callback_group=ReentrantCallbackGroup(),
                          result_timeout=result_timeout, **callbacks)
    client = ActionClient(node, FIB, name)
    executor = MultiThreadedExecutor(num_threads=3)
    executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    try:
        assert client.wait_for_server(5.0)
        yield server, client
    finally:
        executor.shutdown()
        thread.join(2.0)


def _wait_gone(server: ActionServer, within_s: float) -> None:
    until(lambda: not server.goal_handles(), within_s)
    assert server.goal_handles() == []


def test_in_process_server_result_kept_then_expired(ctx: Context) -> None:
    node = Node(ctx, "quick_server")

    def execute(goal: Any) -> Any:
        goal.succeed()
        return ctx.store.new(FIB + "_Result", sequence=[7])

    with _served(node, "quick", execute, 0.2, goal_callback=lambda g: GoalResponse.ACCEPT,
                 cancel_callback=lambda g: CancelResponse.REJECT) as (server, client):
        result = client.send_goal(ctx.store.new(FIB + "_Goal", order=1), timeout_s=5.0)
        assert result.status == GoalStatus.SUCCEEDED and list(result.result.sequence) == [7]
        assert len(server.goal_handles()) == 1
        _wait_gone(server, 3.0)


def _clock_at(ctx: Context, seconds: int) -> Any:
    stamp = ctx.store.new("builtin_interfaces/msg/Time", sec=seconds, nanosec=0)
    return ctx.store.new("rosgraph_msgs/msg/Clock", clock=stamp)


def test_results_expire_on_the_server_nodes_sim_clock_counted_from_acceptance(
    ctx: Context,
) -> None:
    # rcl_action: a finished goal goes when the server's clock (sim time here) has passed its
    # acceptance stamp by result_timeout; wall time does not count.
    node = Node(ctx, "sim_server", parameter_overrides={"use_sim_time": True})
    clock_pub = Node(ctx, "world").create_publisher("rosgraph_msgs/msg/Clock", "/clock", 10)
    clock_pub.publish(_clock_at(ctx, 100))
    finish = threading.Event()

    def execute(goal: Any) -> Any:
        finish.wait(5.0)
        goal.succeed()
        return ctx.store.new(FIB + "_Result", sequence=[1])

    with _served(node, "kept", execute, 10.0) as (server, client):
        sent = client.send_goal_async(ctx.store.new(FIB + "_Goal", order=1))
        assert sent.wait(5.0)
        handle = sent.result()
        assert handle is not None and handle.accepted
        result = handle.get_result_async()
        clock_pub.publish(_clock_at(ctx, 106))  # running 6 s of sim time, then done
        finish.set()
        assert result.wait(5.0)
        assert result.result().status == GoalStatus.SUCCEEDED  # type: ignore[union-attr]
        time.sleep(0.3)  # wall time passes; the sim clock stands at 106 s
        assert len(server.goal_handles()) == 1
        clock_pub.publish(_clock_at(ctx, 109))  # 9 s after acceptance: kept
        time.sleep(0.2)
        assert len(server.goal_handles()) == 1
        clock_pub.publish(_clock_at(ctx, 111))  # 11 s after acceptance: gone
        _wait_gone(server, 3.0)


def test_a_goal_that_ran_past_the_result_timeout_expires_once_done_its_result_delivered(
    ctx: Context,
) -> None:
    node = Node(ctx, "slow_server")

    def execute(goal: Any) -> Any:
        time.sleep(0.3)  # longer than the timeout below
        goal.succeed()
        return ctx.store.new(FIB + "_Result", sequence=[2])

    with _served(node, "slow", execute, 0.1) as (server, client):
        result = client.send_goal(ctx.store.new(FIB + "_Goal", order=1), timeout_s=5.0)
        assert result.status == GoalStatus.SUCCEEDED and list(result.result.sequence) == [2]
        _wait_gone(server, 2.0)
