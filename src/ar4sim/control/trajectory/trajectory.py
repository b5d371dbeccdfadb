"""A trajectory being executed: its start time, the state it starts from, and sampling in time."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint
from ar4sim.control.trajectory.spline import interpolate

SPLINES = "splines"
NONE = "none"


@dataclass
class Sample:
    """What `Trajectory.sample` returns: the point and where in the trajectory it lies."""

    point: TrajectoryPoint
    segment_start_s: float
    """Absolute time of the point the current segment starts at (the last point once past it)."""
    past_end: bool


def _fill(point: TrajectoryPoint, dim: int) -> TrajectoryPoint:
    out = point.copy()
    out.velocities = out.velocities or [0.0] * dim
    out.accelerations = out.accelerations or [0.0] * dim
    return out


class Trajectory:
    """One trajectory message (reordered to the controller's joints) and its sampling state."""

    def __init__(self, msg: JointTrajectory, continuous: list[bool] | None = None,
                 integrate: bool = False) -> None:
        self.msg = msg
        self.start_time_s = msg.stamp_s
        self._before: TrajectoryPoint | None = None
        self._before_time_s = 0.0
        self._continuous = continuous or [False] * len(msg.joint_names)
        self._integrate = integrate

    @property
    def points(self) -> list[TrajectoryPoint]:
        """Return the trajectory's points."""
        return self.msg.points

    @property
    def sampled_already(self) -> bool:
        """Return True once the point before the trajectory was captured."""
        return self._before is not None

    def set_point_before(self, time_s: float, state: TrajectoryPoint) -> None:
        """Capture the state the trajectory starts from, at `time_s` (the first sample's time)."""
        before = state.copy()
        first = self.points[0] if self.points else None
        if first is not None:
            if first.velocities and not before.velocities:
                before.velocities = [0.0] * len(before.positions)
            if first.accelerations and not before.accelerations:
                before.accelerations = [0.0] * len(before.positions)
            if not first.velocities:
                before.velocities = []
            if not first.accelerations:
                before.accelerations = []
            for i, wraps in enumerate(self._continuous):
                if wraps and first.positions:
                    delta = first.positions[i] - before.positions[i]
                    before.positions[i] += 2.0 * math.pi * round(delta / (2.0 * math.pi))
        self._before = before
        self._before_time_s = time_s
        if self.start_time_s == 0.0:
            self.start_time_s = time_s
        if self._integrate:
            self._deduce_positions(before)

    def _deduce_positions(self, before: TrajectoryPoint) -> None:
        prev, prev_t = before, -(self.start_time_s - self._before_time_s)
        dim = len(before.positions)
        for point in self.points:
            if not point.positions:
                T = point.time_from_start_s - prev_t
                va = prev.velocities or [0.0] * dim
                aa = prev.accelerations or [0.0] * dim
                ab = point.accelerations or [0.0] * dim
                vb = point.velocities or [va[i] + 0.5 * (aa[i] + ab[i]) * T for i in range(dim)]
                point.velocities = vb
                point.positions = [prev.positions[i] + 0.5 * (va[i] + vb[i]) * T
                                   for i in range(dim)]
            prev, prev_t = point, point.time_from_start_s

    def point_time_s(self, index: int) -> float:
        """Return the absolute time point `index` is due."""
        return self.start_time_s + self.points[index].time_from_start_s

    @property
    def end_time_s(self) -> float:
        """Return the absolute time of the last point."""
        return self.point_time_s(len(self.points) - 1)

    def sample(self, time_s: float, method: str = SPLINES) -> Sample | None:
        """Return the state at `time_s`, or None before the captured start or with no points."""
        if not self.points or self._before is None or time_s < self._before_time_s:
            return None
        dim = len(self._before.positions)
        first_time = self.point_time_s(0)
        if time_s < first_time:
            if method == NONE:
                return Sample(_fill(self._before, dim), first_time, False)
            out = interpolate(self._before, self._before_time_s, self.points[0], first_time,
                              time_s)
            return Sample(out, first_time, False)
        for i in range(len(self.points) - 1):
            t_a, t_b = self.point_time_s(i), self.point_time_s(i + 1)
            if t_a <= time_s < t_b:
                if method == NONE:
                    return Sample(_fill(self.points[i + 1], dim), t_a, False)
                return Sample(interpolate(self.points[i], t_a, self.points[i + 1], t_b, time_s),
                              t_a, False)
        last = _fill(self.points[-1], dim)
        if self.points[-1].effort:
            last.effort = list(self.points[-1].effort)
        return Sample(last, self.end_time_s, True)
