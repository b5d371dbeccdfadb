"""`annin_ar4_driver twin_follower`: a simulated AR4 that follows the real arm's measured joints.

`driver.launch.py sim_twin:=true` starts it beside a MuJoCo world holding a second AR4 under
`twin_namespace`. It reads the real arm's `/joint_states` (what the boards measured, published by
its joint state broadcaster) and, every `period`, sends the twin's trajectory controller one
point at those positions `lead` seconds ahead (later where the twin is far behind, so it catches
up at `catch_up_speed` rad/s instead of breaking its controller's path tolerance), and the
twin's gripper controller a goal whenever the measured jaw moved. It only listens to the real
arm: nothing it does reaches the driver's control loop, and a driver that stops publishing
leaves the twin holding its last pose.
"""

from __future__ import annotations

import math
import threading
import time
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.graph import Node
    from ar4sim.nodes.registry import RunContext

NODE_NAME = "twin_follower"
JOINT_STATE = "sensor_msgs/msg/JointState"
TRAJECTORY = "trajectory_msgs/msg/JointTrajectory"
GRIPPER_COMMAND = "control_msgs/action/GripperCommand"
STALE_LOG_EVERY_S = 5.0


def _namespace(value: str) -> str:
    """Return `value` as a namespace prefix: '' for the root, else '/name' without a trailing /."""
    value = value.strip().strip("/")
    return f"/{value}" if value else ""


class TwinFollower:
    """The node's state: the last measured joints and what was last sent to the twin."""

    def __init__(self, node: Node) -> None:
        from ar4sim.graph.action import ActionClient

        self.node = node
        self.log = node.get_logger()
        self.store = node.context.store
        prefix = str(node.declare_parameter("tf_prefix", "").value)
        source = str(node.declare_parameter("source_joint_states", "/joint_states").value)
        twin = _namespace(str(node.declare_parameter("twin_namespace", "/twin").value))
        self.period_s = float(node.declare_parameter("period", 0.05).value)
        # One point this far ahead: the twin's controller reaches each measured pose smoothly
        # instead of jumping, at the cost of trailing the real arm by about this much.
        self.lead_s = float(node.declare_parameter("lead", 0.1).value)
        self.stale_s = float(node.declare_parameter("stale_after", 0.5).value)
        self.catch_up = float(node.declare_parameter("catch_up_speed", 0.5).value)
        self.joints = [f"{prefix}joint_{i}" for i in range(1, 7)]
        gripper = bool(node.declare_parameter("include_gripper", True).value)
        self.jaw = f"{prefix}gripper_jaw1_joint" if gripper else ""
        self.jaw_step_m = 0.0005
        for name, value in (("period", self.period_s), ("lead", self.lead_s),
                            ("stale_after", self.stale_s), ("catch_up_speed", self.catch_up)):
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"parameter '{name}' is {value}: it must be a positive number")
        if not twin:
            raise ValueError("parameter 'twin_namespace' is empty: the twin needs a namespace of "
                             "its own (e.g. /twin), or it would command the real arm")
        self._lock = threading.Lock()
        self._measured: dict[str, float] = {}
        self._measured_at: float | None = None
        self._twin: dict[str, float] = {}
        self._sent_jaw: float | None = None
        self._stale_logged = 0.0
        self.trajectory = node.create_publisher(
            TRAJECTORY, f"{twin}/joint_trajectory_controller/joint_trajectory", 10)
        self.gripper = (ActionClient(node, GRIPPER_COMMAND,
                                     f"{twin}/gripper_controller/gripper_cmd")
                        if self.jaw else None)
        node.create_subscription(JOINT_STATE, source, self._on_joint_state, 10)
        node.create_subscription(JOINT_STATE, f"{twin}/joint_states", self._on_twin_state, 10)
        node.create_timer(self.period_s, self._tick)
        self.log.info(f"twin {twin} follows the measured joints on {source}")

    def _on_joint_state(self, msg: Any) -> None:
        values = {str(n): float(p) for n, p in zip(msg.name, msg.position, strict=False)}
        with self._lock:
            self._measured.update(values)
            if all(j in self._measured for j in self.joints):
                self._measured_at = time.monotonic()

    def _on_twin_state(self, msg: Any) -> None:
        values = {str(n): float(p) for n, p in zip(msg.name, msg.position, strict=False)}
        with self._lock:
            self._twin.update(values)

    def lead_for(self, positions: list[float], twin: dict[str, float]) -> float:
        """Return how far ahead to place `positions`: `lead`, or longer when the twin is far."""
        gaps = [abs(p - twin[j]) for j, p in zip(self.joints, positions, strict=True)
                if j in twin and math.isfinite(twin[j])]
        return max([self.lead_s] + [g / self.catch_up for g in gaps])

    def _tick(self) -> None:
        with self._lock:
            measured = dict(self._measured)
            twin = dict(self._twin)
            at = self._measured_at
        now = time.monotonic()
        if at is None or now - at > self.stale_s:
            # No fresh measurement: the twin keeps its last pose rather than guessing.
            if now - self._stale_logged > STALE_LOG_EVERY_S:
                self._stale_logged = now
                self.log.warn("no measured joint states of the real arm: the twin holds its pose")
            return
        positions = [measured[j] for j in self.joints]
        if not all(math.isfinite(p) for p in positions):
            return
        store = self.store
        lead = self.lead_for(positions, twin)
        seconds = int(lead)
        point = store.new("trajectory_msgs/msg/JointTrajectoryPoint", positions=positions,
                          time_from_start=store.new(
                              "builtin_interfaces/msg/Duration", sec=seconds,
                              nanosec=min(999_999_999, int(round((lead - seconds) * 1e9)))))
        # A zero stamp means "start now" to the trajectory controller, on whatever clock it runs.
        self.trajectory.publish(store.new(TRAJECTORY, joint_names=list(self.joints),
                                          points=[point]))
        jaw = measured.get(self.jaw) if self.jaw else None
        if (self.gripper is not None and jaw is not None and math.isfinite(jaw)
                and (self._sent_jaw is None or abs(jaw - self._sent_jaw) >= self.jaw_step_m)
                and self.gripper.server_is_ready()):
            goal = store.new(f"{GRIPPER_COMMAND}_Goal")
            goal.command.position = jaw
            goal.command.max_effort = 0.0
            self.gripper.send_goal_async(goal)
            self._sent_jaw = jaw


def main(run: RunContext) -> int:
    """Run the node until shutdown; return 1 when its parameters are wrong."""
    from ar4sim.graph import Node
    from ar4sim.nodes.demo_nodes.spin import spin_until_shutdown

    node = Node(run.graph, NODE_NAME, cli_args=run.argv)
    try:
        TwinFollower(node)
    except ValueError as exc:
        node.get_logger().error(str(exc))
        node.destroy_node()
        return 1
    return spin_until_shutdown(node, run)
