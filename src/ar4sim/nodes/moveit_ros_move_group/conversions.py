"""moveit_msgs ↔ the planning pipeline's plain data (constraints, requests, trajectories, states).

Messages come from the message store (`store.new(...)`); quaternions are x y z w on the wire and
w x y z in `Pose`. Every function here is pure: a bad message raises ConversionError with the
field that was wrong, which the node turns into the error code the spec gives.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ar4sim.planning.cartesian import CartesianRequest
from ar4sim.planning.errors import PlanningError
from ar4sim.planning.kinematics import pose_matrix
from ar4sim.planning.pipeline import (
    Constraints,
    JointConstraint,
    OrientationConstraint,
    PlanRequest,
    PlanResult,
    PositionConstraint,
)
from ar4sim.sim.pose import Pose

MODEL_FRAME = "world"
# shape_msgs/SolidPrimitive types the pipeline's regions know, and how many dimensions each has.
PRIMITIVES = {1: ("box", 3), 2: ("sphere", 1), 3: ("cylinder", 2)}
NS_PER_S = 1_000_000_000


class ConversionError(PlanningError):
    """A message field that cannot become the pipeline's plain data."""


# -- small types --------------------------------------------------------------------------------

def duration_s(msg: Any) -> float:
    """Return a builtin_interfaces Duration (or Time) in seconds."""
    return float(msg.sec) + float(msg.nanosec) / NS_PER_S


def duration_msg(store: Any, seconds: float) -> Any:
    """Return `seconds` as a builtin_interfaces/msg/Duration."""
    total = int(round(seconds * NS_PER_S))
    sec, nanosec = divmod(total, NS_PER_S)
    return store.new("builtin_interfaces/msg/Duration", sec=sec, nanosec=nanosec)


def pose_from_msg(msg: Any) -> Pose:
    """Return a geometry_msgs Pose as a Pose (quaternion normalised; all-zero means identity)."""
    q = (float(msg.orientation.w), float(msg.orientation.x), float(msg.orientation.y),
         float(msg.orientation.z))
    if not any(q):
        q = (1.0, 0.0, 0.0, 0.0)
    position = np.array([msg.position.x, msg.position.y, msg.position.z], dtype=float)
    return Pose.from_arrays(position, np.array(q))


def matrix_pose_msg(store: Any, t: np.ndarray) -> Any:
    """Return a 4×4 homogeneous transform as a geometry_msgs/msg/Pose."""
    import mujoco

    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(t[:3, :3]).ravel())
    return store.new(
        "geometry_msgs/msg/Pose",
        position=store.new("geometry_msgs/msg/Point", x=float(t[0, 3]), y=float(t[1, 3]),
                           z=float(t[2, 3])),
        orientation=store.new("geometry_msgs/msg/Quaternion", x=float(q[1]), y=float(q[2]),
                              z=float(q[3]), w=float(q[0])),
    )


# -- robot states -------------------------------------------------------------------------------

def joint_positions(joint_state: Any) -> dict[str, float]:
    """Return {joint: position} of a sensor_msgs JointState; a length mismatch is refused."""
    names = [str(n) for n in joint_state.name]
    positions = [float(p) for p in joint_state.position]
    if len(names) != len(positions):
        raise ConversionError(
            f"joint_state has {len(names)} names but {len(positions)} positions")
    return dict(zip(names, positions, strict=True))


def merged_state(current: Mapping[str, float], robot_state: Any,
                 known: Sequence[str]) -> dict[str, float]:
    """Return `current` with the joints of `robot_state` that are in `known` set on top.

    Both a diff and a full state keep unlisted joints at their current values (MoveIt's
    `robotStateMsgToRobotState`); names this arm does not have are ignored, as MoveIt does.
    """
    state = dict(current)
    listed = joint_positions(robot_state.joint_state)
    state.update({k: v for k, v in listed.items() if k in known})
    return state


def robot_state_msg(store: Any, positions: Mapping[str, float], stamp: Any = None) -> Any:
    """Return a full (not diff) moveit_msgs/msg/RobotState of `positions`."""
    header = store.new("std_msgs/msg/Header", frame_id=MODEL_FRAME)
    if stamp is not None:
        header.stamp = stamp
    joint_state = store.new("sensor_msgs/msg/JointState", header=header,
                            name=list(positions), position=[float(v) for v in positions.values()])
    return store.new("moveit_msgs/msg/RobotState", joint_state=joint_state, is_diff=False)


# -- constraints and requests ---------------------------------------------------------------------

def _region(volume: Any, where: str) -> tuple[tuple[str, tuple[float, ...], Pose], ...]:
    primitives = list(volume.primitives)
    poses = list(volume.primitive_poses)
    if len(poses) != len(primitives):
        raise ConversionError(f"{where}: {len(primitives)} primitives but {len(poses)} poses")
    if len(volume.meshes):
        raise ConversionError(f"{where}: mesh regions are not supported; use primitives")
    region = []
    for i, (primitive, pose) in enumerate(zip(primitives, poses, strict=True)):
        kind = PRIMITIVES.get(int(primitive.type))
        if kind is None:
            raise ConversionError(f"{where}.primitives[{i}]: type {int(primitive.type)} is not a "
                                  "region shape; valid: BOX 1, SPHERE 2, CYLINDER 3")
        name, count = kind
        dims = tuple(float(d) for d in primitive.dimensions)
        if len(dims) < count:
            raise ConversionError(f"{where}.primitives[{i}]: a {name} needs {count} dimensions, "
                                  f"found {len(dims)}")
        region.append((name, dims[:count], pose_from_msg(pose)))
    return tuple(region)


def _frame(header: Any) -> str:
    return str(header.frame_id) or MODEL_FRAME


def constraints_from_msg(msg: Any, where: str = "constraints") -> Constraints:
    """Return moveit_msgs Constraints as the pipeline's; visibility constraints are refused."""
    if len(msg.visibility_constraints):
        raise ConversionError(f"{where}: visibility constraints are not supported")
    joints = tuple(
        JointConstraint(str(c.joint_name), float(c.position), float(c.tolerance_above),
                        float(c.tolerance_below), float(c.weight))
        for c in msg.joint_constraints)
    positions = tuple(
        PositionConstraint(
            link_name=str(c.link_name), frame_id=_frame(c.header),
            target_point_offset=(float(c.target_point_offset.x), float(c.target_point_offset.y),
                                 float(c.target_point_offset.z)),
            region=_region(c.constraint_region, f"{where}.position_constraints[{i}]"),
            weight=float(c.weight))
        for i, c in enumerate(msg.position_constraints))
    orientations = tuple(
        OrientationConstraint(
            link_name=str(c.link_name), frame_id=_frame(c.header),
            orientation=(float(c.orientation.x), float(c.orientation.y), float(c.orientation.z),
                         float(c.orientation.w)),
            absolute_x_axis_tolerance=float(c.absolute_x_axis_tolerance),
            absolute_y_axis_tolerance=float(c.absolute_y_axis_tolerance),
            absolute_z_axis_tolerance=float(c.absolute_z_axis_tolerance),
            parameterization=int(c.parameterization), weight=float(c.weight))
        for c in msg.orientation_constraints)
    return Constraints(str(msg.name), joints, positions, orientations)


def plan_request_from_msg(msg: Any, start: Mapping[str, float]) -> PlanRequest:
    """Return a MotionPlanRequest as the pipeline's PlanRequest, from the full `start` state."""
    return PlanRequest(
        group=str(msg.group_name),
        start=dict(start),
        goals=tuple(constraints_from_msg(c, f"goal_constraints[{i}]")
                    for i, c in enumerate(msg.goal_constraints)),
        path_constraints=constraints_from_msg(msg.path_constraints, "path_constraints"),
        planner_id=str(msg.planner_id),
        pipeline_id=str(msg.pipeline_id),
        num_planning_attempts=int(msg.num_planning_attempts),
        allowed_planning_time_s=float(msg.allowed_planning_time),
        max_velocity_scaling_factor=float(msg.max_velocity_scaling_factor),
        max_acceleration_scaling_factor=float(msg.max_acceleration_scaling_factor),
    )


def cartesian_request_from_msg(msg: Any, start: Mapping[str, float]) -> CartesianRequest:
    """Return a GetCartesianPath request as the planner's, from the full `start` state.

    The waypoints stay in `header.frame_id` (the planner resolves the frame); the fields
    MoveIt ignores (`prismatic_jump_threshold`, `revolute_jump_threshold`,
    `cartesian_speed_limited_link`, `max_cartesian_speed`) are not carried.
    """
    return CartesianRequest(
        group=str(msg.group_name),
        start=dict(start),
        waypoints=tuple(pose_matrix(pose_from_msg(w)) for w in msg.waypoints),
        max_step_m=float(msg.max_step),
        frame_id=str(msg.header.frame_id),
        link=str(msg.link_name),
        jump_threshold=float(msg.jump_threshold),
        avoid_collisions=bool(msg.avoid_collisions),
        path_constraints=constraints_from_msg(msg.path_constraints, "path_constraints"),
        max_velocity_scaling_factor=float(msg.max_velocity_scaling_factor),
        max_acceleration_scaling_factor=float(msg.max_acceleration_scaling_factor),
    )


# -- trajectories -------------------------------------------------------------------------------

def robot_trajectory_msg(store: Any, result: PlanResult) -> Any:
    """Return a plan's points as a moveit_msgs/msg/RobotTrajectory (stamp 0, frame `world`)."""
    points = [
        store.new(
            "trajectory_msgs/msg/JointTrajectoryPoint",
            positions=[float(v) for v in p.positions],
            velocities=[float(v) for v in p.velocities],
            accelerations=[float(v) for v in p.accelerations],
            time_from_start=duration_msg(store, p.time_from_start_s),
        )
        for p in result.points
    ]
    joint_trajectory = store.new(
        "trajectory_msgs/msg/JointTrajectory",
        header=store.new("std_msgs/msg/Header", frame_id=MODEL_FRAME),
        joint_names=list(result.joint_names), points=points)
    return store.new("moveit_msgs/msg/RobotTrajectory", joint_trajectory=joint_trajectory)


def trajectory_points(msg: Any) -> tuple[tuple[str, ...], list[list[float]], list[float]]:
    """Return (joint names, positions per point, time from start per point) of a JointTrajectory."""
    names = tuple(str(n) for n in msg.joint_names)
    positions, times = [], []
    for i, point in enumerate(msg.points):
        values = [float(v) for v in point.positions]
        if len(values) != len(names) or not all(math.isfinite(v) for v in values):
            raise ConversionError(f"trajectory point {i} has {len(values)} finite positions for "
                                  f"{len(names)} joints")
        positions.append(values)
        times.append(duration_s(point.time_from_start))
    return names, positions, times
