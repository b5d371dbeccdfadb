"""A user's client of a running system, as its own process: it keeps arms moving and listens.

`python bench/arm_client.py /left /right --states /left --tf /right` sends each namespace's
joint_trajectory_controller one follow_joint_trajectory goal after another (a 2 s back-and-forth
trajectory of 4 points, every second arm starting the other way, the next sent when the last
one's result arrives), subscribes to the joint states and tf it is told to, prints `client ready`
once every arm has a goal accepted, and on SIGINT or SIGTERM prints one JSON line: goals that
succeeded and messages received per topic. Exits 1 if a goal was refused or did not succeed
(said on stderr, once per arm).
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import threading
from typing import Any

FJT = "control_msgs/action/FollowJointTrajectory"
JOINTS = [f"joint_{i}" for i in range(1, 7)]
TRAJECTORY_S = 2.0
SUCCEEDED = 4
"""action_msgs/msg/GoalStatus STATUS_SUCCEEDED."""


def trajectory(sign: float) -> dict[str, Any]:
    """Return a goal's trajectory: four points over TRAJECTORY_S, out to ±0.4 rad and back."""
    points = []
    for k in range(1, 5):
        q = [sign * 0.4 * math.sin(k * math.pi / 4) for _ in JOINTS]
        t = TRAJECTORY_S * k / 4
        points.append({"positions": q, "time_from_start": {
            "sec": int(t), "nanosec": int(round((t - int(t)) * 1e9))}})
    return {"trajectory": {"joint_names": JOINTS, "points": points}}


class Mover:
    """Keeps one arm following trajectories through its action, one goal after another."""

    def __init__(self, node: Any, namespace: str, first_sign: float,
                 stop: threading.Event) -> None:
        from ar4sim.graph import ActionClient
        from ar4sim.msgs.yaml import fill_message

        self.namespace = namespace
        self.client = ActionClient(
            node, FJT, f"{namespace}/joint_trajectory_controller/follow_joint_trajectory")
        self.stop = stop
        self.done = 0
        self.failed = False
        self.accepted = threading.Event()
        # Built once: with many arms the client shares the machine with the world it measures.
        self._goals = [fill_message(node.context.store, f"{FJT}_Goal", trajectory(sign))
                       for sign in (first_sign, -first_sign)]
        self._sent = 0

    def send(self) -> None:
        """Send the next goal; its result sends the one after."""
        if self.stop.is_set():
            return
        goal = self._goals[self._sent % 2]
        self._sent += 1
        self.client.send_goal_async(goal).add_done_callback(self._on_response)

    def _on_response(self, future: Any) -> None:
        if future.exception() is not None or not future.result().accepted:
            print(f"{self.namespace}: goal not accepted: {future.exception()}", file=sys.stderr)
            self.failed = True
            self.stop.set()
            return
        self.accepted.set()
        future.result().get_result_async().add_done_callback(self._on_result)

    def _on_result(self, future: Any) -> None:
        if self.stop.is_set():
            return  # the goals in flight end with the client's graph: no finding
        error = future.exception()
        status = None if error is not None else int(future.result().status)
        if status == SUCCEEDED:
            self.done += 1
        elif not self.failed:  # once per arm: a goal that did not succeed is a finding
            self.failed = True
            why = error or future.result().result.error_string
            print(f"{self.namespace}: goal ended with status {status}: {why}", file=sys.stderr)
        self.send()


def main(argv: list[str] | None = None) -> int:
    """Run the client until SIGINT or SIGTERM; print what it did."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("namespaces", nargs="+")
    parser.add_argument("--states", action="append", default=[], help="joint_states of NS")
    parser.add_argument("--tf", action="append", default=[], help="tf of NS")
    args = parser.parse_args(argv)

    from ar4sim.graph import Context, MultiThreadedExecutor, Node
    from ar4sim.graph.qos import qos_profile_sensor_data

    stop = threading.Event()
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stop.set())
    context = Context()
    node = Node(context, "bench_arm_client")
    received: dict[str, int] = {}

    def count(topic: str) -> Any:
        received[topic] = 0

        def on_message(_msg: Any) -> None:
            received[topic] += 1

        return on_message

    for ns in args.states:
        topic = f"{ns}/joint_states"
        node.create_subscription("sensor_msgs/msg/JointState", topic, count(topic),
                                 qos_profile_sensor_data)
    for ns in args.tf:
        topic = f"{ns}/tf"
        node.create_subscription("tf2_msgs/msg/TFMessage", topic, count(topic), 100)
    movers = [Mover(node, ns, 1.0 if i % 2 == 0 else -1.0, stop)
              for i, ns in enumerate(args.namespaces)]
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        for mover in movers:
            if not mover.client.wait_for_server(timeout_s=60):
                print(f"{mover.namespace}: no trajectory action server", file=sys.stderr)
                return 1
            mover.send()
        for mover in movers:
            while not mover.accepted.wait(0.1):
                if stop.is_set():
                    waiting = [m.namespace for m in movers if not m.accepted.is_set()]
                    print(f"stopped before every goal was accepted; no answer yet for {waiting}",
                          file=sys.stderr)
                    return 1
        print("client ready", flush=True)
        stop.wait()
        print(json.dumps({"goals_done": {m.namespace: m.done for m in movers},
                          "received": received}), flush=True)
        return 1 if any(m.failed for m in movers) else 0
    finally:
        stop.set()
        executor.shutdown()
        context.close()


if __name__ == "__main__":
    sys.exit(main())
