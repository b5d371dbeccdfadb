"""Goals the viewer sends an arm: a joint trajectory to its trajectory controller, a gripper gap.

The controllers are found by type in the arm's list_controllers answer; before that answer the
seed's names (`joint_trajectory_controller`, `gripper_controller`) are used. Sending never blocks
and never raises: each method returns a line saying what happened, for the arm's panel.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.viewer.graph_feed import ControllerRow, in_namespace

if TYPE_CHECKING:
    from ar4sim.graph import Node

TRAJECTORY_ACTION = "control_msgs/action/FollowJointTrajectory"
GRIPPER_ACTION = "control_msgs/action/GripperCommand"
DEFAULT_TRAJECTORY_CONTROLLER = "joint_trajectory_controller"
DEFAULT_GRIPPER_CONTROLLER = "gripper_controller"
#: Joint speed a slider's move is timed for (rad/s or m/s); well inside the AR4's 1.0472 rad/s.
SLIDER_SPEED = 0.5
MIN_MOVE_S = 0.3


def controller_of(controllers: Sequence[ControllerRow], type_part: str, default: str) -> str:
    """Return the name of the first controller whose type contains `type_part`, else `default`."""
    return next((c.name for c in controllers if type_part in c.type), default)


def claimed_joints(controllers: Sequence[ControllerRow], name: str) -> list[str]:
    """Return the joints a controller claims or requires command interfaces of, in order."""
    for controller in controllers:
        if controller.name == name:
            joints: list[str] = []
            for interface in (*controller.claimed, *controller.required):
                joint = interface.rpartition("/")[0]
                if joint and joint not in joints:
                    joints.append(joint)
            return joints
    return []


def move_duration_s(start: Sequence[float], goal: Sequence[float]) -> float:
    """Return how long a move from `start` to `goal` takes at SLIDER_SPEED (at least MIN_MOVE_S)."""
    longest = max((abs(g - s) for s, g in zip(start, goal, strict=False)), default=0.0)
    return max(MIN_MOVE_S, longest / SLIDER_SPEED)


class ArmCommands:
    """Sends one arm's goals through its controllers' actions."""

    def __init__(self, node: Node, namespace: str) -> None:
        self.node = node
        self.namespace = namespace
        self.store = node.context.store
        self._clients: dict[str, Any] = {}

    def _client(self, action_type: str, name: str) -> Any:
        from ar4sim.graph.action import ActionClient

        key = f"{action_type} {name}"
        if key not in self._clients:
            self._clients[key] = ActionClient(self.node, action_type, name)
        return self._clients[key]

    def trajectory_action(self, controllers: Sequence[ControllerRow]) -> str:
        """Return the follow_joint_trajectory action of the arm's trajectory controller."""
        name = controller_of(controllers, "JointTrajectoryController",
                             DEFAULT_TRAJECTORY_CONTROLLER)
        return in_namespace(self.namespace, f"{name}/follow_joint_trajectory")

    def gripper_action(self, controllers: Sequence[ControllerRow]) -> str:
        """Return the gripper_cmd action of the arm's gripper controller."""
        name = controller_of(controllers, "GripperActionController", DEFAULT_GRIPPER_CONTROLLER)
        return in_namespace(self.namespace, f"{name}/gripper_cmd")

    def send_joint_goal(self, controllers: Sequence[ControllerRow], joints: Sequence[str],
                        positions: Sequence[float], duration_s: float) -> str:
        """Send a one-point trajectory to `positions` (rad or m) reached after `duration_s`."""
        return self.send_trajectory(controllers, joints, [(positions, duration_s)])

    def send_trajectory(self, controllers: Sequence[ControllerRow], joints: Sequence[str],
                        points: Sequence[tuple[Sequence[float], float]]) -> str:
        """Send a trajectory through `points`: (positions in rad or m, time from start in s)."""
        action = self.trajectory_action(controllers)
        client = self._client(TRAJECTORY_ACTION, action)
        if not client.server_is_ready():
            return f"no action server {action}"
        store = self.store
        messages = []
        for positions, at_s in points:
            sec = int(at_s)
            messages.append(store.new(
                "trajectory_msgs/msg/JointTrajectoryPoint",
                positions=[float(p) for p in positions],
                time_from_start=store.new("builtin_interfaces/msg/Duration", sec=sec,
                                          nanosec=int(round((at_s - sec) * 1e9))),
            ))
        trajectory = store.new("trajectory_msgs/msg/JointTrajectory",
                               joint_names=list(joints), points=messages)
        goal = store.new(f"{TRAJECTORY_ACTION}_Goal", trajectory=trajectory)
        return self._send(client, goal, action)

    def send_gripper(self, controllers: Sequence[ControllerRow], position: float,
                     max_effort: float = 10.0) -> str:
        """Ask the gripper for a jaw position (m) with at most `max_effort` (N)."""
        action = self.gripper_action(controllers)
        client = self._client(GRIPPER_ACTION, action)
        if not client.server_is_ready():
            return f"no action server {action}"
        store = self.store
        command = store.new("control_msgs/msg/GripperCommand", position=float(position),
                            max_effort=float(max_effort))
        goal = store.new(f"{GRIPPER_ACTION}_Goal", command=command)
        return self._send(client, goal, action)

    def _send(self, client: Any, goal: Any, action: str) -> str:
        try:
            client.send_goal_async(goal)
        except Exception as exc:  # noqa: BLE001 - the panel shows why, the viewer goes on
            return f"{action}: {type(exc).__name__}: {exc}"
        return f"goal sent to {action}"

