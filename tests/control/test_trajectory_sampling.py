"""Sampling a trajectory in any time order gives each segment's spline; tolerance checks agree."""

from __future__ import annotations

import math
import random

import pytest

from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint
from ar4sim.control.trajectory.spline import Segment, interpolate
from ar4sim.control.trajectory.tolerances import StateTolerance, any_outside, within
from ar4sim.control.trajectory.trajectory import NONE, SPLINES, Trajectory

JOINTS = ["a", "b", "c"]


def _trajectory() -> Trajectory:
    points = [
        TrajectoryPoint([0.2, -0.1, 0.0], [0.5, 0.0, -0.2], [0.0, 1.0, 0.0], [], 0.5),
        TrajectoryPoint([0.6, 0.3, -0.4], [0.1, 0.4, 0.0], [-1.0, 0.0, 0.5], [], 1.0),
        TrajectoryPoint([0.7, 0.2, -0.5], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [], 1.75),
    ]
    traj = Trajectory(JointTrajectory(JOINTS, points, 0.0))
    traj.set_point_before(10.0, TrajectoryPoint([0.0, 0.0, 0.1], [0.0] * 3, [0.0] * 3))
    return traj


def _expected(traj: Trajectory, time_s: float) -> tuple[TrajectoryPoint, float, bool]:
    """Return the state at `time_s` worked out from scratch, segment by segment."""
    start = traj.start_time_s
    before = TrajectoryPoint([0.0, 0.0, 0.1], [0.0] * 3, [0.0] * 3)
    times = [start + p.time_from_start_s for p in traj.points]
    if time_s < times[0]:
        return interpolate(before, 10.0, traj.points[0], times[0], time_s), times[0], False
    for i in range(len(times) - 1):
        if times[i] <= time_s < times[i + 1]:
            point = interpolate(traj.points[i], times[i], traj.points[i + 1], times[i + 1],
                                time_s)
            return point, times[i], False
    return traj.points[-1], times[-1], True


def test_samples_in_any_time_order_are_each_segments_spline() -> None:
    traj = _trajectory()
    rng = random.Random(7)
    forward = [10.0 + 0.01 * k for k in range(200)]
    shuffled = forward[:]
    rng.shuffle(shuffled)
    # Forward (the loop's order), then back to the start, then at random: the same answers.
    for time_s in [*forward, 10.0, 10.6, 10.2, *shuffled, 11.75, 13.0, 10.0]:
        sample = traj.sample(time_s)
        assert sample is not None
        point, segment_start, past_end = _expected(traj, time_s)
        assert sample.past_end is past_end
        assert sample.segment_start_s == pytest.approx(segment_start)
        assert sample.point.positions == point.positions
        assert sample.point.velocities == point.velocities
        assert sample.point.accelerations == point.accelerations


def test_samples_are_independent_points() -> None:
    traj = _trajectory()
    first = traj.sample(10.3)
    again = traj.sample(10.3)
    assert first is not None and again is not None
    first.point.positions[0] = 99.0
    first.point.time_from_start_s = 5.0
    assert again.point.positions[0] != 99.0
    third = traj.sample(10.3)
    assert third is not None and third.point.positions == again.point.positions


def test_no_interpolation_gives_the_next_point_and_nothing_before_the_start() -> None:
    traj = _trajectory()
    assert traj.sample(9.99) is None
    sample = traj.sample(10.7, NONE)
    assert sample is not None and sample.point.positions == traj.points[1].positions
    spline = traj.sample(10.7, SPLINES)
    assert spline is not None and spline.point.positions != traj.points[1].positions


def test_segment_is_linear_at_and_outside_its_ends() -> None:
    a = TrajectoryPoint([0.0], [1.0], [0.0], [], 0.0)
    b = TrajectoryPoint([1.0], [0.0], [0.0], [], 0.0)
    segment = Segment(a, 2.0, b, 3.0)
    assert segment.sample(1.0).positions == [0.0] and segment.sample(1.0).velocities == [1.0]
    late = segment.sample(4.0)
    assert late.positions == [pytest.approx(1.0)] and late.accelerations == [0.0]
    inside = segment.sample(2.5)
    assert 0.0 < inside.positions[0] < 1.0 and inside.accelerations[0] != 0.0


@pytest.mark.parametrize(
    ("errors", "bounds", "outside"),
    [
        ([(0.1, 0.0, 0.0), (0.05, 0.0, 0.0)], [StateTolerance(0.2), StateTolerance(0.1)], False),
        ([(0.1, 0.0, 0.0), (0.15, 0.0, 0.0)], [StateTolerance(0.2), StateTolerance(0.1)], True),
        ([(5.0, 5.0, 5.0)], [StateTolerance()], False),  # 0 means unchecked
        ([(0.0, 0.3, 0.0)], [StateTolerance(0.1, 0.2)], True),
        ([(0.0, 0.0, -0.6)], [StateTolerance(0.1, 0.2, 0.5)], True),
        ([(math.nan, 0.0, 0.0)], [StateTolerance(0.1)], True),
        ([(0.0, 0.0, 0.0), (9.0, 0.0, 0.0)], [StateTolerance(0.1)], False),  # no bound for #2
    ],
)
def test_any_outside_is_a_joint_not_within_its_tolerance(
    errors: list[tuple[float, float, float]], bounds: list[StateTolerance], outside: bool
) -> None:
    positions, velocities, accelerations = (list(column) for column in zip(*errors, strict=True))
    assert any_outside(positions, velocities, accelerations, bounds) is outside
    pairs = zip(errors, bounds, strict=False)
    assert outside is any(not within(e, b) for e, b in pairs)
