"""The servoed group's kinematics in its planning frame: joint bounds, frames, tip pose, Jacobian.

The planning frame is the group's base link (the IK solver's base frame in MoveIt), e.g.
`base_link`; any link of the arm's URDF, its root (`world`) included, is a frame a command may
be given in.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from ar4sim.description.srdf import SemanticModel
from ar4sim.description.urdf import UrdfModel
from ar4sim.planning.errors import PlanningError
from ar4sim.planning.kinematics import GroupKinematics
from ar4sim.planning.scene import group_bounds
from ar4sim.servo.errors import ServoConfigError

Matrix = NDArray[np.float64]


class ServoRobot:
    """Kinematics of one serial group, every pose and Jacobian in the group's planning frame.

    Holds its own MuJoCo state: one instance serves one thread (the servo loop).
    """

    def __init__(self, urdf: UrdfModel, srdf: SemanticModel, group: str,
                 joint_limits: Mapping[str, Any] | None = None) -> None:
        try:
            self.kinematics = GroupKinematics(urdf, srdf, group)
            bounds = group_bounds(urdf, self.kinematics.joint_names, joint_limits or {})
        except PlanningError as exc:
            raise ServoConfigError(f"parameter moveit_servo.move_group_name: {group!r}: {exc}") \
                from exc
        self.group = group
        self.joint_names: tuple[str, ...] = self.kinematics.joint_names
        self.planning_frame = self.kinematics.base_link
        self.tip_link = self.kinematics.tip_link
        self.root = urdf.root
        self.frames = frozenset((*self.kinematics.links, self.root))
        self.lower = np.array([b.lower for b in bounds])
        self.upper = np.array([b.upper for b in bounds])
        # A joint without a velocity limit is not scaled for speed (MoveIt's velocity_bounded_).
        self.max_velocity = np.array([b.max_velocity or np.inf for b in bounds])
        zeros = np.zeros(len(self.joint_names))
        # The base link sits upstream of every group joint: its pose never changes.
        self._T_model_planning = self._model_pose(zeros, self.planning_frame)
        self._R_planning_model = self._T_model_planning[:3, :3].T

    @property
    def dof(self) -> int:
        """Return the number of group joints."""
        return len(self.joint_names)

    def _model_pose(self, q: Sequence[float] | Matrix, frame: str) -> Matrix:
        if frame == self.root:
            return np.eye(4)
        return np.asarray(self.kinematics.link_pose(cast(Sequence[float], q), frame))

    def frame_pose(self, q: Sequence[float] | Matrix, frame: str) -> Matrix | None:
        """Return T_planning_frame at joint values `q`; None for a frame the arm does not know."""
        if frame not in self.frames:
            return None
        if frame == self.planning_frame:
            return np.eye(4)
        return np.asarray(np.linalg.solve(self._T_model_planning, self._model_pose(q, frame)))

    def tip_pose(self, q: Sequence[float] | Matrix) -> Matrix:
        """Return T_planning_tip at joint values `q`."""
        pose = self.frame_pose(q, self.tip_link)
        assert pose is not None  # the tip is a link of the arm
        return pose

    def jacobian(self, q: Sequence[float] | Matrix) -> Matrix:
        """Return the 6×n tip Jacobian [linear; angular] in planning-frame axes."""
        j = self.kinematics.jacobian(q)
        r = self._R_planning_model
        return np.vstack((r @ j[:3], r @ j[3:]))
