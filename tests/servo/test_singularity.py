"""Singularity scaling: slowing by condition number, halting past the hard stop."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.servo.commands import CommandType, TwistCommand
from ar4sim.servo.singularity import condition_number, singularity_scale
from ar4sim.servo.status import ServoStatus

from .helpers import READY, drive, make_loop, params, servo_robot

# Reaching out along −y straightens the elbow: the arm runs into a singularity.
OUTWARD = np.array([0.0, -0.1, 0.0, 0.0, 0.0, 0.0])


def outward(now: float) -> TwistCommand:
    return TwistCommand(now, "base_link", OUTWARD)


def test_reaching_into_a_singularity_decelerates_then_halts() -> None:
    warnings: list[str] = []
    loop = make_loop(params(), CommandType.TWIST, warnings)
    seen = drive(loop, READY, 120, outward, warnings=warnings)
    statuses = seen.statuses
    first_slow = statuses.index(ServoStatus.DECELERATE_FOR_APPROACHING_SINGULARITY)
    first_halt = statuses.index(ServoStatus.HALT_FOR_SINGULARITY)
    assert 0 < first_slow < first_halt
    assert set(statuses[:first_slow]) == {ServoStatus.NO_WARNING}
    # Once halted it stays halted (above the hard stop, whatever the direction) and stops.
    assert set(statuses[first_halt:]) == {ServoStatus.HALT_FOR_SINGULARITY}
    assert np.allclose(seen.positions[-1], seen.positions[-10], atol=1e-6)
    kappa = condition_number(servo_robot().jacobian(seen.positions[-1]))
    assert kappa >= params().hard_stop_singularity_threshold
    assert any("singularity" in w for w in warnings)
    # The tip slowed down while decelerating: steps shrink towards the halt.
    tips = [servo_robot().tip_pose(q)[:3, 3] for q in seen.positions]
    steps = [float(np.linalg.norm(b - a)) for a, b in zip(tips, tips[1:], strict=False)]
    assert steps[first_halt - 1] < 0.8 * steps[first_slow - 3]


def test_moving_away_between_the_thresholds_is_the_leaving_status_with_a_gentler_scale() -> None:
    p = params()
    robot = servo_robot()
    loop = make_loop(p, CommandType.TWIST, [])
    seen = drive(loop, READY, 120, outward)
    slowing = seen.statuses.index(ServoStatus.DECELERATE_FOR_APPROACHING_SINGULARITY)
    q = seen.positions[slowing]
    kappa = condition_number(robot.jacobian(q))
    assert p.lower_singularity_threshold < kappa < p.hard_stop_singularity_threshold
    step = OUTWARD * p.publish_period
    towards = singularity_scale(robot, q, step, p)
    away = singularity_scale(robot, q, -step, p)
    assert towards.status is ServoStatus.DECELERATE_FOR_APPROACHING_SINGULARITY
    assert away.status is ServoStatus.DECELERATE_FOR_LEAVING_SINGULARITY
    lower, hard = p.lower_singularity_threshold, p.hard_stop_singularity_threshold
    assert towards.scale == pytest.approx(1 - (kappa - lower) / (hard - lower))
    upper = lower + (hard - lower) * p.leaving_singularity_threshold_multiplier
    assert away.scale == pytest.approx(1 - (kappa - lower) / (upper - lower))
    assert away.scale > towards.scale


def test_far_from_singularities_nothing_is_scaled() -> None:
    p = params()
    result = singularity_scale(servo_robot(), READY, OUTWARD * p.publish_period, p)
    assert result.scale == 1.0 and result.status is ServoStatus.NO_WARNING
