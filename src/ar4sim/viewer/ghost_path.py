"""A planned trajectory as the preview ghost plays it: joint positions at any time of the plan.

A moveit_msgs/RobotTrajectory's joint trajectory is turned into its times and rows once; the
ghost asks for the state at a time and gets positions linearly interpolated between the two
points around it (the planner's points are 0.1 s apart, so the picture cannot tell the
difference from the controller's splines). Playback loops, holding the end state a moment so
that the eye sees where the plan ends before it starts again.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ar4sim.viewer.errors import ViewerError

#: How long the ghost rests at the end of the plan before playing it again (s).
END_HOLD_S = 1.0


@dataclass(frozen=True)
class TimedPath:
    """Joint rows at increasing times from the start (s); one column per joint name."""

    joints: tuple[str, ...]
    times: tuple[float, ...]
    rows: np.ndarray

    def __post_init__(self) -> None:
        if not self.joints:
            raise ViewerError("a trajectory to preview needs joint names")
        if not self.times:
            raise ViewerError("a trajectory to preview needs at least one point")
        if self.rows.shape != (len(self.times), len(self.joints)):
            raise ViewerError(f"a trajectory of {len(self.times)} points and {len(self.joints)}"
                              f" joints needs that many positions, got shape {self.rows.shape}")
        if any(b < a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise ViewerError("the trajectory's times from start go backwards")

    @property
    def duration_s(self) -> float:
        """Return the time of the last point."""
        return self.times[-1]

    def at(self, t: float) -> dict[str, float]:
        """Return the joint positions at `t` s from the start (clamped to the path's ends)."""
        if t <= self.times[0]:
            row = self.rows[0]
        elif t >= self.times[-1]:
            row = self.rows[-1]
        else:
            k = bisect.bisect_right(self.times, t)
            t0, t1 = self.times[k - 1], self.times[k]
            f = 0.0 if t1 <= t0 else (t - t0) / (t1 - t0)
            row = self.rows[k - 1] + f * (self.rows[k] - self.rows[k - 1])
        return {name: float(v) for name, v in zip(self.joints, row, strict=True)}

    def looped(self, elapsed_s: float, hold_s: float = END_HOLD_S) -> dict[str, float]:
        """Return the positions `elapsed_s` after playback began, playing again after a hold."""
        period = self.duration_s + hold_s
        return self.at(elapsed_s % period if period > 0 else 0.0)

    def end(self) -> dict[str, float]:
        """Return the positions of the last point."""
        return self.at(self.duration_s)


def timed_path(joints: Sequence[str], points: Sequence[tuple[Sequence[float], float]]
               ) -> TimedPath:
    """Return the path through `points`: (positions, time from start in s) per point."""
    if not points:
        raise ViewerError("a trajectory to preview needs at least one point")
    rows = np.asarray([list(p) for p, _t in points], dtype=float).reshape(len(points), -1)
    return TimedPath(tuple(joints), tuple(float(t) for _p, t in points), rows)


def path_from_trajectory(robot_trajectory: Any) -> TimedPath:
    """Return the path of a moveit_msgs/RobotTrajectory (its joint trajectory)."""
    joint_trajectory = robot_trajectory.joint_trajectory
    joints = [str(n) for n in joint_trajectory.joint_names]
    points = []
    for index, point in enumerate(joint_trajectory.points):
        if len(point.positions) != len(joints):
            raise ViewerError(f"trajectory point {index} has {len(point.positions)} positions"
                              f" for {len(joints)} joints")
        t = point.time_from_start
        points.append(([float(v) for v in point.positions],
                       float(t.sec) + float(t.nanosec) * 1e-9))
    return timed_path(joints, points)


def path_from_display(display: Any) -> TimedPath:
    """Return the path of a moveit_msgs/DisplayTrajectory: its trajectories played one by one."""
    parts = [path_from_trajectory(t) for t in display.trajectory
             if len(t.joint_trajectory.points)]
    if not parts:
        raise ViewerError("the DisplayTrajectory holds no trajectory points")
    joints = parts[0].joints
    points: list[tuple[Sequence[float], float]] = []
    offset = 0.0
    for part in parts:
        if part.joints != joints:
            raise ViewerError("the DisplayTrajectory's trajectories move different joints: "
                              f"{', '.join(joints)} and {', '.join(part.joints)}")
        points += [(row, offset + t) for row, t in zip(part.rows, part.times, strict=True)]
        offset += part.duration_s
    return timed_path(joints, points)
