"""Messages ↔ the control package's plain data (seconds, lists), in one place.

Controllers know nothing of messages; the nodes here convert at the edge: incoming trajectories
and goals to `ar4sim.control` data, outgoing samples and results to rosbags messages built from
the type store.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ar4sim.control.controllers.gripper_action import GripperResult
from ar4sim.control.controllers.joint_state_broadcaster import (
    DynamicJointStateSample,
    JointStateSample,
)
from ar4sim.control.controllers.joint_trajectory import (
    ControllerStateSample,
    TrajectoryFeedback,
    TrajectoryGoal,
    TrajectoryResult,
)
from ar4sim.control.controllers.parallel_gripper_action import (
    ParallelGripperGoal,
    ParallelGripperResult,
)
from ar4sim.control.trajectory.point import JointTolerance, JointTrajectory, TrajectoryPoint

NS_PER_S = 1_000_000_000


def stamp_s(msg: Any) -> float:
    """Return a builtin_interfaces Time or Duration in seconds."""
    return float(msg.sec) + float(msg.nanosec) * 1e-9


def _split(seconds: float) -> tuple[int, int]:
    total = int(round(seconds * NS_PER_S))
    return total // NS_PER_S, total % NS_PER_S


def time_msg(store: Any, seconds: float) -> Any:
    """Return a builtin_interfaces/Time for `seconds`."""
    sec, nanosec = _split(seconds)
    return store.new("builtin_interfaces/msg/Time", sec=sec, nanosec=nanosec)


def duration_msg(store: Any, seconds: float) -> Any:
    """Return a builtin_interfaces/Duration for `seconds`."""
    sec, nanosec = _split(seconds)
    return store.new("builtin_interfaces/msg/Duration", sec=sec, nanosec=nanosec)


def _floats(values: Any) -> list[float]:
    return [float(v) for v in values]


def point_from_msg(msg: Any) -> TrajectoryPoint:
    """Return a trajectory_msgs/JointTrajectoryPoint as a `TrajectoryPoint`."""
    return TrajectoryPoint(_floats(msg.positions), _floats(msg.velocities),
                           _floats(msg.accelerations), _floats(msg.effort),
                           stamp_s(msg.time_from_start))


def trajectory_from_msg(msg: Any) -> JointTrajectory:
    """Return a trajectory_msgs/JointTrajectory as a `JointTrajectory`."""
    return JointTrajectory([str(n) for n in msg.joint_names],
                           [point_from_msg(p) for p in msg.points], stamp_s(msg.header.stamp))


def _tolerances(entries: Any) -> list[JointTolerance]:
    return [JointTolerance(str(t.name), float(t.position), float(t.velocity),
                           float(t.acceleration)) for t in entries]


def trajectory_goal_from_msg(msg: Any) -> TrajectoryGoal:
    """Return a FollowJointTrajectory goal as a `TrajectoryGoal`."""
    return TrajectoryGoal(trajectory_from_msg(msg.trajectory), _tolerances(msg.path_tolerance),
                          _tolerances(msg.goal_tolerance), stamp_s(msg.goal_time_tolerance))


def point_msg(store: Any, point: TrajectoryPoint) -> Any:
    """Return a `TrajectoryPoint` as a trajectory_msgs/JointTrajectoryPoint."""
    return store.new(
        "trajectory_msgs/msg/JointTrajectoryPoint",
        positions=_doubles(point.positions), velocities=_doubles(point.velocities),
        accelerations=_doubles(point.accelerations), effort=_doubles(point.effort),
        time_from_start=duration_msg(store, point.time_from_start_s),
    )


def _doubles(values: Any) -> np.ndarray:
    """Return `values` as the float64 array a `float64[]` field holds.

    Made here, the message is built without the store's check and conversion of a list (a
    third of a JointState's cost, once per controller cycle); the array is the message's own.
    """
    return np.array(values, dtype=np.float64)


def _header(store: Any, seconds: float, frame_id: str = "") -> Any:
    return store.new("std_msgs/msg/Header", stamp=time_msg(store, seconds), frame_id=frame_id)


def controller_state_msg(store: Any, sample: ControllerStateSample) -> Any:
    """Return a JTC state sample as control_msgs/JointTrajectoryControllerState."""
    return store.new(
        "control_msgs/msg/JointTrajectoryControllerState",
        header=_header(store, sample.stamp_s), joint_names=list(sample.joint_names),
        reference=point_msg(store, sample.reference), feedback=point_msg(store, sample.feedback),
        error=point_msg(store, sample.error), output=point_msg(store, sample.output),
        speed_scaling_factor=sample.speed_scaling_factor,
    )


def trajectory_feedback_msg(store: Any, feedback: TrajectoryFeedback) -> Any:
    """Return FollowJointTrajectory feedback."""
    return store.new(
        "control_msgs/action/FollowJointTrajectory_Feedback",
        header=_header(store, feedback.stamp_s), joint_names=list(feedback.joint_names),
        desired=point_msg(store, feedback.desired), actual=point_msg(store, feedback.actual),
        error=point_msg(store, feedback.error),
    )


def trajectory_result_msg(store: Any, result: TrajectoryResult | None) -> Any:
    """Return a FollowJointTrajectory result (empty for None, as a cancel leaves it)."""
    if result is None:
        return store.new("control_msgs/action/FollowJointTrajectory_Result")
    return store.new("control_msgs/action/FollowJointTrajectory_Result",
                     error_code=result.error_code, error_string=result.error_string)


def gripper_result_msg(store: Any, result: GripperResult | None) -> Any:
    """Return a GripperCommand result (empty for None)."""
    if result is None:
        return store.new("control_msgs/action/GripperCommand_Result")
    return store.new("control_msgs/action/GripperCommand_Result", position=result.position,
                     effort=result.effort, stalled=result.stalled,
                     reached_goal=result.reached_goal)


def parallel_goal_from_msg(msg: Any) -> ParallelGripperGoal:
    """Return a ParallelGripperCommand goal as plain data."""
    cmd = msg.command
    return ParallelGripperGoal([str(n) for n in cmd.name], _floats(cmd.position),
                               _floats(cmd.velocity), _floats(cmd.effort))


def parallel_result_msg(store: Any, result: ParallelGripperResult | None) -> Any:
    """Return a ParallelGripperCommand result (empty for None)."""
    if result is None:
        return store.new("control_msgs/action/ParallelGripperCommand_Result")
    state = store.new("sensor_msgs/msg/JointState", name=list(result.name),
                      position=list(result.position), velocity=list(result.velocity),
                      effort=list(result.effort))
    return store.new("control_msgs/action/ParallelGripperCommand_Result", state=state,
                     stalled=result.stalled, reached_goal=result.reached_goal)


def joint_state_msg(store: Any, sample: JointStateSample) -> Any:
    """Return a sensor_msgs/JointState."""
    return store.new("sensor_msgs/msg/JointState", header=_header(store, sample.stamp_s,
                                                                   sample.frame_id),
                     name=list(sample.name), position=_doubles(sample.position),
                     velocity=_doubles(sample.velocity), effort=_doubles(sample.effort))


def dynamic_joint_state_msg(store: Any, sample: DynamicJointStateSample) -> Any:
    """Return a control_msgs/DynamicJointState."""
    values = [store.new("control_msgs/msg/InterfaceValue", interface_names=list(names),
                        values=_doubles(vals))
              for names, vals in zip(sample.interface_names, sample.values, strict=True)]
    return store.new("control_msgs/msg/DynamicJointState",
                     header=_header(store, sample.stamp_s, sample.frame_id),
                     joint_names=list(sample.joint_names), interface_values=values)


