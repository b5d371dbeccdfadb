"""A small graph in its own process for the CLI tests: a service, an action server, parameters.

Run as `python graph_peer.py`; it prints `ready` once every entity exists and runs until stdin
closes or it gets SIGINT/SIGTERM.
"""

from __future__ import annotations

import signal
import sys
import threading
import time
from typing import Any

from ar4sim.graph import (
    ActionServer,
    CancelResponse,
    Context,
    GoalResponse,
    MultiThreadedExecutor,
    Node,
    ParameterDescriptor,
    ReentrantCallbackGroup,
)
from ar4sim.graph.parameters import IntegerRange
from ar4sim.msgs import default_store


def main() -> int:
    store = default_store()
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    with Context() as ctx:
        node = Node(ctx, "cli_peer", namespace="/demo")
        node.declare_parameter(
            "rate",
            10,
            ParameterDescriptor(description="loop rate in Hz", integer_range=IntegerRange(1, 100)),
        )
        node.declare_parameter("label", "peer")
        node.declare_parameter("gains.kp", 1.5)
        node.declare_parameter("flags", [True, False])
        # Only `param load` changes these two.
        node.declare_parameter("scale.x", 1.0)
        node.declare_parameter("tag", "none")

        def add(request: Any, response: Any) -> Any:
            response.sum = request.a + request.b
            return response

        node.create_service("example_interfaces/srv/AddTwoInts", "/add_two_ints", add)

        def goal_callback(goal: Any) -> Any:
            return GoalResponse.REJECT if goal.order < 0 else GoalResponse.ACCEPT

        def execute(handle: Any) -> Any:
            order = handle.request.order
            if order >= 100:
                return run_until_canceled(handle)
            sequence = [0, 1][: max(order, 0)]
            feedback = store.new("example_interfaces/action/Fibonacci_Feedback")
            for _ in range(2, order):
                sequence.append(sequence[-1] + sequence[-2])
                feedback.sequence = list(sequence)
                handle.publish_feedback(feedback)
                time.sleep(0.02)
            result = store.new("example_interfaces/action/Fibonacci_Result")
            result.sequence = list(sequence)
            if order > 10:
                handle.abort()
            else:
                handle.succeed()
            return result

        def run_until_canceled(handle: Any) -> Any:
            # A goal that only a cancel ends (order >= 100), for the Ctrl-C test.
            deadline = time.monotonic() + 20.0
            while not handle.is_cancel_requested and time.monotonic() < deadline:
                time.sleep(0.02)
            handle.canceled()
            return store.new("example_interfaces/action/Fibonacci_Result")

        ActionServer(
            node,
            "example_interfaces/action/Fibonacci",
            "/fibonacci",
            execute,
            goal_callback=goal_callback,
            cancel_callback=lambda _handle: CancelResponse.ACCEPT,
            callback_group=ReentrantCallbackGroup(),
        )
        executor = MultiThreadedExecutor()
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, daemon=True)
        spinner.start()
        threading.Thread(target=lambda: (sys.stdin.read(), stop.set()), daemon=True).start()
        print("ready", flush=True)
        stop.wait()
        executor.shutdown()
        node.destroy_node()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
