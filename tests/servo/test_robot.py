"""The group's Jacobian and frames as servo uses them, checked against finite differences of FK."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.planning.kinematics import KinematicsConfigError

from .helpers import READY, servo_robot


def rotation_vector(r: np.ndarray) -> np.ndarray:
    angle = np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1))
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return axis / (2 * np.sin(angle)) * angle if angle > 1e-12 else np.zeros(3)


@pytest.mark.parametrize("q", [READY, np.array([0.4, -0.2, 0.3, 1.0, -0.6, 0.5])])
def test_the_jacobian_columns_are_the_tips_velocity_per_joint(q: np.ndarray) -> None:
    robot = servo_robot()
    jac = robot.jacobian(q)
    assert jac.shape == (6, 6)
    eps = 1e-6
    t0 = robot.tip_pose(q)
    for i in range(6):
        dq = np.zeros(6)
        dq[i] = eps
        t1 = robot.tip_pose(q + dq)
        assert (t1[:3, 3] - t0[:3, 3]) / eps == pytest.approx(jac[:3, i], abs=1e-5)
        assert rotation_vector(t1[:3, :3] @ t0[:3, :3].T) / eps == pytest.approx(
            jac[3:, i], abs=1e-5)


def test_frames_are_the_arms_links_and_its_root() -> None:
    robot = servo_robot()
    assert robot.planning_frame == "base_link" and robot.tip_link == "ee_link"
    assert np.allclose(robot.frame_pose(READY, "base_link"), np.eye(4))
    world = robot.frame_pose(READY, "world")
    assert world is not None
    tip = robot.frame_pose(READY, "ee_link")
    assert tip is not None and np.allclose(tip, robot.tip_pose(READY))
    assert robot.frame_pose(READY, "map") is None


def test_the_kinematics_jacobian_refuses_a_wrong_query() -> None:
    kinematics = servo_robot().kinematics
    with pytest.raises(KinematicsConfigError, match="expected 6 joint values"):
        kinematics.jacobian([0.0, 0.0])
    with pytest.raises(KinematicsConfigError, match="unknown link 'nowhere'"):
        kinematics.jacobian(READY, "nowhere")
