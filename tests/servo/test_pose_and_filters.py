"""Pose targets, the smoothing filter and the output window on their own."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.servo.commands import CommandType, PoseCommand
from ar4sim.servo.smoothing import ButterworthFilter
from ar4sim.servo.status import ServoStatus
from ar4sim.servo.window import JointState, OutputWindow

from .helpers import READY, drive, make_loop, params, servo_robot


def test_a_pose_target_is_reached_at_no_more_than_the_scale_speed() -> None:
    p = params(scale__linear=0.05)
    robot = servo_robot()
    target = robot.tip_pose(READY)
    target[:3, 3] += [0.0, 0.03, -0.02]
    loop = make_loop(p, CommandType.POSE, [])
    seen = drive(loop, READY, 100, lambda now: PoseCommand(now, "base_link", target))
    tips = np.array([robot.tip_pose(q)[:3, 3] for q in seen.positions])
    assert np.linalg.norm(tips[-1] - target[:3, 3]) <= p.pose_linear_tolerance + 1e-4
    speeds = np.linalg.norm(np.diff(tips, axis=0), axis=1) / p.publish_period
    assert speeds.max() <= 0.05 * 1.05
    final = robot.tip_pose(seen.positions[-1])[:3, :3]
    assert np.allclose(final, target[:3, :3], atol=0.01)  # orientation kept


def test_a_pose_target_in_an_unknown_frame_is_invalid_and_logged() -> None:
    warnings: list[str] = []
    loop = make_loop(params(), CommandType.POSE, warnings)
    seen = drive(loop, READY, 3, lambda now: PoseCommand(now, "map", np.eye(4)),
                 warnings=warnings)
    assert set(seen.statuses) == {ServoStatus.INVALID}
    assert any("unknown frame 'map'" in w for w in warnings)


def test_the_filter_has_unit_gain_and_smooths_a_step() -> None:
    f = ButterworthFilter(1.5, np.zeros(1))
    outputs = [float(f.filter(np.ones(1))[0]) for _ in range(30)]
    assert outputs[0] == pytest.approx(0.4)  # (1 + 0 − (1 − 1.5)·0) / 2.5
    assert np.all(np.diff(outputs[:5]) > -1e-12)
    assert outputs[-1] == pytest.approx(1.0, abs=1e-9)
    f.reset(np.full(1, 3.0))
    assert float(f.filter(np.full(1, 3.0))[0]) == pytest.approx(3.0)
    with pytest.raises(ValueError, match="> 1"):
        ButterworthFilter(0.5, np.zeros(1))


def test_the_window_reestimates_velocities_and_zeroes_them_where_motion_reverses() -> None:
    window = OutputWindow(0.2)
    one = np.ones(1)
    for t, x in ((0.0, 0.0), (0.04, 0.1), (0.08, 0.3)):
        window.add(JointState(x * one, 99 * one), t)
    out = window.trajectory()
    assert out is not None and len(out.points) == 2
    # The middle point: the smaller of 0.1/0.04 and 0.2/0.04.
    assert out.points[1].velocities[0] == pytest.approx(2.5)
    window.add(JointState(0.2 * one, 99 * one), 0.12)  # turns back
    out = window.trajectory()
    assert out is not None and out.points[-1].velocities[0] == 0.0
    assert window.newest_after(0.12) is not None and window.newest_after(0.33) is None
