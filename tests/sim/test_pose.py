"""Poses compose like the URDF's fixed-axis transforms, and invert."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from ar4sim.description.kinematics import rotation_rpy
from ar4sim.sim.pose import Pose, quat_from_matrix, quat_to_matrix

angles = st.floats(min_value=-3.2, max_value=3.2, allow_nan=False)
lengths = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False)


@given(angles, angles, angles)
def test_rpy_quaternion_matches_the_descriptions_rotation(r: float, p: float, y: float) -> None:
    pose = Pose.from_xyz_rpy(0.0, 0.0, 0.0, r, p, y)
    np.testing.assert_allclose(pose.rotation(), rotation_rpy(r, p, y), atol=1e-12)
    q = quat_from_matrix(rotation_rpy(r, p, y))
    np.testing.assert_allclose(quat_to_matrix(q), rotation_rpy(r, p, y), atol=1e-9)


@given(lengths, lengths, lengths, angles, angles, angles)
def test_a_pose_composed_with_its_inverse_is_the_identity(
    x: float, y: float, z: float, r: float, p: float, yaw: float
) -> None:
    pose = Pose.from_xyz_rpy(x, y, z, r, p, yaw)
    identity = pose.compose(pose.inverse())
    np.testing.assert_allclose(identity.position, [0, 0, 0], atol=1e-9)
    np.testing.assert_allclose(identity.rotation(), np.eye(3), atol=1e-9)
    point = np.array([0.3, -0.2, 1.0])
    there = pose.compose(Pose(tuple(point)))  # type: ignore[arg-type]
    np.testing.assert_allclose(there.position, pose.rotation() @ point + [x, y, z], atol=1e-9)
