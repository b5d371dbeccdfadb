"""MoveIt Servo on the one-arm sim: its compute per cycle, command→motion latency, speed tracking.

`cycle_ms_p50/p99` time the servo computation (`ServoLoop.cycle`: Jacobian step, singularity
and limit scaling, smoothing, output window) of the shipped moveit_servo.yaml in this
process, paced at the config's 25 Hz and at 100 Hz (publish_period 0.01 s), twisting the arm
through a well-conditioned region.

Then the shipped launches, each a child process on a graph of the bench's own:
`annin_ar4_gazebo gazebo.launch.py` (the world at its file's real-time factor, 1.0) and
`annin_ar4_moveit_config moveit.launch.py use_sim_time:=True moveit_servo:=True`; this process
is the client. `latency_ms_p50`: from a +y twist published (at rest) to the arrival of the
first /joint_states whose positions moved, in sim time (the bench node's clock, which stamps
the twists) and wall time, median of LATENCY_TRIALS; `latency_beyond_expected_ms_p50` is that
less the config's max_expected_latency, which servo adds on purpose. `speed_error_fraction`: a
constant 0.02 m/s twist streamed at 20 Hz for 5 s; the tip speed from FK of /joint_states over its
steady part (the first second left out), |v − 0.02| / 0.02, in sim time (`_wall`: per wall
second). Prints one JSON line.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from ar4sim.description.srdf import parse_srdf
from ar4sim.description.urdf import parse_urdf
from ar4sim.description.xacro import process_xacro
from ar4sim.graph import Context, MultiThreadedExecutor, Node
from ar4sim.packages.index import get_package_share_directory
from ar4sim.parameter_tree import flatten
from ar4sim.servo.commands import CommandType, TwistCommand
from ar4sim.servo.loop import ServoLoop
from ar4sim.servo.parameters import read_parameters
from ar4sim.servo.robot import ServoRobot
from ar4sim.servo.servo import Servo
from startup import isolate_graph  # siblings; `python bench/servo.py` puts bench/ first
from system_rig import Launch

GROUP = "ar_manipulator"
JOINTS = [f"joint_{i}" for i in range(1, 7)]
READY = [0.0, 0.3, -0.5, 0.0, 0.8, 0.0]
SPEED_M_S = 0.02
STREAM_HZ = 20.0
TRACK_S = 5.0
SKIP_S = 1.0
LATENCY_TRIALS = 5
CYCLE_SECONDS = 8.0
MOVED_RAD = 1e-5
SERVO_READY = "Servo initialized successfully"


def shipped_flat() -> dict[str, Any]:
    import yaml

    path = get_package_share_directory("annin_ar4_moveit_config") / "config" / "moveit_servo.yaml"
    return flatten(yaml.safe_load(path.read_text()), "moveit_servo")


def servo_robot() -> ServoRobot:
    urdf = get_package_share_directory("annin_ar4_description") / "urdf" / "ar.urdf.xacro"
    srdf = get_package_share_directory("annin_ar4_moveit_config") / "srdf" / "ar.srdf.xacro"
    return ServoRobot(parse_urdf(process_xacro(Path(urdf), {"ar_model": "mk3"})),
                      parse_srdf(process_xacro(Path(srdf), {"name": "mk3"})), GROUP)


def percentile(values: list[float], fraction: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(fraction * len(ordered)))]


def cycle_times(robot: ServoRobot, period_s: float) -> dict[str, float]:
    """Time ServoLoop.cycle at `period_s`, twisting along ±y (reversing every 2 s)."""
    flat = shipped_flat()
    flat["moveit_servo.publish_period"] = period_s
    loop = ServoLoop(Servo(read_parameters(flat), robot))
    loop.switch_command_type(int(CommandType.TWIST))
    q = np.array(READY)
    times: list[float] = []
    start = time.perf_counter()
    cycles = int(CYCLE_SECONDS / period_s)
    for i in range(cycles):
        now = i * period_s
        sign = 1.0 if int(now / 2.0) % 2 == 0 else -1.0
        loop.receive(TwistCommand(now, "base_link",
                                  np.array([0.0, sign * SPEED_M_S, 0.0, 0.0, 0.0, 0.0])))
        began = time.perf_counter()
        out = loop.cycle(q, now)
        times.append(time.perf_counter() - began)
        if out.state is not None:
            q = out.state.positions
        delay = start + (i + 1) * period_s - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
    return {"p50": percentile(times, 0.5) * 1e3, "p99": percentile(times, 0.99) * 1e3,
            "cycles": cycles}


class Client:
    """The bench's node on the launches' graph: joint states in, twists out (sim-time stamps)."""

    def __init__(self) -> None:
        self.context = Context()
        self.node = Node(self.context, "servo_bench", parameter_overrides={"use_sim_time": True})
        self.store = self.context.store
        self.states: list[tuple[float, float, np.ndarray]] = []
        """(wall perf_counter s, this node's sim clock s, arm positions) at each arrival."""
        self._lock = threading.Lock()
        self.node.create_subscription("sensor_msgs/msg/JointState", "/joint_states",
                                      self._on_state, 50)
        self.statuses: list[int] = []
        self.node.create_subscription("moveit_msgs/msg/ServoStatus", "/servo_node/status",
                                      lambda m: self.statuses.append(int(m.code)), 10)
        self.twist_pub = self.node.create_publisher("geometry_msgs/msg/TwistStamped",
                                                    "/servo_node/delta_twist_cmds", 10)
        self.trajectory_pub = self.node.create_publisher(
            "trajectory_msgs/msg/JointTrajectory", "/joint_trajectory_controller/joint_trajectory",
            10)
        self.executor = MultiThreadedExecutor(num_threads=4)
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()

    def _on_state(self, msg: Any) -> None:
        by_name = dict(zip(msg.name, msg.position, strict=True))
        if not all(j in by_name for j in JOINTS):
            return
        # Arrival on this node's own sim clock, the clock the twists are stamped with.
        sim_s = self.node.get_clock().now_ns() / 1e9
        with self._lock:
            self.states.append((time.perf_counter(), sim_s,
                                np.array([by_name[j] for j in JOINTS])))

    def latest(self) -> tuple[float, float, np.ndarray]:
        """Return the newest (wall s, sim s, positions)."""
        with self._lock:
            return self.states[-1]

    def since(self, wall_s: float) -> list[tuple[float, float, np.ndarray]]:
        """Return the states that arrived at or after perf_counter `wall_s`."""
        with self._lock:
            return [s for s in self.states if s[0] >= wall_s]

    def twist(self, vy: float) -> float:
        """Publish a +y twist stamped now (sim); return that stamp."""
        s, now = self.store, self.node.get_clock().now()
        self.twist_pub.publish(s.new(
            "geometry_msgs/msg/TwistStamped",
            header=s.new("std_msgs/msg/Header", stamp=now.to_msg(), frame_id="base_link"),
            twist=s.new("geometry_msgs/msg/Twist", linear=s.new("geometry_msgs/msg/Vector3",
                                                                y=vy))))
        return now.nanoseconds / 1e9

    def move_to(self, goal: list[float], seconds: int) -> None:
        """Send the arm to `goal` through its trajectory controller's topic."""
        s = self.store
        point = s.new("trajectory_msgs/msg/JointTrajectoryPoint", positions=goal,
                      time_from_start=s.new("builtin_interfaces/msg/Duration", sec=seconds))
        self.trajectory_pub.publish(s.new("trajectory_msgs/msg/JointTrajectory",
                                          joint_names=JOINTS, points=[point]))

    def switch_to_twist(self) -> None:
        """Make servo follow twists; raise where it does not answer or refuses."""
        client = self.node.create_client("moveit_msgs/srv/ServoCommandType",
                                         "/servo_node/switch_command_type")
        if not client.wait_for_service(timeout_s=20.0):
            raise RuntimeError("no /servo_node/switch_command_type")
        if not client.call(client.new_request(command_type=int(CommandType.TWIST)),
                           timeout_s=10.0).success:
            raise RuntimeError("servo refused TWIST")

    def close(self) -> None:
        """Leave the graph."""
        self.executor.shutdown()
        self.context.close()


def wait_until(condition: Any, timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            raise RuntimeError(f"timed out waiting for {what}")
        time.sleep(0.02)


def settle(client: Client, seconds: float = 1.5) -> None:
    """Wait until the arm has not moved for a while (servo halted, controller done)."""
    wait_until(lambda: len(client.states) > 0, 30.0, "joint states")
    quiet_since = time.perf_counter()
    reference = client.latest()[2]
    deadline = time.monotonic() + 20.0
    while time.perf_counter() - quiet_since < seconds and time.monotonic() < deadline:
        time.sleep(0.05)
        q = client.latest()[2]
        if np.abs(q - reference).max() > MOVED_RAD:
            reference, quiet_since = q, time.perf_counter()


def latency_trial(client: Client, direction: float) -> tuple[float, float]:
    """Return (sim ms, wall ms) from a twist at rest to the first joint state that moved."""
    settle(client)
    _, _, q0 = client.latest()
    sent_wall = time.perf_counter()
    sent_stamp = client.twist(direction * SPEED_M_S)
    moved: tuple[float, float, np.ndarray] | None = None
    deadline = time.perf_counter() + 3.0
    while moved is None and time.perf_counter() < deadline:
        time.sleep(1.0 / STREAM_HZ)
        client.twist(direction * SPEED_M_S)
        moved = next((s for s in client.since(sent_wall)
                      if np.abs(s[2] - q0).max() > MOVED_RAD), None)
    if moved is None:
        raise RuntimeError(f"the arm did not move within 3 s of a twist stamped {sent_stamp} s "
                           f"(servo's last statuses: {client.statuses[-5:]})")
    return (moved[1] - sent_stamp) * 1e3, (moved[0] - sent_wall) * 1e3


def tracking(client: Client, robot: ServoRobot) -> dict[str, float]:
    """Stream +y at 0.02 m/s for TRACK_S; return the speed error in sim and wall time."""
    settle(client)
    began = time.perf_counter()
    while time.perf_counter() - began < TRACK_S:
        client.twist(SPEED_M_S)
        time.sleep(1.0 / STREAM_HZ)
    states = client.since(began + SKIP_S)
    states = [s for s in states if s[0] <= began + TRACK_S]
    first, last = states[0], states[-1]
    dy = (robot.tip_pose(last[2])[:3, 3] - robot.tip_pose(first[2])[:3, 3])[1]
    sim_speed = dy / (last[1] - first[1])
    wall_speed = dy / (last[0] - first[0])
    return {"sim": abs(sim_speed - SPEED_M_S) / SPEED_M_S,
            "wall": abs(wall_speed - SPEED_M_S) / SPEED_M_S,
            "rtf": (last[1] - first[1]) / (last[0] - first[0])}


def main() -> int:
    isolate_graph()
    robot = servo_robot()
    at_25 = cycle_times(robot, 0.04)
    at_100 = cycle_times(robot, 0.01)
    with Launch(["annin_ar4_gazebo", "gazebo.launch.py"], real_time_factor=None) as world:
        world.wait_ready(120.0)
        with Launch(["annin_ar4_moveit_config", "moveit.launch.py", "use_sim_time:=True",
                     "moveit_servo:=True"], real_time_factor=None) as moveit:
            client = Client()
            try:
                moveit.output.wait_for(SERVO_READY, 120.0)
                wait_until(lambda: len(client.states) > 0, 30.0, "joint states")
                client.move_to(READY, 2)
                wait_until(lambda: np.allclose(client.latest()[2], READY, atol=2e-3), 30.0,
                           "the ready pose")
                client.switch_to_twist()
                trials = [latency_trial(client, 1.0 if i % 2 == 0 else -1.0)
                          for i in range(LATENCY_TRIALS)]
                speed = tracking(client, robot)
            finally:
                client.close()
    latency_sim_ms = statistics.median(t[0] for t in trials)
    # Servo stamps each new point `max_expected_latency` ahead, so the controller starts it that
    # much later by design; what is left is what the loop, the graph and the controller add.
    expected_ms = 1000.0 * float(shipped_flat()["moveit_servo.max_expected_latency"])
    print(json.dumps({
        "cycle_ms_p50": {"25hz": round(at_25["p50"], 3), "100hz": round(at_100["p50"], 3)},
        "cycle_ms_p99": {"25hz": round(at_25["p99"], 3), "100hz": round(at_100["p99"], 3)},
        "latency_ms_p50": {"sim": round(latency_sim_ms, 1),
                           "wall": round(statistics.median(t[1] for t in trials), 1)},
        "max_expected_latency_ms": expected_ms,
        "latency_beyond_expected_ms_p50": round(latency_sim_ms - expected_ms, 1),
        "latency_trials": LATENCY_TRIALS,
        "publish_period_ms": 40.0,
        "speed_error_fraction": round(speed["sim"], 4),
        "speed_error_fraction_wall": round(speed["wall"], 4),
        "real_time_factor": round(speed["rtf"], 3),
        # The machine's load while measuring: the p99s suffer first on a shared machine.
        "load_average_1min": round(os.getloadavg()[0], 2),
        "cpus": os.cpu_count(),
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main())
