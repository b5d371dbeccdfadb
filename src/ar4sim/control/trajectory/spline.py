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
    return Segment(a, time_a_s, b, time_b_s).sample(time_s)


class Segment:
    """The spline from `a` (at time_a_s) to `b` (at time_b_s), its coefficients solved once.

    A controller samples the same segment every cycle for as long as the segment lasts, so the
    per-joint polynomial is worked out here and `sample` only evaluates it.
    """

    __slots__ = ("start_s", "end_s", "_duration", "_order", "_coefficients", "_p0", "_slope",
                 "_effort")

    def __init__(
        self, a: TrajectoryPoint, time_a_s: float, b: TrajectoryPoint, time_b_s: float
    ) -> None:
        self.start_s = time_a_s
        self.end_s = time_b_s
        duration = time_b_s - time_a_s
        self._duration = duration
        has_vel = bool(a.velocities) and bool(b.velocities)
        has_acc = bool(a.accelerations) and bool(b.accelerations)
        dim = len(a.positions)
        self._p0 = list(a.positions[:dim])
        # Linear in the segment's interior without derivatives, and at its ends always.
        self._slope = [
            (b.positions[i] - a.positions[i]) / duration if duration != 0.0 else 0.0
            for i in range(dim)
        ]
        self._coefficients: list[tuple[float, ...]] = []
        if has_vel and has_acc and duration > 0.0:
            self._order = 5
            self._coefficients = [
                _quintic_coefficients(a.positions[i], a.velocities[i], a.accelerations[i],
                                      b.positions[i], b.velocities[i], b.accelerations[i],
                                      duration)
                for i in range(dim)
            ]
        elif has_vel and duration > 0.0:
            self._order = 3
            self._coefficients = [
                _cubic_coefficients(a.positions[i], a.velocities[i], b.positions[i],
                                    b.velocities[i], duration)
                for i in range(dim)
            ]
        else:
            self._order = 1
        self._effort: tuple[list[float], list[float]] | None = (
            (list(a.effort), list(b.effort)) if a.effort and b.effort else None
        )

    def sample(self, time_s: float) -> TrajectoryPoint:
        """Return the state at `time_s` (the boundary value, linear, outside the segment)."""
        duration = self._duration
        tau = time_s - self.start_s
        order = self._order
        if tau < 0.0:
            tau, order = 0.0, 1
        if tau > duration:
            tau, order = duration, 1
        if order == 5:
            pos, vel, acc = _quintic_at(self._coefficients, tau)
        elif order == 3:
            pos, vel, acc = _cubic_at(self._p0, self._coefficients, tau)
        else:
            # p0 and slope were built together, one per joint: no length check needed.
            pos = [p0 + slope * tau for p0, slope in zip(self._p0, self._slope, strict=False)]
            vel = list(self._slope)
            acc = [0.0] * len(pos)
        out = TrajectoryPoint(pos, vel, acc, [], tau)
        if self._effort is not None:
            frac = tau / duration if duration > 0.0 else 1.0
            ea_list, eb_list = self._effort
            out.effort = [ea + (eb - ea) * frac for ea, eb in zip(ea_list, eb_list, strict=True)]
        return out


def _cubic_coefficients(
    p0: float, v0: float, p1: float, v1: float, duration: float
) -> tuple[float, float, float]:
    T = duration
    c2 = (-3.0 * p0 + 3.0 * p1 - 2.0 * v0 * T - v1 * T) / (T * T)
    c3 = (2.0 * p0 - 2.0 * p1 + v0 * T + v1 * T) / (T * T * T)
    return v0, c2, c3


def _cubic_at(
    p0s: list[float], coefficients: list[tuple[float, ...]], t: float
) -> tuple[list[float], list[float], list[float]]:
    pos, vel, acc = [], [], []
    for p0, (v0, c2, c3) in zip(p0s, coefficients, strict=False):
        pos.append(p0 + v0 * t + c2 * t * t + c3 * t * t * t)
        vel.append(v0 + 2.0 * c2 * t + 3.0 * c3 * t * t)
        acc.append(2.0 * c2 + 6.0 * c3 * t)
    return pos, vel, acc


def _quintic_coefficients(
    p0: float, v0: float, a0: float, p1: float, v1: float, a1: float, duration: float
) -> tuple[float, float, float, float, float, float]:
    T = duration
    T2, T3 = T * T, T * T * T
    dp = p1 - p0
    c3 = (20.0 * dp - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T3)
    c4 = (30.0 * (-dp) + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) / (2.0 * T3 * T)
    c5 = (12.0 * dp - 6.0 * (v1 + v0) * T - (a0 - a1) * T2) / (2.0 * T3 * T2)
    return p0, v0, 0.5 * a0, c3, c4, c5


def _quintic_at(
    coefficients: list[tuple[float, ...]], t: float
) -> tuple[list[float], list[float], list[float]]:
    pos, vel, acc = [], [], []
    for c0, c1, c2, c3, c4, c5 in coefficients:
        pos.append(c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * c5)))))
        vel.append(c1 + t * (2.0 * c2 + t * (3.0 * c3 + t * (4.0 * c4 + t * 5.0 * c5))))
        acc.append(2.0 * c2 + t * (6.0 * c3 + t * (12.0 * c4 + t * 20.0 * c5)))
    return pos, vel, acc
