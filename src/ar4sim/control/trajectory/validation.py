"""The rules a trajectory must pass before a trajectory controller takes it (first failure wins)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from ar4sim.control.hardware.component_parser import JointLimits
from ar4sim.control.trajectory.point import JointTrajectory

FLOAT32_EPSILON = 1.1920929e-07
LIMIT_SLACK = 1e-6
"""How far past a URDF position limit a point may be (rounding in planners' output)."""


@dataclass(frozen=True)
class TrajectoryRules:
    """What the controller's parameters allow."""

    joints: list[str]
    allow_partial_joints_goal: bool = False
    allow_nonzero_velocity_at_trajectory_end: bool = False
    allow_integration_in_goal_trajectories: bool = False
    has_effort_command: bool = False


def validate_trajectory(
    traj: JointTrajectory,
    rules: TrajectoryRules,
    now_s: float,
    limits: Mapping[str, JointLimits] | None = None,
) -> str | None:
    """Return None when `traj` may run, otherwise why it is rejected."""
    names = traj.joint_names
    if not rules.allow_partial_joints_goal and len(names) != len(rules.joints):
        return (f"joints given: {len(names)}, expected all {len(rules.joints)} "
                f"({', '.join(rules.joints)}); allow_partial_joints_goal is false")
    if not names:
        return "empty joint_names"
    if not traj.points:
        return "empty trajectory: no points"
    unknown = [n for n in names if n not in rules.joints]
    if unknown:
        return f"unknown joint(s) {unknown}; this controller has {', '.join(rules.joints)}"
    if len(set(names)) != len(names):
        return f"joint_names repeat a joint: {names}"
    last = traj.points[-1]
    if not rules.allow_nonzero_velocity_at_trajectory_end and any(
        abs(v) > FLOAT32_EPSILON for v in last.velocities
    ):
        return ("the last point has non-zero velocities "
                f"{last.velocities}; allow_nonzero_velocity_at_trajectory_end is false")
    if traj.stamp_s != 0.0 and traj.stamp_s + last.time_from_start_s < now_s:
        return (f"the trajectory ends in the past: stamp {traj.stamp_s:.6f} s + "
                f"{last.time_from_start_s:.6f} s < now {now_s:.6f} s")
    for i in range(1, len(traj.points)):
        if traj.points[i].time_from_start_s <= traj.points[i - 1].time_from_start_s:
            return (f"time_from_start must increase strictly: point {i} at "
                    f"{traj.points[i].time_from_start_s} s is not after point {i - 1} at "
                    f"{traj.points[i - 1].time_from_start_s} s")
    dim = len(names)
    for i, p in enumerate(traj.points):
        fields = {"positions": p.positions, "velocities": p.velocities,
                  "accelerations": p.accelerations}
        if rules.allow_integration_in_goal_trajectories:
            if not any(fields.values()):
                return f"point {i} has no positions, velocities or accelerations"
            for fname, values in fields.items():
                if values and len(values) != dim:
                    return f"point {i}: {len(values)} {fname} for {dim} joints"
        else:
            if len(p.positions) != dim:
                return f"point {i}: {len(p.positions)} positions for {dim} joints"
            for fname in ("velocities", "accelerations"):
                if fields[fname] and len(fields[fname]) != dim:
                    return (f"point {i}: {len(fields[fname])} {fname} for {dim} joints "
                            "(give none or one per joint)")
        if p.effort and not rules.has_effort_command:
            return f"point {i} has effort values, but no effort command interface is configured"
        if p.effort and len(p.effort) != dim:
            return f"point {i}: {len(p.effort)} effort values for {dim} joints"
        for fname, values in (*fields.items(), ("effort", p.effort)):
            bad = [k for k, v in enumerate(values) if not math.isfinite(v)]
            if bad:
                verb = "is" if fname == "effort" else "are"
                value = "NaN" if math.isnan(values[bad[0]]) else values[bad[0]]
                return f"point {i}: {fname} of {names[bad[0]]} {verb} {value}, not finite"
        if not math.isfinite(p.time_from_start_s) or p.time_from_start_s < 0.0:
            return f"point {i}: time_from_start {p.time_from_start_s} must be finite and ≥ 0"
        for k, pos in enumerate(p.positions):
            lim = (limits or {}).get(names[k])
            if lim is not None and lim.has_position_limits and not (
                lim.lower - LIMIT_SLACK <= pos <= lim.upper + LIMIT_SLACK
            ):
                return (f"point {i}: position {pos:.6f} of {names[k]} is outside its URDF limits "
                        f"[{lim.lower:.6f}, {lim.upper:.6f}]")
    return None
