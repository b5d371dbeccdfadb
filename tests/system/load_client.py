"""A client process for the load and fault tests: it drives both arms' servers through the graph.

    python load_client.py load SECONDS GOALS   # calls at 50 Hz and GOALS goals per arm, then a
                                              # JSON line of what happened
    python load_client.py check                # one call of each service timed, a goal per
                                              # arm carried out, the servers' active goals
    python load_client.py watch                # a JSON line per probe of the left arm, for ever

`load` prints `ready` once the servers are in its graph and starts on a line on its stdin (so
many clients start together); it prints `busy` once it has calls and an accepted goal in flight
(the moment a test may kill it), and at the end one JSON line: calls sent, answered, timed out,
refused, their errors, goals sent, their terminal statuses, and results that came twice or for
a goal it never sent. `watch` is a long-lived process of the graph: every probe says how many
/left nodes it sees and how a list_controllers call to /left ended, so a test can watch it lose
the world and find it again.
"""

from __future__ import annotations

import json
import math
import os
import sys
import threading
import time
from collections import Counter
from typing import Any

from ar4sim.graph import (
    ActionClient,
    Context,
    Future,
    GoalStatus,
    Node,
    ServiceTimeoutError,
    ServiceUnavailableError,
    qos_profile_action_status_default,
)

NAMESPACES = ("/left", "/right")
JOINTS = [f"joint_{i}" for i in range(1, 7)]
FJT = "control_msgs/action/FollowJointTrajectory"
LIST_CONTROLLERS = "controller_manager_msgs/srv/ListControllers"
GET_PARAMETERS = "rcl_interfaces/srv/GetParameters"
CALL_RATE_HZ = 50.0
CALL_TIMEOUT_S = 1.0
# A goal's result comes when the goal ends: its own length, or when a later goal preempts it.
RESULT_WAIT_S = 15.0


class Tally:
    """What the calls and goals of this process came to, counted from any thread."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.counts: Counter[str] = Counter()
        self.errors: Counter[str] = Counter()
        self.statuses: Counter[str] = Counter()
        self.pending: set[Future[Any]] = set()
        self.sent_goals: set[bytes] = set()
        self.results: Counter[bytes] = Counter()
        self.unknown_results = 0
        self.last_end = self.last_result = 0.0
        # The first message of each kind of clean failure, to show what the servers said.
        self.samples: dict[str, str] = {}

    def add(self, key: str, n: int = 1) -> None:
        with self.lock:
            self.counts[key] += n

    def call_done(self, future: Future[Any]) -> None:
        error = future.exception()
        with self.lock:
            self.last_end = time.monotonic()
            self.pending.discard(future)
            if error is None:
                self.counts["answered"] += 1
            elif isinstance(error, ServiceUnavailableError):
                self.counts["unavailable"] += 1
                self.samples.setdefault("unavailable", str(error))
            elif isinstance(error, ServiceTimeoutError):
                self.counts["timed_out"] += 1
                self.samples.setdefault("timed_out", str(error))
            elif "queue is full" in str(error):
                # The server's documented answer to more requests than its queue holds.
                self.counts["refused_queue_full"] += 1
            else:
                self.errors[f"{type(error).__name__}: {error}"] += 1

    def report(self) -> dict[str, Any]:
        with self.lock:
            twice = sum(1 for n in self.results.values() if n > 1)
            missing = len(self.sent_goals - set(self.results))
            return {
                **self.counts,
                "errors": dict(self.errors),
                "statuses": dict(self.statuses),
                "results_twice": twice,
                "results_unknown": self.unknown_results,
                "goals_without_result": missing,
                "calls_pending": len(self.pending),
                "samples": dict(self.samples),
            }


def goal_message(store: Any, k: int) -> Any:
    """Return a short one-point trajectory, a different pose for each `k`, well inside limits."""
    positions = [0.2 * math.sin(k * 0.7 + j) for j in range(len(JOINTS))]
    point = store.new(
        "trajectory_msgs/msg/JointTrajectoryPoint",
        positions=positions,
        time_from_start=store.new("builtin_interfaces/msg/Duration", sec=0, nanosec=400_000_000),
    )
    trajectory = store.new("trajectory_msgs/msg/JointTrajectory", joint_names=JOINTS,
                           points=[point])
    return store.new(f"{FJT}_Goal", trajectory=trajectory)


class Arm:
    """One arm's two services and its trajectory action, as this process uses them."""

    def __init__(self, node: Node, ns: str, tally: Tally, goals: int, seed: int) -> None:
        self.tally = tally
        self.store = node.context.store
        self.list_controllers = node.create_client(LIST_CONTROLLERS,
                                                   f"{ns}/controller_manager/list_controllers")
        self.get_parameters = node.create_client(
            GET_PARAMETERS, f"{ns}/joint_trajectory_controller/get_parameters")
        self.action = ActionClient(node, FJT, f"{ns}/joint_trajectory_controller/"
                                   "follow_joint_trajectory")
        self.goals_left = goals
        self.seed = seed
        self.accepted = threading.Event()

    def wait(self, timeout_s: float) -> bool:
        return (self.list_controllers.wait_for_service(timeout_s)
                and self.get_parameters.wait_for_service(timeout_s)
                and self.action.wait_for_server(timeout_s))

    def call(self) -> None:
        for client, request in (
            (self.list_controllers, self.list_controllers.new_request()),
            (self.get_parameters, self.get_parameters.new_request(names=["joints"])),
        ):
            future = client.call_async(request, timeout_s=CALL_TIMEOUT_S)
            with self.tally.lock:
                self.tally.counts["calls_sent"] += 1
                self.tally.pending.add(future)
            future.add_done_callback(self.tally.call_done)

    def send_goal(self) -> None:
        """Send the next goal; once it is accepted, the one after it (which preempts it)."""
        if self.goals_left <= 0:
            return
        self.goals_left -= 1
        self.tally.add("goals_sent")
        goal = goal_message(self.store, self.seed * 100 + self.goals_left)
        self.action.send_goal_async(goal).add_done_callback(self._on_response)

    def _on_response(self, future: Future[Any]) -> None:
        tally = self.tally
        error = future.exception()
        if error is not None:
            if "queue is full" in str(error):
                # Refused, not lost: the server says it never took the goal. It is sent
                # again a little later, so the goals a client carries out stay as many.
                tally.add("goals_refused_queue_full")
                self.goals_left += 1
                threading.Timer(0.05, self.send_goal).start()
                return
            else:
                tally.add("goal_send_failed")
                with tally.lock:
                    tally.errors[f"send_goal {type(error).__name__}: {error}"] += 1
            return
        handle = future.result()
        assert handle is not None
        if not handle.accepted:
            tally.add("goals_rejected")
            return
        tally.add("goals_accepted")
        with tally.lock:
            tally.sent_goals.add(handle.goal_id)
        self.accepted.set()
        goal_id = handle.goal_id

        def on_result(done: Future[Any]) -> None:
            exc = done.exception()
            with tally.lock:
                tally.last_end = tally.last_result = time.monotonic()
                if goal_id not in tally.sent_goals:
                    tally.unknown_results += 1
                tally.results[goal_id] += 1
                if exc is not None:
                    tally.errors[f"get_result {type(exc).__name__}: {exc}"] += 1
                    return
                response: Any = done.result()
                tally.statuses[GoalStatus(int(response.status)).name] += 1

        handle.get_result_async().add_done_callback(on_result)
        self.send_goal()


def run_load(seconds: float, goals: int) -> int:
    tally = Tally()
    with Context() as ctx:
        node = Node(ctx, f"load_client_{os.getpid()}")
        seed = int(time.monotonic_ns() % 997)
        arms = [Arm(node, ns, tally, goals, seed + i) for i, ns in enumerate(NAMESPACES)]
        for arm in arms:
            if not arm.wait(10.0):
                print(json.dumps({"fatal": "the arms' servers are not in the graph"}), flush=True)
                return 2
        # All clients of a test start their load together, once every one of them is ready.
        print("ready", flush=True)
        sys.stdin.readline()
        for arm in arms:
            arm.send_goal()
        period = 1.0 / CALL_RATE_HZ
        start = next_at = time.monotonic()
        announced = False
        while time.monotonic() - start < seconds:
            for arm in arms:
                arm.call()
            if not announced and all(a.accepted.is_set() for a in arms):
                print("busy", flush=True)
                announced = True
            next_at += period
            delay = next_at - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            else:
                tally.add("ticks_late")
                next_at = time.monotonic()  # a starved process skips, it does not burst
        loop_end = time.monotonic()
        # Every call ends by its timeout; every accepted goal by its end or a preemption.
        deadline = time.monotonic() + RESULT_WAIT_S
        while time.monotonic() < deadline:
            report = tally.report()
            answered = sum(report.get(k, 0) for k in (
                "goals_accepted", "goals_rejected", "goals_refused_queue_full",
                "goal_send_failed"))
            if report["calls_pending"] == 0 and report["goals_without_result"] == 0 and all(
                    a.goals_left == 0 for a in arms) and report.get("goals_sent", 0) == answered:
                break
            time.sleep(0.05)
        report = tally.report()
        report["elapsed_s"] = round(time.monotonic() - start, 2)
        report["drain_s"] = round(tally.last_end - loop_end, 2)
        report["last_result_s"] = round(tally.last_result - loop_end, 2)
        print(json.dumps(report), flush=True)
    return 0


def run_check() -> int:
    """Time one call of each service, carry one goal per arm out, read what the servers hold."""
    report: dict[str, Any] = {"calls_s": {}, "goals": {}, "active_goals": {}}
    with Context() as ctx:
        node = Node(ctx, f"load_check_{os.getpid()}")
        statuses: dict[str, Any] = {}
        arms = []
        for i, ns in enumerate(NAMESPACES):
            arm = Arm(node, ns, Tally(), 0, i)
            if not arm.wait(10.0):
                print(json.dumps({"fatal": f"{ns}'s servers are not in the graph"}), flush=True)
                return 2
            arms.append((ns, arm))
        for _ns, arm in arms:
            for client, request in (
                (arm.list_controllers, arm.list_controllers.new_request()),
                (arm.get_parameters, arm.get_parameters.new_request(names=["joints"])),
            ):
                started = time.monotonic()
                try:
                    client.call(request, timeout_s=5.0)
                    took: Any = round(time.monotonic() - started, 3)
                except ServiceTimeoutError as exc:
                    took = f"{type(exc).__name__}: {exc}"
                report["calls_s"][client.service_name] = took
        for ns, arm in arms:
            started = time.monotonic()
            try:
                result = arm.action.send_goal(goal_message(arm.store, 7), timeout_s=10.0)
                report["goals"][ns] = [GoalStatus(int(result.status)).name,
                                       round(time.monotonic() - started, 3)]
            except Exception as exc:  # noqa: BLE001 - reported for the test to show
                report["goals"][ns] = [f"{type(exc).__name__}: {exc}", None]
        # The status topic is transient-local: the latest list of every goal a server holds.
        got = threading.Event()
        for ns, _arm in arms:
            def on_status(msg: Any, ns: str = ns) -> None:
                statuses[ns] = msg
                if len(statuses) == len(arms):
                    got.set()
            node.create_subscription(
                "action_msgs/msg/GoalStatusArray",
                f"{ns}/joint_trajectory_controller/follow_joint_trajectory/_action/status",
                on_status, qos_profile_action_status_default)
        from ar4sim.graph import SingleThreadedExecutor

        executor = SingleThreadedExecutor()
        executor.add_node(node)
        deadline = time.monotonic() + 5.0
        while not got.is_set() and time.monotonic() < deadline:
            executor.spin_once(0.1)
        for ns in NAMESPACES:
            msg = statuses.get(ns)
            report["active_goals"][ns] = None if msg is None else sum(
                1 for st in msg.status_list if GoalStatus(int(st.status)).is_active)
            report.setdefault("known_goals", {})[ns] = (
                None if msg is None else len(msg.status_list))
    print(json.dumps(report), flush=True)
    return 0


def run_watch() -> int:
    with Context() as ctx:
        node = Node(ctx, "load_watcher")
        client = node.create_client(LIST_CONTROLLERS, "/left/controller_manager/list_controllers")
        while True:
            left = sorted(n for n in ctx.graph.node_names() if n.startswith("/left/"))
            started = time.monotonic()
            try:
                response = client.call(client.new_request(), timeout_s=CALL_TIMEOUT_S)
                call = f"ok {len(response.controller)} controllers"
            except ServiceTimeoutError as exc:  # its subclass ServiceUnavailableError too
                call = f"{type(exc).__name__}: {exc}"
            line = {"left_nodes": len(left), "call": call,
                    "call_s": round(time.monotonic() - started, 3),
                    "holds_router": ctx.holds_router}
            print(json.dumps(line), flush=True)
            time.sleep(0.2)


def main(argv: list[str]) -> int:
    if argv[:1] == ["load"] and len(argv) == 3:
        return run_load(float(argv[1]), int(argv[2]))
    if argv == ["check"]:
        return run_check()
    if argv == ["watch"]:
        return run_watch()
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
