"""Twist commands: the Jacobian step moves the tip along the command, in whichever frame."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ar4sim.servo.commands import CommandType, TwistCommand
from ar4sim.servo.status import ServoStatus

from .helpers import READY, drive, make_loop, params, servo_robot


def twist(frame: str, *v: float) -> object:
    return lambda now: TwistCommand(now, frame, np.array(v, dtype=float))


def tip(q: np.ndarray) -> np.ndarray:
    return servo_robot().tip_pose(q)[:3, 3]


def test_a_plus_y_twist_moves_the_tip_along_plus_y_at_the_commanded_speed() -> None:
    p = params()  # speed_units, 25 Hz
    warnings: list[str] = []
    loop = make_loop(p, CommandType.TWIST, warnings)
    seen = drive(loop, READY, 125, twist("base_link", 0, 0.02, 0, 0, 0, 0))
    moved = tip(seen.positions[-1]) - tip(READY)
    # 5 s at 0.02 m/s, less the filter's ramp-up and the window's last point.
    assert moved[1] == pytest.approx(0.1, rel=0.05)
    assert abs(moved[0]) < 1e-3 and abs(moved[2]) < 1e-3
    # The steady speed itself: the last second.
    per_cycle = tip(seen.positions[-1]) - tip(seen.positions[-26])
    assert per_cycle[1] / (25 * p.publish_period) == pytest.approx(0.02, rel=0.02)
    assert set(seen.statuses) == {ServoStatus.NO_WARNING}
    assert warnings == []


def test_the_first_velocities_already_point_the_tip_along_the_twist() -> None:
    loop = make_loop(params(), CommandType.TWIST, [])
    seen = drive(loop, READY, 5, twist("base_link", 0, 0.02, 0, 0, 0, 0))
    state = seen.outputs[0].state
    assert state is not None
    tip_velocity = servo_robot().jacobian(READY) @ state.velocities
    assert tip_velocity[1] > 0
    direction = tip_velocity[:3] / np.linalg.norm(tip_velocity[:3])
    assert direction == pytest.approx([0, 1, 0], abs=1e-6)
    assert np.abs(tip_velocity[3:]).max() < 1e-9  # no rotation asked, none made


def test_speed_units_twists_are_capped_at_scale_linear() -> None:
    p = params(scale__linear=0.01)
    loop = make_loop(p, CommandType.TWIST, [])
    seen = drive(loop, READY, 50, twist("base_link", 0, 0.05, 0, 0, 0, 0))
    speed = (tip(seen.positions[-1]) - tip(seen.positions[-26]))[1] / (25 * p.publish_period)
    assert speed == pytest.approx(0.01, rel=0.02)


def test_unitless_twists_are_multiplied_by_the_scales() -> None:
    p = params(command_in_type="unitless", scale__linear=0.4)
    loop = make_loop(p, CommandType.TWIST, [])
    seen = drive(loop, READY, 50, twist("base_link", 0, 0.05, 0, 0, 0, 0))
    speed = (tip(seen.positions[-1]) - tip(seen.positions[-26]))[1] / (25 * p.publish_period)
    assert speed == pytest.approx(0.05 * 0.4, rel=0.02)


def test_a_twist_in_the_tip_frame_is_rotated_into_the_planning_frame() -> None:
    robot = servo_robot()
    r_base_tip = robot.tip_pose(READY)[:3, :3]
    loop = make_loop(params(), CommandType.TWIST, [])
    seen = drive(loop, READY, 25, twist(robot.tip_link, 0.02, 0, 0, 0, 0, 0))
    moved = tip(seen.positions[-1]) - tip(READY)
    expected = r_base_tip[:, 0]  # the tip's own x axis, seen from base_link
    assert moved / np.linalg.norm(moved) == pytest.approx(expected, abs=0.01)


def test_a_rotation_twist_turns_the_tip_about_its_own_point() -> None:
    loop = make_loop(params(), CommandType.TWIST, [])
    seen = drive(loop, READY, 50, twist("world", 0, 0, 0, 0, 0, 0.2))
    robot = servo_robot()
    before, after = robot.tip_pose(READY), robot.tip_pose(seen.positions[-1])
    rotation = after[:3, :3] @ before[:3, :3].T
    angle = math.atan2(rotation[1, 0], rotation[0, 0])
    assert angle > 0.2  # turned about +z (≈ 0.2 rad/s for ≈ 2 s)
    assert np.linalg.norm(after[:3, 3] - before[:3, 3]) < 2e-3  # about the tip point


@pytest.mark.parametrize(("frame", "values", "says"), [
    ("base_link", (math.nan, 0, 0, 0, 0, 0), "NaN"),
    ("camera_link", (0, 0.02, 0, 0, 0, 0), "unknown frame 'camera_link'"),
    ("", (0, 0.02, 0, 0, 0, 0), "empty header.frame_id"),
])
def test_a_bad_twist_is_invalid_logged_and_the_arm_holds(frame: str, values: tuple[float, ...],
                                                          says: str) -> None:
    warnings: list[str] = []
    loop = make_loop(params(), CommandType.TWIST, warnings)
    seen = drive(loop, READY, 10, twist(frame, *values), warnings=warnings)
    assert set(seen.statuses) == {ServoStatus.INVALID}
    assert all(o.trajectory is None or np.allclose(
        [p.positions for p in o.trajectory.points], READY) for o in seen.outputs)
    assert np.allclose(seen.positions[-1], READY)
    assert any(says in w for w in warnings), warnings
    assert len(warnings) == 1  # once, not every cycle


def test_a_zero_twist_holds_the_arm_without_warning() -> None:
    warnings: list[str] = []
    loop = make_loop(params(), CommandType.TWIST, warnings)
    seen = drive(loop, READY, 10, twist("base_link", 0, 0, 0, 0, 0, 0), warnings=warnings)
    assert np.allclose(seen.positions[-1], READY)
    assert set(seen.statuses) == {ServoStatus.NO_WARNING} and warnings == []
