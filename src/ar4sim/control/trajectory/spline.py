"""Interpolation between two trajectory points: linear, cubic or quintic Hermite per joint.

The spline's order follows what both points give: velocities and accelerations ⇒ quintic,
velocities only ⇒ cubic, otherwise linear. Outside the segment the sample is the boundary value
and the order drops to linear, as joint_trajectory_controller's sampler does.
"""

from __future__ import annotations

from ar4sim.control.trajectory.point import TrajectoryPoint


def interpolate(
    a: TrajectoryPoint, time_a_s: float, b: TrajectoryPoint, time_b_s: float, time_s: float
) -> TrajectoryPoint:
    """Return the state at `time_s` on the segment from `a` (at time_a_s) to `b` (at time_b_s)."""
    duration = time_b_s - time_a_s
    tau = time_s - time_a_s
    has_vel = bool(a.velocities) and bool(b.velocities)
    has_acc = bool(a.accelerations) and bool(b.accelerations)
    if tau < 0.0:
        tau, has_vel, has_acc = 0.0, False, False
    if tau > duration:
        tau, has_vel, has_acc = duration, False, False
    dim = len(a.positions)
    out = TrajectoryPoint([0.0] * dim, [0.0] * dim, [0.0] * dim, [], tau)
    for i in range(dim):
        p0, p1 = a.positions[i], b.positions[i]
        if has_vel and has_acc and duration > 0.0:
            p, v, acc = _quintic(
                p0, a.velocities[i], a.accelerations[i],
                p1, b.velocities[i], b.accelerations[i], duration, tau,
            )
        elif has_vel and duration > 0.0:
            p, v, acc = _cubic(p0, a.velocities[i], p1, b.velocities[i], duration, tau)
        else:
            slope = (p1 - p0) / duration if duration != 0.0 else 0.0
            p, v, acc = p0 + slope * tau, slope, 0.0
        out.positions[i], out.velocities[i], out.accelerations[i] = p, v, acc
    if a.effort and b.effort:
        frac = tau / duration if duration > 0.0 else 1.0
        out.effort = [ea + (eb - ea) * frac for ea, eb in zip(a.effort, b.effort, strict=True)]
    return out


def _cubic(
    p0: float, v0: float, p1: float, v1: float, duration: float, t: float
) -> tuple[float, float, float]:
    T = duration
    c2 = (-3.0 * p0 + 3.0 * p1 - 2.0 * v0 * T - v1 * T) / (T * T)
    c3 = (2.0 * p0 - 2.0 * p1 + v0 * T + v1 * T) / (T * T * T)
    pos = p0 + v0 * t + c2 * t * t + c3 * t * t * t
    vel = v0 + 2.0 * c2 * t + 3.0 * c3 * t * t
    acc = 2.0 * c2 + 6.0 * c3 * t
    return pos, vel, acc


def _quintic(
    p0: float, v0: float, a0: float, p1: float, v1: float, a1: float, duration: float, t: float
) -> tuple[float, float, float]:
    T = duration
    T2, T3 = T * T, T * T * T
    dp = p1 - p0
    c0, c1, c2 = p0, v0, 0.5 * a0
    c3 = (20.0 * dp - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T3)
    c4 = (30.0 * (-dp) + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) / (2.0 * T3 * T)
    c5 = (12.0 * dp - 6.0 * (v1 + v0) * T - (a0 - a1) * T2) / (2.0 * T3 * T2)
    pos = c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * c5))))
    vel = c1 + t * (2.0 * c2 + t * (3.0 * c3 + t * (4.0 * c4 + t * 5.0 * c5)))
    acc = 2.0 * c2 + t * (6.0 * c3 + t * (12.0 * c4 + t * 20.0 * c5))
    return pos, vel, acc
