"""Rigid poses (position in m, unit quaternion w x y z) and their composition."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Vector = NDArray[np.float64]


def quat_from_rpy(roll: float, pitch: float, yaw: float) -> Vector:
    """Return the quaternion (w x y z) of fixed-axis roll, pitch, yaw (rad), as URDF and SDF use."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ]
    )


def quat_multiply(a: Vector, b: Vector) -> Vector:
    """Return the Hamilton product a ⊗ b of two quaternions (w x y z)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def quat_to_matrix(q: Vector) -> Vector:
    """Return the 3×3 rotation matrix of a unit quaternion (w x y z)."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_matrix(m: Vector) -> Vector:
    """Return the unit quaternion (w x y z, w ≥ 0) of a 3×3 rotation matrix."""
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    out = np.array(q)
    out /= np.linalg.norm(out)
    return out if out[0] >= 0 else -out


@dataclass(frozen=True)
class Pose:
    """A frame's pose in its parent: `position` (m) and `quaternion` (w x y z)."""

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quaternion: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    @classmethod
    def from_xyz_rpy(
        cls, x: float = 0.0, y: float = 0.0, z: float = 0.0,
        roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0,
    ) -> Pose:
        """Return the pose at (x, y, z) m turned by fixed-axis roll, pitch, yaw (rad)."""
        q = quat_from_rpy(roll, pitch, yaw)
        return cls((x, y, z), (float(q[0]), float(q[1]), float(q[2]), float(q[3])))

    @classmethod
    def from_arrays(cls, position: Vector, quaternion: Vector) -> Pose:
        """Return the pose of a position and a quaternion given as arrays."""
        p = [float(v) for v in position]
        q = np.asarray(quaternion, dtype=float)
        q = q / np.linalg.norm(q)
        return cls((p[0], p[1], p[2]), (float(q[0]), float(q[1]), float(q[2]), float(q[3])))

    def rotation(self) -> Vector:
        """Return the 3×3 rotation matrix."""
        return quat_to_matrix(np.array(self.quaternion))

    def compose(self, child: Pose) -> Pose:
        """Return self ∘ child: `child` (given in this frame) expressed in this frame's parent."""
        p = np.array(self.position) + self.rotation() @ np.array(child.position)
        q = quat_multiply(np.array(self.quaternion), np.array(child.quaternion))
        return Pose.from_arrays(p, q)

    def inverse(self) -> Pose:
        """Return the pose of the parent in this frame."""
        w, x, y, z = self.quaternion
        q_inv = np.array([w, -x, -y, -z])
        p = -(quat_to_matrix(q_inv) @ np.array(self.position))
        return Pose.from_arrays(p, q_inv)
