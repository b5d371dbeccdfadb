"""servo_node's messages ↔ the servo package's plain data (commands in, output and status out)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ar4sim.servo.commands import JointJogCommand, PoseCommand, TwistCommand
from ar4sim.servo.status import ServoStatus
from ar4sim.servo.window import JointState, TrajectoryOut

NS_PER_S = 1_000_000_000


def stamp_s(header: Any) -> float:
    """Return a header's stamp in seconds (0.0 for an unstamped message)."""
    return float(header.stamp.sec) + float(header.stamp.nanosec) / NS_PER_S


def time_msg(store: Any, seconds: float) -> Any:
    """Return `seconds` as a builtin_interfaces/msg/Time."""
    sec, nanosec = divmod(int(round(seconds * NS_PER_S)), NS_PER_S)
    return store.new("builtin_interfaces/msg/Time", sec=sec, nanosec=nanosec)


def duration_msg(store: Any, seconds: float) -> Any:
    """Return `seconds` as a builtin_interfaces/msg/Duration."""
    sec, nanosec = divmod(int(round(seconds * NS_PER_S)), NS_PER_S)
    return store.new("builtin_interfaces/msg/Duration", sec=sec, nanosec=nanosec)


def twist_command(msg: Any, received_s: float) -> TwistCommand:
    """Return a geometry_msgs/TwistStamped, received at `received_s`, as a TwistCommand."""
    t = msg.twist
    return TwistCommand(stamp_s(msg.header), str(msg.header.frame_id), np.array(
        [t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z],
        dtype=float), received_s)


def joint_jog_command(msg: Any, received_s: float) -> JointJogCommand:
    """Return a control_msgs/JointJog as a JointJogCommand (displacements are not used)."""
    return JointJogCommand(stamp_s(msg.header), tuple(str(n) for n in msg.joint_names),
                           tuple(float(v) for v in msg.velocities), received_s)


def pose_command(msg: Any, received_s: float) -> PoseCommand:
    """Return a geometry_msgs/PoseStamped as a PoseCommand (a zero quaternion stays invalid)."""
    o, p = msg.pose.orientation, msg.pose.position
    quat = np.array([o.w, o.x, o.y, o.z], dtype=float)
    norm = float(np.linalg.norm(quat))
    t = np.full((4, 4), np.nan)
    if norm > 0.0 and np.isfinite(norm):
        import mujoco

        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, quat / norm)
        t = np.eye(4)
        t[:3, :3] = rotation.reshape(3, 3)
        t[:3, 3] = [p.x, p.y, p.z]
    return PoseCommand(stamp_s(msg.header), str(msg.header.frame_id), t, received_s)


def status_msg(store: Any, status: ServoStatus) -> Any:
    """Return a moveit_msgs/msg/ServoStatus of `status` with its fixed text."""
    return store.new("moveit_msgs/msg/ServoStatus", code=int(status), message=status.message)


def trajectory_msg(store: Any, joint_names: tuple[str, ...], out: TrajectoryOut,
                   fields: tuple[bool, bool, bool]) -> Any:
    """Return a trajectory_msgs/JointTrajectory of the window; `fields` = (pos, vel, acc)."""
    positions, velocities, accelerations = fields
    dof = len(joint_names)
    points = [
        store.new(
            "trajectory_msgs/msg/JointTrajectoryPoint",
            positions=[float(v) for v in p.positions] if positions else [],
            velocities=[float(v) for v in p.velocities] if velocities else [],
            # Servo estimates no accelerations; asked for, they are zero as in a constant-speed
            # stretch.
            accelerations=[0.0] * dof if accelerations else [],
            time_from_start=duration_msg(store, p.stamp_s),
        )
        for p in out.points
    ]
    return store.new(
        "trajectory_msgs/msg/JointTrajectory",
        header=store.new("std_msgs/msg/Header", stamp=time_msg(store, out.stamp_s)),
        joint_names=list(joint_names), points=points)


def multi_array_msg(store: Any, state: JointState, positions: bool) -> Any:
    """Return a std_msgs/Float64MultiArray of the state's positions (else its velocities)."""
    values = state.positions if positions else state.velocities
    return store.new("std_msgs/msg/Float64MultiArray", data=[float(v) for v in values])
