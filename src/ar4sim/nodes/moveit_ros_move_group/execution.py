"""Trajectory execution of one arm: controller choice, start check, send, monitor, result.

One execution at a time per arm (a second while one runs ⇒ CONTROL_FAILED, as MoveIt's
trajectory execution manager). While the controller moves the arm, every 10 ms: a cancel or a
"stop" ⇒ the controller goal is cancelled (the arm holds) and PREEMPTED; a change of the other
arms ⇒ the rest of the path is re-checked and a conflict stops it with
MOTION_PLAN_INVALIDATED_BY_ENVIRONMENT_CHANGE; an overrun of the allowed duration (sim time)
⇒ TIMED_OUT.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ar4sim.nodes.moveit_ros_move_group.error_codes import ErrorCode
from ar4sim.nodes.moveit_ros_move_group.parameters import ControllerSpec
from ar4sim.planning.execution import ExecutionSettings, allowed_duration_s, check_start

if TYPE_CHECKING:
    from ar4sim.graph import Node

FJT = "control_msgs/action/FollowJointTrajectory"
GRIPPER_COMMAND = "control_msgs/action/GripperCommand"
# moveit_simple_controller_manager's controller types, and the action each one talks to.
ACTION_OF_TYPE = {"FollowJointTrajectory": FJT, "GripperCommand": GRIPPER_COMMAND}
# The effort a GripperCommand goal asks for where the trajectory carries none (the plugin's
# `max_effort` default; a position-controlled gripper does not read it).
GRIPPER_MAX_EFFORT = 0.0
MONITOR_PERIOD_S = 0.01
SERVER_WAIT_S = 1.0


@dataclass(frozen=True)
class Trajectory:
    """A joint trajectory to execute: names, positions per point (rad) and times (s)."""

    joint_names: tuple[str, ...]
    positions: tuple[tuple[float, ...], ...]
    times_s: tuple[float, ...]


class PathWatch:
    """What execution monitoring asks of the scene: has it changed, is the rest still valid."""

    def changed(self) -> bool:
        """Return True once per change of the scene since the last call."""
        raise NotImplementedError

    def remaining_valid(self, remaining: Sequence[Sequence[float]]) -> bool:
        """Return whether the rest of the path (controller joint order) is still collision-free."""
        raise NotImplementedError


def choose_controller(controllers: Sequence[ControllerSpec],
                      joints: Sequence[str]) -> ControllerSpec | None:
    """Return the controller that covers `joints` (default first, then fewer joints), or None."""
    wanted = set(joints)
    covering = [c for c in controllers if wanted <= set(c.joints)]
    covering.sort(key=lambda c: (not c.default, len(c.joints)))
    return covering[0] if covering else None


class ArmExecutor:
    """Runs trajectories of one arm through its controllers' actions, one at a time."""

    def __init__(
        self,
        node: Node,
        controllers: Sequence[ControllerSpec],
        settings: ExecutionSettings,
        current_positions: Callable[[], Mapping[str, float]],
    ) -> None:
        self.node = node
        self.controllers = tuple(controllers)
        self.settings = settings
        self.current_positions = current_positions
        self.store = node.context.store
        self._busy = threading.Lock()
        self._stop = threading.Event()
        self._clients: dict[str, Any] = {}

    def stop(self) -> None:
        """Stop the running execution (the `"stop"` of trajectory_execution_event)."""
        self._stop.set()

    @property
    def busy(self) -> bool:
        """Return whether an execution is running."""
        return self._busy.locked()

    def _client(self, spec: ControllerSpec) -> Any:
        from ar4sim.graph.action import ActionClient

        if spec.name not in self._clients:
            self._clients[spec.name] = ActionClient(self.node, ACTION_OF_TYPE[spec.type],
                                                    spec.action_name)
        return self._clients[spec.name]

    def execute(
        self,
        trajectory: Trajectory,
        cancelled: Callable[[], bool] = lambda: False,
        watch: PathWatch | None = None,
        on_started: Callable[[], None] | None = None,
    ) -> tuple[int, str]:
        """Execute `trajectory`; return (MoveItErrorCodes value, what happened)."""
        if not trajectory.positions:
            return ErrorCode.SUCCESS, "empty trajectory: nothing to execute"
        if not self._busy.acquire(blocking=False):
            return ErrorCode.CONTROL_FAILED, "another execution is running on this arm"
        try:
            self._stop.clear()
            return self._execute(trajectory, cancelled, watch, on_started)
        finally:
            self._busy.release()

    def _execute(self, trajectory: Trajectory, cancelled: Callable[[], bool],
                 watch: PathWatch | None, on_started: Callable[[], None] | None) -> tuple[int, str]:
        spec = choose_controller(
            [c for c in self.controllers if c.type in ACTION_OF_TYPE],
            trajectory.joint_names)
        if spec is None:
            return ErrorCode.CONTROL_FAILED, (
                f"no controller of type {' or '.join(ACTION_OF_TYPE)} covers "
                f"{', '.join(trajectory.joint_names)}; controllers: "
                f"{', '.join(f'{c.name} ({c.type}: {list(c.joints)})' for c in self.controllers)}")
        # MoveIt sends each controller its joints sorted, the points reordered to match.
        order = sorted(range(len(trajectory.joint_names)), key=lambda i: trajectory.joint_names[i])
        names = [trajectory.joint_names[i] for i in order]
        rows = [[point[i] for i in order] for point in trajectory.positions]
        current = self.current_positions()
        missing = [n for n in names if n not in current]
        if missing:
            return ErrorCode.CONTROL_FAILED, f"no current state of {', '.join(missing)}"
        code, message = check_start(rows[0], [current[n] for n in names], self.settings)
        if code != ErrorCode.SUCCESS:
            return code, message
        client = self._client(spec)
        if not client.wait_for_server(SERVER_WAIT_S):
            return ErrorCode.CONTROL_FAILED, f"action client not connected: {client.action_name}"
        goal = (self._gripper_goal(spec, names, rows) if spec.type == "GripperCommand"
                else self._goal(names, rows, trajectory.times_s))
        sent = client.send_goal_async(goal)
        if not sent.wait(SERVER_WAIT_S * 5) or sent.result() is None or not sent.result().accepted:
            return ErrorCode.CONTROL_FAILED, f"{client.action_name} rejected the trajectory"
        handle = sent.result()
        if on_started is not None:
            on_started()
        return self._monitor(handle, names, rows, trajectory.times_s, cancelled, watch)

    def _goal(self, names: Sequence[str], rows: Sequence[Sequence[float]],
              times_s: Sequence[float]) -> Any:
        from ar4sim.nodes.moveit_ros_move_group.conversions import duration_msg

        store = self.store
        points = [store.new("trajectory_msgs/msg/JointTrajectoryPoint",
                            positions=[float(v) for v in row],
                            time_from_start=duration_msg(store, t))
                  for row, t in zip(rows, times_s, strict=True)]
        trajectory = store.new(
            "trajectory_msgs/msg/JointTrajectory",
            header=store.new("std_msgs/msg/Header", frame_id="world"),
            joint_names=list(names), points=points)
        return store.new(f"{FJT}_Goal", trajectory=trajectory)

    def _gripper_goal(self, spec: ControllerSpec, names: Sequence[str],
                      rows: Sequence[Sequence[float]]) -> Any:
        """Return the GripperCommand goal MoveIt sends: the command joint's last position."""
        store = self.store
        position = rows[-1][list(names).index(spec.joints[0])]
        return store.new(f"{GRIPPER_COMMAND}_Goal", command=store.new(
            "control_msgs/msg/GripperCommand", position=float(position),
            max_effort=GRIPPER_MAX_EFFORT))

    def _monitor(self, handle: Any, names: Sequence[str], rows: Sequence[Sequence[float]],
                 times_s: Sequence[float], cancelled: Callable[[], bool],
                 watch: PathWatch | None) -> tuple[int, str]:
        from ar4sim.graph import GoalStatus

        clock = self.node.get_clock()
        started_ns = clock.now().nanoseconds
        limit_s = allowed_duration_s(times_s[-1], self.settings)
        result = handle.get_result_async()
        while not result.done():
            if cancelled() or self._stop.is_set():
                self._cancel(handle, result)
                return ErrorCode.PREEMPTED, "execution stopped on request"
            elapsed_s = (clock.now().nanoseconds - started_ns) / 1e9
            if watch is not None and watch.changed():
                current = self.current_positions()
                remaining = [[current.get(n, row[i]) for i, n in enumerate(names)]
                             for row in rows[:1]]
                remaining += [list(r) for r, t in zip(rows, times_s, strict=True) if t > elapsed_s]
                if not watch.remaining_valid(remaining):
                    self._cancel(handle, result)
                    return (ErrorCode.MOTION_PLAN_INVALIDATED_BY_ENVIRONMENT_CHANGE,
                            "the scene changed and the rest of the path is in collision")
            if self.settings.execution_duration_monitoring and elapsed_s > limit_s:
                self._cancel(handle, result)
                return ErrorCode.TIMED_OUT, (
                    f"execution took longer than the allowed {limit_s:.2f} s")
            time.sleep(MONITOR_PERIOD_S)
        response = result.result()
        status = GoalStatus(int(response.status)) if response is not None else GoalStatus.UNKNOWN
        if status == GoalStatus.SUCCEEDED:
            return ErrorCode.SUCCESS, "Solution was found and executed."
        if status == GoalStatus.CANCELED:
            return ErrorCode.PREEMPTED, "the controller goal was cancelled"
        return ErrorCode.CONTROL_FAILED, f"the controller ended the goal {status.name}"

    def _cancel(self, handle: Any, result: Any) -> None:
        """Cancel the controller goal (the trajectory controller then holds the arm)."""
        handle.cancel_goal_async().wait(2.0)
        result.wait(2.0)
