"""Time-optimal timing of AR4 joint paths under the URDF and joint_limits.yaml limits."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pytest

from ar4sim.description.urdf import UrdfModel, parse_urdf
from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory
from ar4sim.planning.time_parameterization import (
    BlendedPath,
    JointMotionLimit,
    TimeOptimalParameterization,
    TimeParameterizationConfigError,
    TimingResult,
    TimingStatus,
    TotgSettings,
    motion_limits,
    scaling_factor,
)
from description.ar4_files import moveit_parameters

ARM = tuple(f"joint_{i}" for i in range(1, 7))
PATH = [
    [0.0] * 6,
    [0.5, 0.3, 0.0, 0.0, 0.0, 0.0],
    [0.5, 0.3, -0.5, 0.2, 0.0, 0.0],
    [1.0, 0.0, -0.5, 0.2, 0.4, 0.1],
]


@lru_cache(maxsize=1)
def urdf() -> UrdfModel:
    path = get_package_share_directory("annin_ar4_description") / "urdf" / "ar.urdf.xacro"
    return parse_urdf(process_xacro(path, {"ar_model": "mk3"}))


@lru_cache(maxsize=1)
def joint_limits() -> dict[str, object]:
    data: dict[str, object] = moveit_parameters(
        "joint_limits.yaml")["robot_description_planning"]["joint_limits"]
    return data


@pytest.fixture(scope="module")
def totg() -> TimeOptimalParameterization:
    return TimeOptimalParameterization(motion_limits(urdf(), ARM, joint_limits()))


def arrays(result: TimingResult) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    p = result.points
    return (np.array([x.positions for x in p]), np.array([x.velocities for x in p]),
            np.array([x.accelerations for x in p]), np.array([x.time_from_start_s for x in p]))


def test_limits_come_from_the_urdf_and_joint_limits_yaml() -> None:
    limits = motion_limits(urdf(), (*ARM, "gripper_jaw1_joint"), joint_limits())
    assert limits[0] == JointMotionLimit("joint_1", 1.0472, 0.5236)
    assert limits[-1] == JointMotionLimit("gripper_jaw1_joint", 0.05, 0.1)


def test_missing_or_bad_limits_are_refused_when_built() -> None:
    with pytest.raises(TimeParameterizationConfigError,
                       match="'joint_2' has no acceleration limit.*has_acceleration_limits"):
        motion_limits(urdf(), ARM, {"joint_1": joint_limits()["joint_1"]})
    with pytest.raises(TimeParameterizationConfigError, match="'ee_joint' is not a moving joint"):
        motion_limits(urdf(), ("ee_joint",), joint_limits())
    with pytest.raises(TimeParameterizationConfigError, match="needs a numeric max_"):
        motion_limits(urdf(), ("joint_1",), {"joint_1": {"has_acceleration_limits": True}})
    with pytest.raises(TimeParameterizationConfigError, match="resample_dt: expected a finite"):
        TotgSettings(resample_dt=0.0)


def test_one_joint_move_is_the_triangular_profile(totg: TimeOptimalParameterization) -> None:
    # 1 rad from rest at 0.5236 rad/s² never reaches 1.0472 rad/s: 2·sqrt(1/0.5236) s.
    result = totg.compute([[0.0] * 6, [1.0, 0, 0, 0, 0, 0]])
    assert result.status is TimingStatus.SUCCESS
    assert result.duration_s == pytest.approx(2 * math.sqrt(1 / 0.5236), rel=0.01)
    q, qd, _, _ = arrays(result)
    assert np.max(qd[:, 0]) == pytest.approx(0.72, abs=0.02)
    np.testing.assert_allclose(q[-1], [1.0, 0, 0, 0, 0, 0], atol=1e-9)


@pytest.mark.parametrize("scaling", [1.0, 0.5, 0.2])
def test_limits_hold_at_every_point(totg: TimeOptimalParameterization, scaling: float) -> None:
    result = totg.compute(PATH, scaling, scaling)
    assert result.status is TimingStatus.SUCCESS
    q, qd, qdd, t = arrays(result)
    assert np.all(np.abs(qd) <= 1.0472 * scaling * (1 + 1e-6))
    assert np.all(np.abs(qdd) <= 0.5236 * scaling * (1 + 1e-6))
    np.testing.assert_allclose(qd[0], 0.0, atol=1e-12)
    np.testing.assert_allclose(qd[-1], 0.0, atol=1e-12)
    np.testing.assert_allclose(q[0], PATH[0], atol=1e-9)
    np.testing.assert_allclose(q[-1], PATH[-1], atol=1e-9)
    steps = np.diff(t)
    assert np.all(steps > 0)
    np.testing.assert_allclose(steps[:-1], 0.1, atol=1e-9)
    assert 0 < steps[-1] <= 0.1 + 1e-9


def test_the_path_stays_within_tolerance_of_the_waypoints(
    totg: TimeOptimalParameterization,
) -> None:
    path = BlendedPath(np.array(PATH), 0.1)
    ss = np.linspace(*path.path_interval, 2000)
    points = path(ss)
    # Each corner waypoint is passed within the path tolerance, never farther.
    for corner in PATH[1:-1]:
        distance = np.min(np.linalg.norm(points - np.array(corner), axis=1))
        assert 1e-4 < distance <= 0.1 + 1e-6
    np.testing.assert_allclose(np.linalg.norm(path(ss, 1), axis=1), 1.0, atol=1e-9)


def test_scaling_half_is_slower(totg: TimeOptimalParameterization) -> None:
    full = totg.compute(PATH, 1.0, 1.0).duration_s
    half = totg.compute(PATH, 0.5, 0.5).duration_s
    assert half > 1.3 * full


def test_out_of_range_scaling_means_full_speed(totg: TimeOptimalParameterization) -> None:
    assert [scaling_factor(v) for v in (0.0, -1.0, 1.5, 0.3)] == [1.0, 1.0, 1.0, 0.3]
    assert totg.compute(PATH, 0.0, 0.0).duration_s == totg.compute(PATH).duration_s


def test_single_and_duplicate_waypoints(totg: TimeOptimalParameterization) -> None:
    single = totg.compute([[0.1, 0.2, 0.3, 0.0, 0.0, 0.0]])
    assert single.status is TimingStatus.SUCCESS and len(single.points) == 1
    assert single.points[0].time_from_start_s == 0.0
    assert single.points[0].velocities == (0.0,) * 6
    same = totg.compute([[0.1] * 6, [0.1] * 6, [0.1 + 1e-4] * 6])
    assert len(same.points) == 1
    doubled = totg.compute([PATH[0], PATH[1], PATH[1], PATH[2], PATH[3], PATH[3]])
    plain = totg.compute(PATH)
    assert doubled.status is TimingStatus.SUCCESS
    assert doubled.duration_s == pytest.approx(plain.duration_s, rel=1e-9)


def test_bad_paths_return_a_status(totg: TimeOptimalParameterization) -> None:
    short = totg.compute([[0.0] * 6, [0.0] * 5])
    assert short.status is TimingStatus.INVALID_PATH and "waypoint 1 has 5 values" in short.message
    assert totg.compute([]).status is TimingStatus.INVALID_PATH
    assert totg.compute([[math.nan] * 6]).status is TimingStatus.INVALID_PATH


def test_a_dense_path_with_collinear_points(totg: TimeOptimalParameterization) -> None:
    # OMPL interpolates its solutions into many short, mostly collinear segments.
    corners = np.array(
        [[0.0] * 6, [0.8, -0.4, 0.3, 0.5, -0.2, 0.6], [0.2, 0.3, -0.6, 0.0, 0.7, 0.0]]
    )
    dense = [a + (b - a) * f for a, b in zip(corners[:-1], corners[1:], strict=True)
             for f in np.linspace(0.0, 1.0, 30, endpoint=False)] + [corners[-1]]
    result = totg.compute(dense)
    assert result.status is TimingStatus.SUCCESS
    q, qd, qdd, _ = arrays(result)
    np.testing.assert_allclose(q[-1], corners[-1], atol=1e-9)
    assert np.all(np.abs(qd) <= 1.0472 * (1 + 1e-6)) and np.all(np.abs(qdd) <= 0.5236 * (1 + 1e-6))


def test_random_long_paths_keep_every_sample_within_the_limits(
    totg: TimeOptimalParameterization,
) -> None:
    # Long random walks have many blends; a sample between toppra's grid points used to land
    # on an excess that a stretch of the timing then moved to another sample.
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(40):
        path = np.cumsum(rng.normal(0.0, 0.3, (int(rng.integers(3, 30)), 6)), axis=0)
        result = totg.compute(path)
        assert result.status is TimingStatus.SUCCESS, result.message
        q, qd, qdd, times = arrays(result)
        np.testing.assert_allclose(q[0], path[0], atol=1e-9)
        np.testing.assert_allclose(q[-1], path[-1], atol=1e-9)
        worst = max(worst, float(np.max(np.abs(qd) / 1.0472)),
                    float(np.max(np.abs(qdd) / 0.5236)))
    assert worst <= 1.0 + 1e-6
    assert worst > 0.95  # time-optimal: some sample rides a limit
