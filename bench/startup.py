"""Start-up time of the dual-arm system, as a user meets it.

From starting `ar4sim launch annin_ar4_multi_arm gazebo.launch.py` (a new process) until it prints
its `ready:` line, which it does once every setup task (spawners, spawns) has ended. Beside it, as
a check that the line tells the truth, the time until a second terminal sees both controller
managers list joint_state_broadcaster, joint_trajectory_controller and gripper_controller as
active AND the first /left/joint_states message: the bench watches from a graph node of its own
(opened before the launch, on a free loopback port and a random domain), polling each manager's
list_controllers service every 20 ms. Runs 5 times; prints one JSON line: ready_s (median, to the
line), runs_s, observed_s (median, the second terminal's view), goal_s (2.0).
"""

from __future__ import annotations

import json
import os
import random
import socket
import statistics
import subprocess
import tempfile
import time
from collections.abc import Sequence
from typing import Any

from system_rig import Launch  # a sibling; `python bench/startup.py` puts bench/ first

RUNS = int(os.environ.get("BENCH_RUNS", "5"))
GOAL_S = 2.0
TIMEOUT_S = 60.0
NAMESPACES = ("/left", "/right")
CONTROLLERS = {"joint_state_broadcaster", "joint_trajectory_controller", "gripper_controller"}


def isolate_graph() -> None:
    """Put the bench's graph on a free loopback port and a domain no user runs."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    os.environ["AR4SIM_ROUTER"] = f"tcp/127.0.0.1:{port}"
    os.environ["ROS_DOMAIN_ID"] = str(random.randint(201, 230))
    os.environ.pop("AR4SIM_RTF", None)


class NotReadyError(RuntimeError):
    """The launch was not ready in time: how many managers had all controllers active."""

    def __init__(self, active: int, total: int, waited_s: float, exit_code: int | None) -> None:
        super().__init__(f"not ready within {waited_s:.0f} s (launch exit {exit_code}): "
                         f"{active} of {total} managers active")
        self.active, self.total, self.waited_s = active, total, waited_s


def wait_until_ready(
    node: Any, executor: Any, proc: subprocess.Popen[Any], namespaces: Sequence[str],
    first_states_of: str | None = None, timeout_s: float = TIMEOUT_S,
) -> float:
    """Return the perf_counter time when every manager in `namespaces` lists CONTROLLERS active.

    With `first_states_of` (a namespace), also wait for that arm's first joint_states message.
    """
    first_state: list[float] = []
    subscription = None
    if first_states_of is not None:
        def on_states(_msg: Any) -> None:
            if not first_state:
                first_state.append(time.perf_counter())

        subscription = node.create_subscription(
            "sensor_msgs/msg/JointState", f"{first_states_of}/joint_states", on_states, 10)
    clients = {ns: node.create_client("controller_manager_msgs/srv/ListControllers",
                                      f"{ns}/controller_manager/list_controllers")
               for ns in namespaces}
    active_at: dict[str, float] = {}
    pending: dict[str, Any] = {}
    deadline = time.perf_counter() + timeout_s
    try:
        while not ((first_state or subscription is None) and len(active_at) == len(clients)):
            if time.perf_counter() > deadline or proc.poll() is not None:
                raise NotReadyError(len(active_at), len(clients), timeout_s, proc.poll())
            for ns, client in clients.items():
                if ns in active_at:
                    continue
                future = pending.get(ns)
                if future is None and client.service_is_ready():
                    pending[ns] = client.call_async(client.new_request(), timeout_s=2.0)
                elif future is not None and future.done():
                    del pending[ns]
                    if future.exception() is None and {
                        c.name for c in future.result().controller if c.state == "active"
                    } >= CONTROLLERS:
                        active_at[ns] = time.perf_counter()
            executor.spin_once(timeout_s=0.02)
        return max(*first_state, *active_at.values())
    finally:
        if subscription is not None:
            node.destroy_subscription(subscription)
        for client in clients.values():
            node.destroy_client(client)


def one_run(node: Any, executor: Any) -> tuple[float, float]:
    """Start the launch; return seconds to its ready line and to what a peer sees; Ctrl-C it."""
    with Launch(["annin_ar4_multi_arm", "gazebo.launch.py"], real_time_factor=None) as launch:
        observed = wait_until_ready(node, executor, launch.proc, NAMESPACES,
                                    first_states_of="/left")
        return launch.wait_ready(TIMEOUT_S), observed - launch.started_at


def main() -> None:
    isolate_graph()
    logs = tempfile.TemporaryDirectory(prefix="ar4sim-startup-bench-")
    os.environ["AR4SIM_LOG_DIR"] = logs.name
    from ar4sim.graph import Context, Node, SingleThreadedExecutor

    context = Context()
    try:
        node = Node(context, "startup_bench")
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        runs, observed = zip(*(one_run(node, executor) for _ in range(RUNS)), strict=True)
        executor.shutdown()
    finally:
        context.close()
        logs.cleanup()
    print(json.dumps({"ready_s": round(statistics.median(runs), 3),
                      "runs_s": [round(r, 3) for r in runs],
                      "observed_s": round(statistics.median(observed), 3), "goal_s": GOAL_S}))


if __name__ == "__main__":
    main()
