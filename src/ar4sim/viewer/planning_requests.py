"""What a planning panel sends move_group, built from its settings: goals, IK requests, answers.

The goals are what RViz's MotionPlanning panel sends (spec §5.1): a MoveGroup goal holding one
set of joint constraints for the group's joints (tolerance 1e-4, weight 1), the panel's planner,
attempts, time and scaling, and an empty scene diff; Plan sets `plan_only`, Plan & Execute does
not. IK requests ask for the group's tip at a pose in the planning frame, seeded with the
arm's current joints, avoiding collisions. Everything here is plain data in, messages out.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ar4sim.planning import goal_messages
from ar4sim.viewer.errors import ViewerError

MOVE_GROUP = "moveit_msgs/action/MoveGroup"
EXECUTE_TRAJECTORY = "moveit_msgs/action/ExecuteTrajectory"
GET_POSITION_IK = "moveit_msgs/srv/GetPositionIK"
ERROR_CODES = "moveit_msgs/msg/MoveItErrorCodes"
SUCCESS = 1
#: RViz's defaults in this example's .rviz files (spec §5.1).
DEFAULT_ATTEMPTS = 10
DEFAULT_PLANNING_TIME_S = 5.0
#: The planning frame of every move_group here: its arm's URDF root.
PLANNING_FRAME = "world"
#: The IK search time asked for (whole seconds: move_group reads `timeout.sec` only). The
#: kinematics.yaml default (5 ms) is meant for seeds next to the answer; a marker dropped far
#: from the arm's pose needs restarts, and an unreachable pose costs this much once.
IK_TIMEOUT_S = 1
#: The planner-id choice that leaves the group's default planner to move_group.
DEFAULT_PLANNER = "(group default)"


@dataclass(frozen=True)
class PlanSettings:
    """The panel's request settings: planner id ('' = default), attempts, time (s), scaling."""

    planner_id: str = ""
    attempts: int = DEFAULT_ATTEMPTS
    planning_time_s: float = DEFAULT_PLANNING_TIME_S
    velocity_scaling: float = 1.0
    acceleration_scaling: float = 1.0

    def __post_init__(self) -> None:
        if isinstance(self.attempts, bool) or int(self.attempts) != self.attempts \
                or not 1 <= self.attempts <= 1000:
            raise ViewerError(f"planning attempts {self.attempts!r} is not a whole number in"
                              " 1..1000")
        if not 0.0 < self.planning_time_s <= 600.0:
            raise ViewerError(f"planning time {self.planning_time_s!r} s is not in (0, 600]")
        for what, value in (("velocity", self.velocity_scaling),
                            ("acceleration", self.acceleration_scaling)):
            if not 0.0 < value <= 1.0:
                raise ViewerError(f"{what} scaling {value!r} is not in (0, 1]")


def planner_choice(choice: str) -> str:
    """Return the planner id a dropdown choice stands for ('' for the group default)."""
    return "" if choice == DEFAULT_PLANNER else choice


def joint_constraints(positions: Mapping[str, float]) -> dict[str, Any]:
    """Return moveit_msgs/Constraints values holding each joint at its position."""
    if not positions:
        raise ViewerError("a joint goal needs at least one joint position")
    return goal_messages.joint_constraints(positions)


def move_group_goal(store: Any, group: str, positions: Mapping[str, float],
                    settings: PlanSettings, plan_only: bool) -> Any:
    """Return a MoveGroup goal for `group` to reach joint `positions` from the current state."""
    from ar4sim.msgs.yaml import fill_message

    return fill_message(store, f"{MOVE_GROUP}_Goal", {
        "request": {
            "group_name": group,
            # An empty diff: plan from the state move_group holds now, as RViz's "current".
            "start_state": {"is_diff": True},
            "goal_constraints": [joint_constraints(positions)],
            "planner_id": settings.planner_id,
            "num_planning_attempts": int(settings.attempts),
            "allowed_planning_time": float(settings.planning_time_s),
            "max_velocity_scaling_factor": float(settings.velocity_scaling),
            "max_acceleration_scaling_factor": float(settings.acceleration_scaling),
        },
        "planning_options": {"plan_only": bool(plan_only), "planning_scene_diff": {
            "is_diff": True, "robot_state": {"is_diff": True}}},
    })


def execute_goal(store: Any, robot_trajectory: Any) -> Any:
    """Return an ExecuteTrajectory goal running `robot_trajectory` (a planned one)."""
    if not len(robot_trajectory.joint_trajectory.points):
        raise ViewerError("there is no planned trajectory to execute: Plan first")
    return store.new(f"{EXECUTE_TRAJECTORY}_Goal", trajectory=robot_trajectory)


def ik_request(store: Any, group: str, link: str, T_frame_goal: np.ndarray,
               seed: Mapping[str, float], frame: str = PLANNING_FRAME) -> Any:
    """Return a GetPositionIK request: `link` of `group` at `T_frame_goal` (4×4, in `frame`).

    `seed` (the arm's current joints) starts the search, and collisions are avoided.
    """
    from ar4sim.msgs.yaml import fill_message
    from ar4sim.sim.pose import quat_from_matrix

    T = np.asarray(T_frame_goal, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise ViewerError(f"an IK goal is a finite 4x4 pose, got shape {T.shape}")
    w, x, y, z = (float(v) for v in quat_from_matrix(T[:3, :3]))
    px, py, pz = (float(v) for v in T[:3, 3])
    return fill_message(store, f"{GET_POSITION_IK}_Request", {"ik_request": {
        "group_name": group,
        "robot_state": {"is_diff": True, "joint_state": {
            "name": list(seed), "position": [float(v) for v in seed.values()]}},
        "avoid_collisions": True,
        "ik_link_name": link,
        "timeout": {"sec": IK_TIMEOUT_S},
        "pose_stamped": {"header": {"frame_id": frame}, "pose": {
            "position": {"x": px, "y": py, "z": pz},
            "orientation": {"x": x, "y": y, "z": z, "w": w}}},
    }})


def ik_solution(response: Any, joints: Sequence[str]) -> dict[str, float] | None:
    """Return the positions of `joints` in a SUCCESS GetPositionIK response, else None."""
    if int(response.error_code.val) != SUCCESS:
        return None
    state = response.solution.joint_state
    found = {str(n): float(p) for n, p in zip(state.name, state.position, strict=False)}
    missing = [j for j in joints if j not in found]
    if missing:
        raise ViewerError(f"the IK solution lacks joints {', '.join(missing)}")
    return {j: found[j] for j in joints}


def planner_ids(response: Any, group: str) -> list[str]:
    """Return the planner choices of a QueryPlannerInterfaces response for `group`.

    move_group lists `<group>` (its default) and `<group>[<id>]`, as RViz shows them: the
    default comes first, then each `<id>` of this group, in the listed order.
    """
    choices = [DEFAULT_PLANNER]
    for interface in response.planner_interfaces:
        for entry in interface.planner_ids:
            text = str(entry)
            prefix = f"{group}["
            if not (text.startswith(prefix) and text.endswith("]")):
                continue  # a group's bare name (its default, listed first) or another group's
            text = text[len(prefix):-1]
            if text not in choices:
                choices.append(text)
    return choices


def error_name(store: Any, code: int) -> str:
    """Return the MoveItErrorCodes constant `code` stands for (or the number)."""
    for name, value in store.constants(ERROR_CODES).items():
        if value == code:
            return str(name)
    return f"error code {code}"


def trajectory_duration_s(joint_trajectory: Any) -> float:
    """Return the time from start of a JointTrajectory's last point (0 without points)."""
    if not len(joint_trajectory.points):
        return 0.0
    last = joint_trajectory.points[-1].time_from_start
    return float(last.sec) + float(last.nanosec) * 1e-9


def plan_summary(store: Any, code: int, planning_time_s: float, joint_trajectory: Any,
                 what: str) -> str:
    """Return the panel's status line of a MoveGroup answer: code name, times, points."""
    name = error_name(store, code)
    if code != SUCCESS:
        return f"{what}: {name} ({code}) after {planning_time_s:.3f} s of planning"
    return (f"{what}: {name}, planned in {planning_time_s:.3f} s, trajectory "
            f"{trajectory_duration_s(joint_trajectory):.3f} s "
            f"({len(joint_trajectory.points)} points)")
