"""FK and IK of the AR4's ar_manipulator group, from the real URDF and SRDF."""

from __future__ import annotations

import math
import statistics
from functools import lru_cache

import numpy as np
import pytest
import yaml

from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.srdf import SemanticModel, parse_srdf
from ar4sim.description.urdf import UrdfModel, parse_urdf
from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory
from ar4sim.planning.kinematics import (
    GroupKinematics,
    IkSettings,
    IkStatus,
    KinematicsConfigError,
    pose_matrix,
)
from ar4sim.sim.pose import Pose

GROUP = "ar_manipulator"


@lru_cache(maxsize=4)
def robot(model: str = "mk3") -> tuple[UrdfModel, SemanticModel]:
    """Return the URDF and SRDF move_group loads (ar.urdf.xacro, ar.srdf.xacro)."""
    urdf = get_package_share_directory("annin_ar4_description") / "urdf" / "ar.urdf.xacro"
    srdf = get_package_share_directory("annin_ar4_moveit_config") / "srdf" / "ar.srdf.xacro"
    return (
        parse_urdf(process_xacro(urdf, {"ar_model": model})),
        parse_srdf(process_xacro(srdf, {"name": model})),
    )


@pytest.fixture(scope="module")
def kin() -> GroupKinematics:
    return GroupKinematics(*robot(), GROUP, random_seed=7)


def kinematics_yaml() -> dict[str, object]:
    path = get_package_share_directory("annin_ar4_moveit_config") / "config" / "kinematics.yaml"
    data: dict[str, object] = yaml.safe_load(path.read_text())
    return data


def rotation_angle(a: np.ndarray, b: np.ndarray) -> float:
    cos = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return math.acos(max(-1.0, min(1.0, cos)))


def test_group_is_the_chain_base_link_to_ee_link(kin: GroupKinematics) -> None:
    assert kin.joint_names == tuple(f"joint_{i}" for i in range(1, 7))
    assert (kin.base_link, kin.tip_link, kin.model_frame) == ("base_link", "ee_link", "world")
    assert kin.lower[0] == pytest.approx(math.radians(-170))
    assert kin.upper[3] == pytest.approx(math.radians(180))  # mk3's joint_4


@pytest.mark.parametrize("model", ["mk1", "mk3"])
def test_fk_agrees_with_the_description_tree(model: str) -> None:
    urdf, srdf = robot(model)
    kin = GroupKinematics(urdf, srdf, GROUP, random_seed=1)
    tree = KinematicTree(urdf)
    for _ in range(20):
        q = kin.random_positions()
        expected = tree.forward(dict(zip(kin.joint_names, q, strict=True)))
        poses = kin.link_poses(q)
        for link in ("link_1", "link_3", "link_6", "ee_link", "gripper_base_link"):
            np.testing.assert_allclose(poses[link], expected[link], atol=1e-9)
        np.testing.assert_allclose(kin.link_pose(q), expected["ee_link"], atol=1e-9)


def test_fk_with_a_placement_is_in_the_shared_world(kin: GroupKinematics) -> None:
    placement = Pose.from_xyz_rpy(1.0, 0.0, 0.0, yaw=math.pi / 2)
    q = (0.3, 0.2, -0.4, 0.1, 0.5, -0.2)
    in_world = kin.link_pose(q, "link_6", placement)
    np.testing.assert_allclose(in_world, pose_matrix(placement) @ kin.link_pose(q, "link_6"))
    home_tip = kin.link_pose((0.0,) * 6)
    world_tip = kin.link_pose((0.0,) * 6, placement=placement)
    # yaw 90°: the model's x axis is the world's y axis, offset by the placement.
    assert world_tip[0, 3] == pytest.approx(1.0 - home_tip[1, 3])
    assert world_tip[1, 3] == pytest.approx(home_tip[0, 3])


def test_fk_refuses_unknown_links_and_wrong_lengths(kin: GroupKinematics) -> None:
    with pytest.raises(KinematicsConfigError, match="unknown link 'hand'.*ee_link"):
        kin.link_pose((0.0,) * 6, "hand")
    with pytest.raises(KinematicsConfigError, match="expected 6 joint values.*found 5"):
        kin.link_pose((0.0,) * 5)


def test_ik_reaches_random_reachable_poses(kin: GroupKinematics) -> None:
    rng = np.random.default_rng(3)
    times, found = [], 0
    for _ in range(40):
        target = kin.link_pose(tuple(rng.uniform(kin.lower, kin.upper)))
        result = kin.solve_ik(target, seed=(0.0,) * 6, timeout_s=0.05)
        times.append(result.elapsed_s)
        if result.found:
            found += 1
            reached = kin.link_pose(result.positions)
            assert np.linalg.norm(reached[:3, 3] - target[:3, 3]) <= 1e-5
            assert rotation_angle(reached, target) <= 2e-5
            assert kin.within_limits(result.positions)
    assert found >= 38, f"found {found} of 40"
    print(f"median IK time {statistics.median(times) * 1e3:.2f} ms")


def test_ik_of_the_joystick_reset_pose(kin: GroupKinematics) -> None:
    # annin_ar4_joystick_servo's Start button: link_6 at (0, -0.35, 0.30), quaternion x0 y1 z0 w0.
    target = Pose((0.0, -0.35, 0.30), (0.0, 0.0, 1.0, 0.0))
    result = kin.solve_ik(target, link="link_6", seed=(0.0,) * 6, timeout_s=0.1)
    assert result.status is IkStatus.FOUND
    reached = kin.link_pose(result.positions, "link_6")
    np.testing.assert_allclose(reached[:3, 3], target.position, atol=1e-5)
    assert rotation_angle(reached, pose_matrix(target)) < 1e-4


def test_a_pose_beyond_reach_is_no_solution_at_once(kin: GroupKinematics) -> None:
    result = kin.solve_ik(Pose((2.0, 0.0, 0.5)), seed=(0.0,) * 6, timeout_s=1.0)
    assert result.status is IkStatus.NO_SOLUTION
    assert result.elapsed_s < 0.5  # told at once, not at the 1 s deadline
    assert len(result.positions) == 6


def test_an_unreachable_orientation_times_out_on_the_deadline(kin: GroupKinematics) -> None:
    # Within the reach sphere but inside the base: no configuration gets there.
    result = kin.solve_ik(Pose((0.0, 0.0, 0.02)), seed=(0.0,) * 6, timeout_s=0.2)
    assert result.status is IkStatus.TIMED_OUT
    # It searches until the deadline and stops there (a loaded machine may add a little).
    assert 0.2 <= result.elapsed_s < 0.6
    assert result.attempts > 1  # restarted from random configurations
    limited = kin.solve_ik(Pose((0.0, 0.0, 0.02)), timeout_s=1.0, max_attempts=3)
    assert (limited.status, limited.attempts) == (IkStatus.NO_SOLUTION, 3)


def test_position_only_ignores_the_orientation(kin: GroupKinematics) -> None:
    q = (0.4, 0.3, -0.5, 0.2, 0.6, 0.1)
    position = kin.link_pose(q)[:3, 3]
    odd = Pose.from_xyz_rpy(*position, roll=2.0, pitch=-1.0, yaw=0.3)
    full = kin.solve_ik(odd, seed=(0.0,) * 6, timeout_s=0.01)
    loose = kin.solve_ik(odd, seed=(0.0,) * 6, timeout_s=0.05, position_only=True)
    assert loose.found and loose.position_error_m <= 1e-5
    np.testing.assert_allclose(kin.link_pose(loose.positions)[:3, 3], position, atol=1e-5)
    assert not full.found or full.orientation_error_rad <= 1e-5


def test_validity_callback_rejects_candidates(kin: GroupKinematics) -> None:
    target = kin.link_pose((0.5, 0.2, -0.3, 0.4, 0.5, 0.0))
    seen: list[tuple[float, ...]] = []

    def elbow_rule(q: object) -> bool:
        values = tuple(q)  # type: ignore[call-overload]
        seen.append(values)
        return values[3] < 0.0  # accept only solutions with joint_4 negative

    result = kin.solve_ik(target, seed=(0.5, 0.2, -0.3, 0.4, 0.5, 0.0), timeout_s=0.5,
                          validity=elbow_rule)
    assert result.found and result.positions[3] < 0.0
    assert seen[0][3] > 0.0  # the seed's own solution was offered first and refused
    never = kin.solve_ik(target, timeout_s=0.5, max_attempts=4, validity=lambda q: False)
    assert never.status is IkStatus.NO_SOLUTION


def test_invalid_requests_return_a_status(kin: GroupKinematics) -> None:
    bad_link = kin.solve_ik(Pose((0.0, -0.3, 0.3)), link="hand")
    assert bad_link.status is IkStatus.INVALID_REQUEST and "ee_link" in bad_link.message
    bad_seed = kin.solve_ik(Pose((0.0, -0.3, 0.3)), seed=(0.0, 0.0))
    assert bad_seed.status is IkStatus.INVALID_REQUEST and "found 2" in bad_seed.message


def test_ik_target_in_the_shared_world(kin: GroupKinematics) -> None:
    placement = Pose((-1.0, 0.0, 0.0))
    q = (0.2, 0.1, -0.2, 0.0, 0.4, 0.0)
    target_world = kin.link_pose(q, placement=placement)
    result = kin.solve_ik(target_world, placement=placement, seed=(0.0,) * 6, timeout_s=0.05)
    assert result.found
    np.testing.assert_allclose(kin.link_pose(result.positions, placement=placement)[:3, 3],
                               target_world[:3, 3], atol=1e-5)


def test_same_random_seed_same_answer_and_fork_shares_the_model() -> None:
    urdf, srdf = robot()
    a = GroupKinematics(urdf, srdf, GROUP, random_seed=11)
    b = a.fork(random_seed=11)
    c = GroupKinematics(urdf, srdf, GROUP, random_seed=11)
    assert b._model is a._model
    target = Pose((0.0, 0.0, 0.02))
    ra = a.solve_ik(target, max_attempts=3, timeout_s=1.0)
    rc = c.solve_ik(target, max_attempts=3, timeout_s=1.0)
    assert ra.positions == rc.positions
    q = a.random_positions()
    np.testing.assert_array_equal(a.link_pose(q), b.link_pose(q))


def test_groups_that_are_no_serial_chain_are_refused() -> None:
    urdf, _ = robot()
    srdf = parse_srdf(
        """<robot name="mk3">
          <group name="jaws"><joint name="gripper_jaw1_joint"/><joint name="gripper_jaw2_joint"/>
          </group>
          <group name="flange"><joint name="ee_joint"/></group>
        </robot>""",
        source="inline.srdf",
    )
    with pytest.raises(KinematicsConfigError, match="'jaws': joints gripper_jaw2_joint are not"):
        GroupKinematics(urdf, srdf, "jaws")
    with pytest.raises(KinematicsConfigError, match="'flange' is not a serial chain"):
        GroupKinematics(urdf, srdf, "flange")
    with pytest.raises(KinematicsConfigError, match="no planning group 'arm'.*jaws, flange"):
        GroupKinematics(urdf, srdf, "arm")


def test_settings_from_kinematics_yaml() -> None:
    settings = IkSettings.from_parameters(kinematics_yaml(), GROUP)
    assert settings.timeout_s == 0.005
    assert (settings.position_tolerance_m, settings.max_iterations) == (1e-5, 500)
    assert not settings.position_only
    with pytest.raises(KinematicsConfigError, match="no solver configured for group 'ar_gripper'"):
        IkSettings.from_parameters(kinematics_yaml(), "ar_gripper")
    with pytest.raises(KinematicsConfigError, match="unknown keys timeout; valid are"):
        IkSettings.from_parameters({GROUP: {"timeout": 1.0}}, GROUP)
    with pytest.raises(KinematicsConfigError, match="timeout_s: expected a number of seconds > 0"):
        IkSettings.from_parameters({GROUP: {"kinematics_solver_timeout": 0.0}}, GROUP)
    only = IkSettings.from_parameters({GROUP: {"position_only_ik": True}}, GROUP)
    assert only.position_only
