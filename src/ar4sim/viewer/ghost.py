"""A ghost arm: a semi-transparent copy of a robot's visuals at joint positions of its own.

It lives under the robot's root frame in the scene (`/robots/<label>/<name>`), so it stands
where the robot stands; its links are posed by forward kinematics of the robot's URDF, not by
tf. Only changed poses are sent, so a ghost at rest costs nothing.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import TYPE_CHECKING, Any

from ar4sim.viewer.robot_visuals import RobotVisuals
from ar4sim.viewer.scene import add_shape, pose_of, same_pose

if TYPE_CHECKING:
    from ar4sim.description.kinematics import KinematicTree
    from ar4sim.viewer.tf_buffer import Matrix

GHOST_OPACITY = 0.45


class GhostDrawing:
    """One ghost of a robot in the scene, hidden until `show` is called."""

    def __init__(self, scene: Any, parent_path: str, name: str, visuals: RobotVisuals,
                 tree: KinematicTree, rgba: tuple[float, float, float, float]) -> None:
        self.tree = tree
        self.path = f"{parent_path}/{name}"
        self.root = scene.add_frame(self.path, show_axes=False, visible=False)
        self.links: dict[str, Any] = {}
        self.shapes: list[Any] = []
        self._sent: dict[str, Matrix] = {}
        self.positions: dict[str, float] = {}
        for link, shapes in visuals.links.items():
            if link not in tree.model.links or not shapes:
                continue
            self.links[link] = scene.add_frame(f"{self.path}/{link}", show_axes=False)
            for index, shape in enumerate(shapes):
                tinted = replace(shape, rgba=(*rgba[:3], GHOST_OPACITY))
                handle = add_shape(scene, f"{self.path}/{link}/visual_{index}", tinted)
                if handle is not None:
                    self.shapes.append(handle)

    @property
    def visible(self) -> bool:
        """Return whether the ghost is shown."""
        return bool(self.root.visible)

    def show(self, positions: Mapping[str, float]) -> int:
        """Show the ghost at joint `positions` (others at 0); return how many poses were sent."""
        known = {k: float(v) for k, v in positions.items() if k in self.tree.joint_names}
        self.positions = known
        poses = self.tree.forward(known)
        sent = 0
        for link, frame in self.links.items():
            T = poses[link]
            last = self._sent.get(link)
            if last is not None and same_pose(last, T):
                continue
            frame.wxyz, frame.position = pose_of(T)
            self._sent[link] = T.copy()
            sent += 1
        if not self.root.visible:
            self.root.visible = True
            sent += 1
        return sent

    def hide(self) -> None:
        """Take the ghost out of the picture (it keeps its shapes for the next `show`)."""
        if self.root.visible:
            self.root.visible = False

    def remove(self) -> None:
        """Take the ghost out of the scene."""
        self.root.remove()
