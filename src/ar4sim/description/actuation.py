"""Which MuJoCo actuator drives each joint, chosen from its ros2_control command interfaces.

A joint commanded in `position` gets a position servo whose set-point moves no faster than the
joint's velocity limit and whose stiffness holds the arm against gravity; a joint commanded only
in `velocity` gets a velocity servo limited to that velocity; mimic joints and joints without a
command interface get no actuator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.urdf import Joint, UrdfModel

POSITION = "position"
VELOCITY = "velocity"


@dataclass(frozen=True)
class ActuationOptions:
    """How stiff the servos are.

    `gravity_m_s2` is the load the position servos are sized for and `hold_tolerance` the
    steady-state error (rad or m) they may have under it, which sets the stiffness kp. Each
    actuated joint gets the reflected motor inertia (armature, kg·m² or kg) that puts its servo's
    natural frequency at `servo_frequency_rad_s`: the AR4's geared steppers are stiff and slow,
    and a 1 ms step integrates such a servo stably. `min_kp` is the least stiffness (N·m/rad or
    N/m); `velocity_slip` the speed error (rad/s or m/s) a velocity servo may have under load.
    """

    gravity_m_s2: float = 9.81
    hold_tolerance: float = 2e-4
    min_kp: float = 20.0
    damping_ratio: float = 1.0
    servo_frequency_rad_s: float = 200.0
    min_armature: float = 0.001
    velocity_slip: float = 0.02


@dataclass(frozen=True)
class ActuatorPlan:
    """The actuator of one joint: `kind` position or velocity, gains, limits and armature."""

    joint: str
    kind: str
    kp: float
    kv: float
    ctrl_range: tuple[float, float] | None
    max_velocity: float | None
    force_limit: float | None
    armature: float


def _load_bound(tree: KinematicTree, joint: Joint, gravity_m_s2: float) -> float:
    """Return an upper bound (N·m or N) of the gravity load on `joint` in any configuration."""
    model = tree.model
    below = {joint.child}
    total = 0.0
    for j in model.walk():
        if j.parent in below:
            below.add(j.child)
    for link_name in below:
        link = model.links[link_name]
        if link.inertial is None or link.inertial.mass <= 0:
            continue
        if joint.type == "prismatic":
            total += link.inertial.mass * gravity_m_s2
            continue
        # The lever arm is at most the sum of the joint offsets down to the link plus the
        # centre-of-mass offset, whatever the joint angles are.
        reach = float(np.linalg.norm(link.inertial.origin.xyz))
        for step in model.chain(link_name, base=joint.child):
            reach += float(np.linalg.norm(step.origin.xyz))
        total += link.inertial.mass * gravity_m_s2 * reach
    return total


def plan_actuators(model: UrdfModel, options: ActuationOptions | None = None) -> list[ActuatorPlan]:
    """Return the actuator of each joint that a ros2_control block commands, parents first."""
    opts = options or ActuationOptions()
    tree = KinematicTree(model)
    plans: list[ActuatorPlan] = []
    for joint in model.moving_joints():
        control = model.control_joint(joint.name)
        if joint.mimic is not None or control is None:
            continue
        commands = control.command_names()
        limit = joint.limit
        max_velocity = limit.velocity if limit is not None and limit.velocity > 0 else None
        force_limit = limit.effort if limit is not None and limit.effort > 0 else None
        load = _load_bound(tree, joint, opts.gravity_m_s2)
        if POSITION in commands:
            kp = max(opts.min_kp, load / opts.hold_tolerance)
            armature = max(opts.min_armature, kp / opts.servo_frequency_rad_s**2)
            bounded = limit is not None and joint.type != "continuous"
            ctrl_range = (limit.lower, limit.upper) if bounded and limit is not None else None
            plans.append(
                ActuatorPlan(joint.name, POSITION, kp, 0.0, ctrl_range, max_velocity,
                             force_limit, armature)
            )
        elif VELOCITY in commands:
            kv = max(opts.min_kp * 0.1, load / opts.velocity_slip)
            # A velocity servo is a first-order system with time constant armature / kv.
            armature = max(opts.min_armature, kv / opts.servo_frequency_rad_s)
            v = max_velocity if max_velocity is not None else math.inf
            ctrl_range = (-v, v) if math.isfinite(v) else None
            plans.append(
                ActuatorPlan(joint.name, VELOCITY, 0.0, kv, ctrl_range, max_velocity,
                             force_limit, armature)
            )
    return plans
