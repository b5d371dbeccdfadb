"""Joint limits: speeds bounded uniformly, and a joint slowing into and stopping at its margin."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.servo.commands import CommandType, JointJogCommand
from ar4sim.servo.limits import velocity_scale
from ar4sim.servo.status import ServoStatus

from .helpers import READY, drive, make_loop, params, servo_robot


def jog(names: tuple[str, ...], velocities: tuple[float, ...]) -> object:
    return lambda now: JointJogCommand(now, names, velocities)


def test_a_joint_jogged_into_its_upper_bound_slows_and_stops_at_the_margin() -> None:
    p = params()
    robot = servo_robot()
    upper = robot.upper[0]
    start = READY.copy()
    start[0] = upper - 0.2
    warnings: list[str] = []
    loop = make_loop(p, CommandType.JOINT_JOG, warnings)
    seen = drive(loop, start, 60, jog(("joint_1",), (0.5,)), warnings=warnings)
    j1 = np.array([q[0] for q in seen.positions])
    edge = upper - p.joint_limit_margins[0]
    assert j1.max() <= edge + 1e-9
    assert j1[-1] == pytest.approx(edge, abs=1e-9)
    steps = np.diff(j1)
    bound_at = seen.statuses.index(ServoStatus.JOINT_BOUND)
    # At speed before, a shorter step into the edge, then standing still.
    assert steps[bound_at - 2] == pytest.approx(0.5 * p.publish_period, rel=0.02)
    assert 0 <= steps[bound_at - 1] < 0.5 * p.publish_period
    assert np.allclose(steps[bound_at:], 0.0)
    assert set(seen.statuses[bound_at:bound_at + 10]) == {ServoStatus.JOINT_BOUND}
    assert any("joint_1" in w and "limit" in w for w in warnings)
    # The other joints never moved.
    assert np.allclose([q[1:] for q in seen.positions], start[1:])


def test_jogging_away_from_a_bound_is_allowed() -> None:
    p = params()
    start = READY.copy()
    start[0] = servo_robot().upper[0] - 0.01  # inside the margin already
    loop = make_loop(p, CommandType.JOINT_JOG, [])
    seen = drive(loop, start, 20, jog(("joint_1",), (-0.5,)))
    assert seen.positions[-1][0] < start[0] - 0.1
    assert ServoStatus.JOINT_BOUND not in seen.statuses


def test_joint_speeds_beyond_their_bound_are_scaled_down_together() -> None:
    p = params()
    robot = servo_robot()
    loop = make_loop(p, CommandType.JOINT_JOG, [])
    fast = 2.0 * robot.max_velocity[0]
    seen = drive(loop, READY, 40, jog(("joint_1", "joint_4"), (fast, fast / 2)))
    steps = seen.positions[-1] - seen.positions[-2]
    assert steps[0] / p.publish_period == pytest.approx(robot.max_velocity[0], rel=1e-6)
    assert steps[3] / steps[0] == pytest.approx(0.5)  # direction kept


def test_velocity_scale_is_the_smallest_ratio_and_an_override_replaces_it() -> None:
    bounds = np.array([1.0, 1.0, np.inf])
    assert velocity_scale(np.array([2.0, -0.5, 9.0]), bounds) == pytest.approx(0.5)
    assert velocity_scale(np.array([0.5, 0.0, 0.0]), bounds) == 1.0
    assert velocity_scale(np.array([2.0, 0.0, 0.0]), bounds, override=0.3) == 0.3


@pytest.mark.parametrize(("names", "velocities", "says"), [
    (("joint_9",), (0.1,), "unknown joint(s) joint_9"),
    (("joint_1", "joint_2"), (0.1,), "2 joint names and 1 velocities"),
    (("joint_1",), (float("nan"),), "NaN"),
])
def test_a_bad_joint_jog_is_invalid_logged_and_the_arm_holds(
        names: tuple[str, ...], velocities: tuple[float, ...], says: str) -> None:
    warnings: list[str] = []
    loop = make_loop(params(), CommandType.JOINT_JOG, warnings)
    seen = drive(loop, READY, 5, jog(names, velocities), warnings=warnings)
    assert set(seen.statuses) == {ServoStatus.INVALID}
    assert np.allclose(seen.positions[-1], READY)
    assert any(says in w for w in warnings), warnings
