"""Topic latency through the rclpy layer against the same through `ar4sim.graph` directly.

Messages are sensor_msgs/msg/JointState with 8 joints; latency is one-way, from the stamp taken
just before `publish` to the subscription callback (CLOCK_MONOTONIC, shared by the processes of a
host), each message sent only after the previous one arrived (local) or paced (remote), so that
none waits behind another. "local": publisher and subscription nodes of one process, an executor
spinning in a thread; "remote": the subscription in a second process. The two layers take turns,
round after round, in one run; each figure is the median over the rounds.
Prints one JSON line. Goal: local_overhead (rclpy p50 / graph p50 - 1) <= 0.20.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from typing import Any

import ar4sim.rclpy as rclpy
from ar4sim import graph
from ar4sim.rclpy.context import Context as RclpyContext
from ar4sim.rclpy.executors import SingleThreadedExecutor as RclpyExecutor
from ar4sim.rclpy.node import Node as RclpyNode
from ar4sim.rclpy.rosidl import interface_class
from system_rig import free_router, percentiles_us

JOINT_STATE = "sensor_msgs/msg/JointState"
NAMES = [f"joint_{i}" for i in range(1, 9)]
ROUNDS = 5
LOCAL_SAMPLES = 1500
REMOTE_SAMPLES = 600
WARMUP = 100  # the first samples of a round warm caches up and are not counted
REMOTE_PERIOD_S = 0.002
TOPICS = {"graph": "/bench/rclpy_vs_graph/graph", "rclpy": "/bench/rclpy_vs_graph/rclpy"}


def stamp(msg: Any) -> Any:
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(time.monotonic_ns(), 1_000_000_000)
    return msg


def latency_ns(msg: Any) -> int:
    sent = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
    return time.monotonic_ns() - sent


class Recorder:
    """A subscription callback that records latencies and signals each arrival."""

    def __init__(self) -> None:
        self.latencies: list[int] = []
        self.arrived = threading.Event()

    def __call__(self, msg: Any) -> None:
        """Record the latency of `msg`."""
        self.latencies.append(latency_ns(msg))
        self.arrived.set()


def spinning(spin_once: Callable[[], Any]) -> Callable[[], None]:
    """Spin in a thread until the returned function is called."""
    stop = threading.Event()

    def loop() -> None:
        while not stop.is_set():
            spin_once()

    thread = threading.Thread(target=loop, daemon=True)
    thread.start()

    def halt() -> None:
        stop.set()
        thread.join()

    return halt


class GraphSide:
    """Publisher (and subscription) on one `ar4sim.graph` Context."""

    def __init__(self, ctx: graph.Context, topic: str, subscribe: bool) -> None:
        self.node = graph.Node(ctx, "bench_graph_side")
        self.recorder = Recorder()
        self.executor = graph.SingleThreadedExecutor()
        if subscribe:
            self.node.create_subscription(JOINT_STATE, topic, self.recorder, 10)
        self.pub = self.node.create_publisher(JOINT_STATE, topic, 10)
        self.msg = ctx.store.new(JOINT_STATE, name=NAMES, position=[0.1 * i for i in range(8)],
                                 velocity=[0.0] * 8, effort=[0.0] * 8)
        self.executor.add_node(self.node)
        self.halt = spinning(lambda: self.executor.spin_once(0.05))

    def matched(self) -> int:
        """Return how many subscriptions of other processes the publisher has."""
        return int(self.pub._remote_matched)

    def publish(self) -> None:
        """Stamp the message and publish it."""
        self.pub.publish(stamp(self.msg))

    def close(self) -> None:
        """Stop spinning and leave the graph."""
        self.halt()
        self.executor.shutdown()
        self.node.destroy_node()


class RclpySide:
    """Publisher (and subscription) through the rclpy layer, on one rclpy Context."""

    def __init__(self, context: Any, topic: str, subscribe: bool) -> None:
        joint_state = interface_class(JOINT_STATE)
        self.node = RclpyNode("bench_rclpy_side", context=context)
        self.recorder = Recorder()
        self.executor = RclpyExecutor(context=context)
        if subscribe:
            self.node.create_subscription(joint_state, topic, self.recorder, 10)
        self.pub = self.node.create_publisher(joint_state, topic, 10)
        self.msg = joint_state(name=NAMES, position=[0.1 * i for i in range(8)],
                               velocity=[0.0] * 8, effort=[0.0] * 8)
        self.executor.add_node(self.node)
        self.halt = spinning(lambda: self.executor.spin_once(timeout_sec=0.05))

    def matched(self) -> int:
        """Return how many subscriptions the publisher has."""
        return int(self.pub.get_subscription_count())

    def publish(self) -> None:
        """Stamp the message and publish it."""
        self.pub.publish(stamp(self.msg))

    def close(self) -> None:
        """Stop spinning and leave the graph."""
        self.halt()
        self.executor.shutdown()
        self.node.destroy_node()


def local_round(side: GraphSide | RclpySide) -> tuple[float, float]:
    """Send LOCAL_SAMPLES one by one, each after the previous one arrived."""
    recorder = side.recorder
    recorder.latencies.clear()
    for _ in range(LOCAL_SAMPLES):
        recorder.arrived.clear()
        side.publish()
        recorder.arrived.wait(1.0)
    return percentiles_us(recorder.latencies[WARMUP:])


def medians(rounds: list[tuple[float, float]], prefix: str) -> dict[str, float]:
    return {
        f"{prefix}_p50_us": round(statistics.median(r[0] for r in rounds), 1),
        f"{prefix}_p99_us": round(statistics.median(r[1] for r in rounds), 1),
    }


def local(ctx: graph.Context, context: Any) -> dict[str, float]:
    sides: dict[str, GraphSide | RclpySide] = {
        "graph": GraphSide(ctx, "/bench/rclpy_vs_graph/local_graph", subscribe=True),
        "rclpy": RclpySide(context, "/bench/rclpy_vs_graph/local_rclpy", subscribe=True),
    }
    rounds: dict[str, list[tuple[float, float]]] = {"graph": [], "rclpy": []}
    try:
        for _ in range(ROUNDS):
            for layer, side in sides.items():
                rounds[layer].append(local_round(side))
    finally:
        for side in sides.values():
            side.close()
    return {**medians(rounds["graph"], "graph_local"), **medians(rounds["rclpy"], "rclpy_local")}


def child() -> None:
    """Subscribe through both layers; print every latency, by layer and round, when told."""
    with graph.Context() as ctx:
        context = RclpyContext()
        rclpy.init(context=context)
        by_round: dict[str, dict[str, list[int]]] = {"graph": {}, "rclpy": {}}

        def recorder(layer: str) -> Callable[[Any], None]:
            def on_msg(msg: Any) -> None:
                lat = latency_ns(msg)
                by_round[layer].setdefault(msg.header.frame_id, []).append(lat)
            return on_msg

        graph_node = graph.Node(ctx, "bench_remote_graph")
        graph_node.create_subscription(JOINT_STATE, TOPICS["graph"], recorder("graph"), 10)
        graph_executor = graph.SingleThreadedExecutor()
        graph_executor.add_node(graph_node)
        rclpy_node = RclpyNode("bench_remote_rclpy", context=context)
        rclpy_node.create_subscription(
            interface_class(JOINT_STATE), TOPICS["rclpy"], recorder("rclpy"), 10)
        rclpy_executor = RclpyExecutor(context=context)
        rclpy_executor.add_node(rclpy_node)
        halts = [spinning(lambda: graph_executor.spin_once(0.05)),
                 spinning(lambda: rclpy_executor.spin_once(timeout_sec=0.05))]
        print("ready", flush=True)
        sys.stdin.readline()  # every round was sent
        time.sleep(0.3)
        for halt in halts:
            halt()
        print(json.dumps(by_round), flush=True)
        rclpy_executor.shutdown()
        graph_executor.shutdown()
        rclpy.shutdown(context=context)


def wait_matched(side: GraphSide | RclpySide) -> None:
    deadline = time.monotonic() + 10
    while side.matched() == 0 and time.monotonic() < deadline:
        time.sleep(0.01)


def remote(ctx: graph.Context, context: Any) -> dict[str, float]:
    proc = subprocess.Popen([sys.executable, __file__, "--child"], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True, env=dict(os.environ))
    assert proc.stdin is not None and proc.stdout is not None
    sides: dict[str, GraphSide | RclpySide] = {}
    try:
        assert proc.stdout.readline().strip() == "ready"
        sides["graph"] = GraphSide(ctx, TOPICS["graph"], subscribe=False)
        sides["rclpy"] = RclpySide(context, TOPICS["rclpy"], subscribe=False)
        for side in sides.values():
            wait_matched(side)
        for round_index in range(ROUNDS):
            for side in sides.values():
                side.msg.header.frame_id = str(round_index)
                for _ in range(REMOTE_SAMPLES):
                    side.publish()
                    time.sleep(REMOTE_PERIOD_S)  # pacing only: the stamp is taken at publish
        proc.stdin.write("sent\n")
        proc.stdin.flush()
        report = json.loads(proc.stdout.readline())
        proc.wait(10)
    finally:
        for side in sides.values():
            side.close()
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    out: dict[str, float] = {}
    for layer in ("graph", "rclpy"):
        rounds = [percentiles_us(report[layer][str(i)][WARMUP:]) for i in range(ROUNDS)]
        out.update(medians(rounds, f"{layer}_remote"))
        out[f"{layer}_remote_received"] = sum(len(v) for v in report[layer].values())
    return out


def main() -> None:
    os.environ.setdefault("AR4SIM_ROUTER", free_router())
    os.environ.setdefault("ROS_DOMAIN_ID", "232")
    result: dict[str, Any] = {"bench": "rclpy"}
    with graph.Context() as ctx:
        context = RclpyContext()
        rclpy.init(context=context)
        try:
            result.update(local(ctx, context))
            result.update(remote(ctx, context))
        finally:
            rclpy.shutdown(context=context)
    result["local_overhead"] = round(
        result["rclpy_local_p50_us"] / result["graph_local_p50_us"] - 1, 3)
    result["remote_overhead"] = round(
        result["rclpy_remote_p50_us"] / result["graph_remote_p50_us"] - 1, 3)
    result["rounds"] = ROUNDS
    print(json.dumps(result))


if __name__ == "__main__":
    if "--child" in sys.argv:
        child()
    else:
        main()
