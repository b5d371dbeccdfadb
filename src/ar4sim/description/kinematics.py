"""Forward kinematics and Jacobians of a URDF tree, with numpy.

Poses are 4×4 homogeneous transforms `T_root_link` (the link frame seen from the root link);
joint values are in rad (revolute, continuous) or m (prismatic). A mimic joint takes
multiplier · q_source + offset and is never an input.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from ar4sim.description.errors import InvalidModelError, expected_found
from ar4sim.description.urdf import Joint, Origin, UrdfModel

Matrix = NDArray[np.float64]


def rotation_rpy(roll: float, pitch: float, yaw: float) -> Matrix:
    """Return the 3×3 rotation Rz(yaw) · Ry(pitch) · Rx(roll), URDF's fixed-axis convention."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def rotation_axis_angle(axis: Sequence[float], angle: float) -> Matrix:
    """Return the 3×3 rotation by `angle` (rad) about unit vector `axis` (Rodrigues)."""
    x, y, z = axis
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def origin_transform(origin: Origin) -> Matrix:
    """Return the 4×4 transform of a joint or shape origin."""
    t = np.eye(4)
    t[:3, :3] = rotation_rpy(*origin.rpy)
    t[:3, 3] = origin.xyz
    return t


def joint_motion(joint: Joint, q: float) -> Matrix:
    """Return the 4×4 motion a joint adds after its origin at value `q`."""
    t = np.eye(4)
    if joint.type in ("revolute", "continuous"):
        t[:3, :3] = rotation_axis_angle(joint.axis, q)
    elif joint.type == "prismatic":
        t[:3, 3] = np.asarray(joint.axis) * q
    return t


class KinematicTree:
    """Forward kinematics and Jacobians of one URDF model (immutable once built)."""

    def __init__(self, model: UrdfModel) -> None:
        self.model = model
        self._order = list(model.walk())
        self._origins = {j.name: origin_transform(j.origin) for j in self._order}
        # Inputs: the moving joints that are not mimics, parents first.
        self.joint_names: tuple[str, ...] = tuple(
            j.name for j in self._order if j.moves and j.mimic is None
        )

    def joint_values(self, q: Mapping[str, float]) -> dict[str, float]:
        """Return the value of every moving joint, mimics computed, missing inputs at 0."""
        unknown = sorted(set(q) - set(self.joint_names))
        if unknown:
            raise InvalidModelError(
                expected_found(
                    "joint values", "names among " + ", ".join(self.joint_names), ", ".join(unknown)
                ),
                self.model.source,
            )
        values = {name: float(q.get(name, 0.0)) for name in self.joint_names}
        for joint in self._order:
            if joint.mimic is not None:
                source = values[joint.mimic.joint]
                values[joint.name] = joint.mimic.multiplier * source + joint.mimic.offset
        return values

    def forward(self, q: Mapping[str, float]) -> dict[str, Matrix]:
        """Return T_root_link of every link at joint values `q`."""
        values = self.joint_values(q)
        poses = {self.model.root: np.eye(4)}
        for joint in self._order:
            t = poses[joint.parent] @ self._origins[joint.name]
            if joint.moves:
                t = t @ joint_motion(joint, values[joint.name])
            poses[joint.child] = t
        return poses

    def link_pose(self, link: str, q: Mapping[str, float]) -> Matrix:
        """Return T_root_link of `link` at joint values `q`."""
        poses = self.forward(q)
        if link not in poses:
            raise InvalidModelError(
                expected_found("link", "one of " + ", ".join(poses), repr(link)), self.model.source
            )
        return poses[link]

    def jacobian(
        self, link: str, q: Mapping[str, float], joints: Sequence[str] | None = None
    ) -> Matrix:
        """Return the 6×n geometric Jacobian of `link`'s origin in the root frame.

        Rows are linear velocity (m/s) then angular velocity (rad/s); columns follow `joints`
        (default: `joint_names`). A mimic joint on the chain adds its multiplier times its own
        column to the column of the joint it follows.
        """
        columns = list(self.joint_names if joints is None else joints)
        index = {name: i for i, name in enumerate(columns)}
        poses = self.forward(q)
        values = self.joint_values(q)
        p_tip = poses[link][:3, 3] if link in poses else None
        if p_tip is None:
            raise InvalidModelError(
                expected_found("link", "one of " + ", ".join(poses), repr(link)), self.model.source
            )
        jac = np.zeros((6, len(columns)))
        for joint in self.model.chain(link):
            if not joint.moves:
                continue
            source, scale = joint.name, 1.0
            if joint.mimic is not None:
                source, scale = joint.mimic.joint, joint.mimic.multiplier
            if source not in index:
                continue
            frame = poses[joint.parent] @ self._origins[joint.name]
            frame = frame @ joint_motion(joint, values[joint.name])
            axis = frame[:3, :3] @ np.asarray(joint.axis)
            if joint.type == "prismatic":
                column = np.concatenate([axis, np.zeros(3)])
            else:
                column = np.concatenate([np.cross(axis, p_tip - frame[:3, 3]), axis])
            jac[:, index[source]] += scale * column
        return jac
