"""Execution checks: start tolerance, allowed duration, and re-checking what is left of a path
when the other arm moves into it."""

from __future__ import annotations

import math

import pytest

from ar4sim.planning.error_codes import MoveItErrorCodes
from ar4sim.planning.execution import (
    ExecutionConfigError,
    ExecutionSettings,
    allowed_duration_s,
    check_start,
    remaining_path_check,
    remaining_path_valid,
    remaining_positions,
    start_deviation,
)
from ar4sim.planning.scene import PlanningScene
from ar4sim.planning.time_parameterization import TimedPoint
from ar4sim.sim.pose import Pose

from .test_pipeline import JOINTS, OTHER_REACHING, robot

AR4 = ExecutionSettings(allowed_execution_duration_scaling=1.2)  # what the AR4 launch sets


def point(t: float, *q: float) -> TimedPoint:
    zero = (0.0,) * len(q)
    return TimedPoint(tuple(q), zero, zero, t)


def test_start_deviation_is_the_largest_joint_difference() -> None:
    assert start_deviation((0.0, 0.5, -0.2), (0.001, 0.49, -0.2)) == pytest.approx(0.01)
    assert start_deviation((0.0,), (0.0, 0.0)) == math.inf
    assert start_deviation((math.nan,), (0.0,)) == math.inf


def test_start_beyond_the_tolerance_is_control_failed_naming_the_joint() -> None:
    assert check_start((0.0, 0.5), (0.005, 0.495), AR4) == (MoveItErrorCodes.SUCCESS, "")
    code, message = check_start((0.0, 0.5), (0.0, 0.52), AR4, joint_names=("joint_1", "joint_2"))
    assert code == MoveItErrorCodes.CONTROL_FAILED == -4
    assert "deviates from current robot state more than 0.01 at joint_2" in message
    assert check_start((0.0,), (0.0, 0.0), AR4)[0] == MoveItErrorCodes.CONTROL_FAILED
    assert check_start((0.0,), (math.nan,), AR4)[0] == MoveItErrorCodes.CONTROL_FAILED
    off = ExecutionSettings(allowed_start_tolerance=0.0)  # 0 disables the check
    assert check_start((0.0,), (1.0,), off)[0] == MoveItErrorCodes.SUCCESS


def test_allowed_duration_is_scaled_plus_margin_unless_monitoring_is_off() -> None:
    assert allowed_duration_s(2.0, AR4) == pytest.approx(2.0 * 1.2 + 0.5)
    assert allowed_duration_s(2.0, ExecutionSettings()) == pytest.approx(2.7)
    unmonitored = ExecutionSettings(execution_duration_monitoring=False)
    assert allowed_duration_s(2.0, unmonitored) == math.inf


def test_settings_from_parameters_and_their_validation() -> None:
    settings = ExecutionSettings.from_parameters({
        "trajectory_execution.allowed_execution_duration_scaling": 1.2,
        "trajectory_execution.allowed_goal_duration_margin": 0.5,
        "trajectory_execution.allowed_start_tolerance": 0.01,
        "robot_description": "<robot/>",
    })
    assert settings == AR4
    with pytest.raises(ExecutionConfigError, match="allowed_start_tolerance: expected rad ≥ 0"):
        ExecutionSettings(allowed_start_tolerance=-0.1)
    with pytest.raises(ExecutionConfigError, match="expected a number, got 'fast'"):
        ExecutionSettings.from_parameters(
            {"trajectory_execution.allowed_execution_duration_scaling": "fast"}
        )
    with pytest.raises(ExecutionConfigError, match="execution_duration_monitoring"):
        ExecutionSettings.from_parameters(
            {"trajectory_execution.execution_duration_monitoring": "yes"}
        )


def test_remaining_positions_start_where_the_arm_is_now() -> None:
    points = [point(0.0, 0.0), point(0.1, 0.1), point(0.2, 0.3)]
    assert remaining_positions(points, 0.05) == [pytest.approx((0.05,)), (0.1,), (0.3,)]
    assert remaining_positions(points, 0.0) == [(0.0,), (0.1,), (0.3,)]
    assert remaining_positions(points, 5.0) == [(0.3,)]
    assert remaining_positions([], 1.0) == []


def test_the_other_arm_moving_into_the_remaining_path_invalidates_it() -> None:
    text, urdf, srdf, limits = robot()
    scene = PlanningScene(urdf, srdf, joint_limits=limits)
    scene.add_robot("right", text, Pose((1.0, 0.0, 0.0)))
    # This arm sweeps joint_1 through +x, reaching low and long towards the other arm.
    sweep = [(-math.pi / 2 + a, 0.9, -1.0, 0.0, 0.0, 0.0) for a in (-0.9, -0.45, 0.0, 0.45, 0.9)]
    assert remaining_path_valid(scene.validity_checker(), sweep, 0.01)
    scene.set_robot_positions("right", dict(zip(JOINTS, OTHER_REACHING, strict=True)))
    moved = scene.validity_checker()  # the scene after the geometry update
    assert not remaining_path_valid(moved, sweep, 0.01)
    found = remaining_path_check(moved, sweep, 0.01)
    assert any(c.second.startswith("right/") for c in found.validity.contacts)
    # What is already behind the arm does not matter: the part left beyond +x is clear.
    assert remaining_path_valid(moved, sweep[3:], 0.01)
    assert remaining_path_valid(moved, [], 0.01)
