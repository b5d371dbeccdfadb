"""Latency and throughput of topic delivery: two nodes of one process, and two processes.

Messages are sensor_msgs/msg/JointState with 8 joints. Latency is one-way, from `publish` to the
subscription callback (CLOCK_MONOTONIC, shared by the processes of a host), with messages paced so
none waits behind another; throughput is a burst, counted where it is received.
The same two processes also time a bare Zenoh put of 8 bytes (`xproc_zenoh_*`): the floor that
the machine and Zenoh give, whatever the graph does on top.
Prints one JSON line. Goals: inproc_p99_us <= 100, xproc_p99_us <= 1000,
inproc_msgs_per_s >= 50000.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import threading
import time
from typing import Any

from ar4sim.graph import Context, Node, QoSProfile, SingleThreadedExecutor
from system_rig import free_router, percentiles_us

JOINT_STATE = "sensor_msgs/msg/JointState"
LATENCY_SAMPLES = 3000
BURST = 30000
XPROC_LATENCY_SAMPLES = 1500
INPROC_RUNS = 3
XPROC_PERIOD_S = 0.002
QUEUE = QoSProfile(depth=BURST)
RAW_KEY = "ar4sim_bench/raw"


def joint_state(ctx: Context, seq: int) -> Any:
    msg = ctx.store.new(
        JOINT_STATE,
        name=[f"joint_{i}" for i in range(1, 9)],
        position=[0.1 * i for i in range(8)],
        velocity=[0.0] * 8,
        effort=[0.0] * 8,
    )
    msg.header.frame_id = str(seq)
    return msg


def stamp(msg: Any) -> Any:
    now = time.monotonic_ns()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(now, 1_000_000_000)
    return msg


def sent_ns(msg: Any) -> int:
    return int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)


def percentiles(latencies_ns: list[int]) -> tuple[float, float]:
    p50, p99 = percentiles_us(latencies_ns)
    return round(p50, 1), round(p99, 1)


class Receiver:
    """A subscription that records one-way latencies and counts arrivals."""

    def __init__(self, node: Node, topic: str) -> None:
        self.latencies: list[int] = []
        self.count = 0
        self.first_ns = 0
        self.last_ns = 0
        self.arrived = threading.Event()
        node.create_subscription(JOINT_STATE, topic, self.on_msg, QUEUE)

    def on_msg(self, msg: Any) -> None:
        """Record the arrival of `msg`."""
        now = time.monotonic_ns()
        self.latencies.append(now - sent_ns(msg))
        if self.count == 0:
            self.first_ns = now
        self.count += 1
        self.last_ns = now
        self.arrived.set()


def spin_thread(executor: SingleThreadedExecutor, stop: threading.Event) -> threading.Thread:
    def loop() -> None:
        while not stop.is_set():
            executor.spin_once(0.05)

    thread = threading.Thread(target=loop, daemon=True)
    thread.start()
    return thread


def inproc(ctx: Context, run: int) -> dict[str, float]:
    talker = Node(ctx, f"bench_talker_{run}")
    listener = Node(ctx, f"bench_listener_{run}")
    receiver = Receiver(listener, "/bench/inproc")
    pub = talker.create_publisher(JOINT_STATE, "/bench/inproc", QUEUE)
    executor = SingleThreadedExecutor()
    executor.add_node(listener)
    stop = threading.Event()
    thread = spin_thread(executor, stop)
    msg = joint_state(ctx, 0)
    for _ in range(LATENCY_SAMPLES):
        receiver.arrived.clear()
        pub.publish(stamp(msg))
        receiver.arrived.wait(1.0)
    p50, p99 = percentiles(receiver.latencies[200:])  # the first ones warm caches up
    receiver.count = 0
    started = time.monotonic_ns()
    for _ in range(BURST):
        pub.publish(stamp(msg))
    deadline = time.monotonic() + 10
    while receiver.count < BURST and time.monotonic() < deadline:
        time.sleep(0.001)
    rate = receiver.count / ((receiver.last_ns - started) / 1e9)
    stop.set()
    thread.join()
    executor.shutdown()
    talker.destroy_node()
    listener.destroy_node()
    return {"inproc_p50_us": p50, "inproc_p99_us": p99, "inproc_msgs_per_s": round(rate)}


def child() -> None:
    """Receive in a second process; print the latencies of the paced part and the burst rate."""
    with Context() as ctx:
        node = Node(ctx, "bench_remote_listener")
        receiver = Receiver(node, "/bench/xproc")
        raw: list[int] = []
        raw_sub = ctx.session.declare_subscriber(
            RAW_KEY,
            lambda s: raw.append(
                time.monotonic_ns() - int.from_bytes(s.payload.to_bytes(), "little")
            ),
        )
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        stop = threading.Event()
        thread = spin_thread(executor, stop)
        print("ready", flush=True)
        sys.stdin.readline()  # the paced part is over
        paced = list(receiver.latencies)
        receiver.count = 0
        print("burst", flush=True)
        sys.stdin.readline()  # the burst was sent
        deadline = time.monotonic() + 5
        last = -1
        while receiver.count != last and time.monotonic() < deadline:
            last = receiver.count
            time.sleep(0.2)
        rate = receiver.count / max(1e-9, (receiver.last_ns - receiver.first_ns) / 1e9)
        stop.set()
        thread.join()
        raw_sub.undeclare()
        print(json.dumps({"latencies": paced, "burst_received": receiver.count,
                          "burst_rate": rate, "raw": raw}), flush=True)  # fmt: skip


def xproc(ctx: Context) -> dict[str, float]:
    proc = subprocess.Popen(
        [sys.executable, __file__, "--child"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        env=dict(os.environ),
    )
    assert proc.stdin is not None and proc.stdout is not None
    try:
        assert proc.stdout.readline().strip() == "ready"
        talker = Node(ctx, "bench_remote_talker")
        pub = talker.create_publisher(JOINT_STATE, "/bench/xproc", QUEUE)
        ctx.graph.wait_for_subscriptions("/bench/xproc", 10.0)
        deadline = time.monotonic() + 10
        while not pub._remote_matched and time.monotonic() < deadline:
            time.sleep(0.01)
        for _ in range(XPROC_LATENCY_SAMPLES):
            ctx.session.put(RAW_KEY, time.monotonic_ns().to_bytes(8, "little"))
            time.sleep(XPROC_PERIOD_S)
        msg = joint_state(ctx, 0)
        for _ in range(XPROC_LATENCY_SAMPLES):
            pub.publish(stamp(msg))
            time.sleep(XPROC_PERIOD_S)  # pacing only: the stamp is taken at publish
        time.sleep(0.2)
        proc.stdin.write("paced\n")
        proc.stdin.flush()
        assert proc.stdout.readline().strip() == "burst"
        for _ in range(BURST):
            pub.publish(stamp(msg))
        proc.stdin.write("sent\n")
        proc.stdin.flush()
        report = json.loads(proc.stdout.readline())
        proc.wait(10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    p50, p99 = percentiles(report["latencies"][100:])
    raw_p50, raw_p99 = percentiles(report["raw"][100:])
    return {
        "xproc_p50_us": p50,
        "xproc_p99_us": p99,
        "xproc_msgs_per_s": round(report["burst_rate"]),
        "xproc_burst_received": report["burst_received"],
        "xproc_zenoh_p50_us": raw_p50,
        "xproc_zenoh_p99_us": raw_p99,
    }


def main() -> None:
    os.environ.setdefault("AR4SIM_ROUTER", free_router())
    os.environ.setdefault("ROS_DOMAIN_ID", "231")
    with Context() as ctx:
        result: dict[str, Any] = {"bench": "graph"}
        # The in-process part is short: run it a few times and keep each figure's median, so
        # that one burst of load on a shared machine does not decide the figure.
        runs = [inproc(ctx, i) for i in range(INPROC_RUNS)]
        result.update({key: statistics.median(r[key] for r in runs) for key in runs[0]})
        result.update(xproc(ctx))
    result["burst"] = BURST
    print(json.dumps(result))


if __name__ == "__main__":
    if "--child" in sys.argv:
        child()
    else:
        main()
