"""`ready` means ready: once the launch prints it, a second terminal can drive both arms at once.

The launch runs twice as its own process (AR4SIM_READY_RUNS sets how many: 20 or more to hunt a
rare race, outside the suite's time budget). A graph node of the test's, opened before the first
launch (as a terminal left open would be), waits only for the `ready:` line, then at once asks
each controller manager for its controllers and sends the left arm a trajectory goal. Discovery
of the new launch's endpoints is allowed a moment (`DISCOVERY_S`); a controller that is still
inactive, a rejected goal or a failed one is a failure; so is a listing in another order than
the launch file starts the spawners in.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Iterator
from typing import Any

import pytest

from .rig import ARM_JOINTS, CONTROLLERS, FJT, NAMESPACES, System, graph_env

RUNS = int(os.environ.get("AR4SIM_READY_RUNS", "2"))
DISCOVERY_S = 3.0
LEFT_FJT = "/left/joint_trajectory_controller/follow_joint_trajectory"


@pytest.fixture(scope="module")
def peer() -> Iterator[tuple[Any, Any, dict[str, str]]]:
    """Return (node, executor, env): a node on a graph of its own, spun in a thread."""
    from ar4sim.graph import Context, MultiThreadedExecutor, Node

    env = graph_env()
    context = Context(
        int(env["ROS_DOMAIN_ID"]), router_endpoint=env["AR4SIM_ROUTER"]
    )
    node = Node(context, "ready_checker")
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    try:
        yield node, executor, env
    finally:
        executor.shutdown()
        context.close()


def _controller_states(node: Any, namespace: str) -> dict[str, str]:
    client = node.create_client(
        "controller_manager_msgs/srv/ListControllers",
        f"{namespace}/controller_manager/list_controllers",
    )
    try:
        assert client.wait_for_service(timeout_s=DISCOVERY_S), f"{namespace}: no list_controllers"
        future = client.call_async(client.new_request())
        assert future.wait(5.0), f"{namespace}: list_controllers did not answer"
        return {c.name: c.state for c in future.result().controller}
    finally:
        node.destroy_client(client)


def _left_goal(node: Any) -> tuple[bool, int]:
    """Send a short goal to the left arm; return (accepted, the result's error_code)."""
    from ar4sim.graph import ActionClient
    from ar4sim.msgs.yaml import fill_message

    client = ActionClient(node, FJT, LEFT_FJT)
    try:
        assert client.wait_for_server(timeout_s=DISCOVERY_S), "no trajectory action server"
        goal = fill_message(node.context.store, f"{FJT}_Goal", {
            "trajectory": {
                "joint_names": ARM_JOINTS,
                "points": [{"positions": [0.1] * 6, "time_from_start": {"nanosec": 300_000_000}}],
            },
        })
        sent = client.send_goal_async(goal)
        assert sent.wait(5.0), "the goal got no answer"
        handle = sent.result()
        if not handle.accepted:
            return False, 0
        response = handle.get_result(10.0)
        return True, int(response.result.error_code)
    finally:
        client.destroy()


def test_ready_line_comes_only_once_both_arms_can_be_driven(
    peer: tuple[Any, Any, dict[str, str]],
) -> None:
    node, _executor, env = peer
    failures: list[str] = []
    for run in range(RUNS):
        system = System(["annin_ar4_multi_arm", "gazebo.launch.py"], env)
        system.start()
        try:
            ready = system.wait_for_line("[launch]: ready:", 60)
            lines = system.seen
            ready_at = time.monotonic()
            states = {ns: _controller_states(node, ns) for ns in NAMESPACES}
            accepted, code = _left_goal(node)
            for ns, by_name in states.items():
                if by_name != dict.fromkeys(CONTROLLERS, "active"):
                    failures.append(f"run {run}: {ns} at ready: {by_name}")
                # Listed in load order, and the spawners load in the order the launch starts them.
                if list(by_name) != list(CONTROLLERS):
                    failures.append(f"run {run}: {ns} lists {list(by_name)}")
            if not accepted or code != 0:
                failures.append(f"run {run}: goal accepted={accepted} error_code={code}")
            # The line before `ready` says how many started and how many setup tasks remain.
            assert any("started in" in line and "waiting for 8 setup tasks" in line
                       for line in lines), "\n".join(lines)
            assert "8 setup tasks done" in ready, ready
            assert time.monotonic() - ready_at < 15
        finally:
            system.close()
    assert not failures, "\n".join(failures)
