"""A trajectory being executed: its start time, the state it starts from, and sampling in time."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint
from ar4sim.control.trajectory.spline import Segment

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
        # Filled on the first sample after the start is captured: the absolute point times and
        # each segment's spline (index 0: from the point before; i: from point i - 1 to i).
        self._times: list[float] = []
        self._segments: list[Segment | None] = []
        self._cursor = 0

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
        self._times = []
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
        if self._times:
            return self._times[-1]
        return self.point_time_s(len(self.points) - 1)

    def sample(self, time_s: float, method: str = SPLINES) -> Sample | None:
        """Return the state at `time_s`, or None before the captured start or with no points."""
        before = self._before
        if not self.points or before is None or time_s < self._before_time_s:
            return None
        points = self.points
        dim = len(before.positions)
        times = self._times
        if not times:
            times = self._times = [self.point_time_s(i) for i in range(len(points))]
            self._segments = [None] * len(points)
            self._cursor = 0
        first_time = times[0]
        if time_s < first_time:
            if method == NONE:
                return Sample(_fill(before, dim), first_time, False)
            return Sample(self._segment(0).sample(time_s), first_time, False)
        # Times increase strictly (validated), so at most one segment holds `time_s`; a cycle's
        # sample is in the segment of the last one or a later one.
        last = len(times) - 1
        i = self._cursor if times[self._cursor] <= time_s else 0
        while i < last and times[i + 1] <= time_s:
            i += 1
        if i < last:
            self._cursor = i
            t_a = times[i]
            if method == NONE:
                return Sample(_fill(points[i + 1], dim), t_a, False)
            return Sample(self._segment(i + 1).sample(time_s), t_a, False)
        end = _fill(points[-1], dim)
        if points[-1].effort:
            end.effort = list(points[-1].effort)
        return Sample(end, self.end_time_s, True)

    def _segment(self, index: int) -> Segment:
        """Return segment `index` (0: from the point before the trajectory), solving it once."""
        segment = self._segments[index]
        if segment is None:
            if index == 0:
                assert self._before is not None
                segment = Segment(self._before, self._before_time_s, self.points[0],
                                  self._times[0])
            else:
                segment = Segment(self.points[index - 1], self._times[index - 1],
                                  self.points[index], self._times[index])
            self._segments[index] = segment
        return segment
