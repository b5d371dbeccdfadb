"""The 3D scene of the page: a robot's links as frames holding their shapes, the world's models.

Every robot lives under `/robots/<label>`, placed by its model's pose in the world; its links are
flat children of that frame, each posed by tf from the robot's root link. A pose is sent to the
browser only when it changed, so a still arm costs nothing.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ar4sim.sim.pose import quat_from_matrix
from ar4sim.viewer.robot_visuals import RobotVisuals, VisualShape
from ar4sim.viewer.tf_buffer import Matrix

AXES_LENGTH_M = 0.06
AXES_RADIUS_M = 0.003
# Poses closer than this (m, or rad-ish on the quaternion) to the last one sent are not resent.
_POSE_EPS = 1e-6


def same_pose(a: Matrix, b: Matrix) -> bool:
    """Return whether two 4×4 poses differ by no more than the resend threshold."""
    # np.allclose costs ten times this, and the loop runs it for every link each tick.
    return float(np.max(np.abs(a - b))) <= _POSE_EPS


def pose_of(T: Matrix) -> tuple[tuple[float, float, float, float], tuple[float, float, float]]:
    """Return (wxyz, xyz) of a 4×4 pose, as viser takes them."""
    q = quat_from_matrix(T[:3, :3])
    return ((float(q[0]), float(q[1]), float(q[2]), float(q[3])),
            (float(T[0, 3]), float(T[1, 3]), float(T[2, 3])))


def rgb255(rgba: tuple[float, float, float, float]) -> tuple[int, int, int]:
    """Return an RGB colour of 0..1 floats as 0..255 integers."""
    return (int(round(rgba[0] * 255)), int(round(rgba[1] * 255)), int(round(rgba[2] * 255)))


def add_shape(scene: Any, name: str, shape: VisualShape) -> Any:
    """Add one visual shape under scene path `name`; return its handle (None if not drawable)."""
    wxyz, position = pose_of(shape.T_link_shape)
    colour = rgb255(shape.rgba)
    opacity = None if shape.rgba[3] >= 1.0 else float(shape.rgba[3])
    common = {"wxyz": wxyz, "position": position, "color": colour, "opacity": opacity}
    if shape.kind == "box":
        return scene.add_box(name, dimensions=shape.size[:3], **common)
    if shape.kind in ("cylinder", "capsule"):
        return scene.add_cylinder(name, radius=shape.size[0], height=shape.size[1], **common)
    if shape.kind == "sphere":
        return scene.add_icosphere(name, radius=shape.size[0], **common)
    if shape.kind == "mesh" and shape.mesh_path:
        import trimesh

        mesh: Any = trimesh.load(shape.mesh_path, force="mesh")
        vertices = np.asarray(mesh.vertices, dtype=np.float32) * np.asarray(
            shape.mesh_scale, dtype=np.float32
        )
        return scene.add_mesh_simple(name, vertices=vertices,
                                     faces=np.asarray(mesh.faces, dtype=np.uint32), **common)
    return None


class RobotDrawing:
    """One robot in the scene: its root frame, a frame per link and the links' shapes."""

    def __init__(self, scene: Any, label: str, visuals: RobotVisuals, show_axes: bool) -> None:
        self.scene = scene
        self.label = label
        self.visuals = visuals
        self.path = f"/robots/{label}"
        self.root = scene.add_frame(self.path, show_axes=False)
        self.links: dict[str, Any] = {}
        self._sent: dict[str, Matrix] = {}
        for link, shapes in visuals.links.items():
            frame = scene.add_frame(f"{self.path}/{link}", show_axes=show_axes,
                                    axes_length=AXES_LENGTH_M, axes_radius=AXES_RADIUS_M,
                                    visible=False)
            self.links[link] = frame
            for index, shape in enumerate(shapes):
                add_shape(scene, f"{self.path}/{link}/visual_{index}", shape)
        self._root_sent: Matrix | None = None

    def set_root_pose(self, T_world_root: Matrix) -> bool:
        """Place the robot's root link in the world; return whether anything was sent."""
        if self._root_sent is not None and same_pose(self._root_sent, T_world_root):
            return False
        wxyz, position = pose_of(T_world_root)
        self.root.wxyz, self.root.position = wxyz, position
        self._root_sent = T_world_root.copy()
        return True

    def set_link_poses(self, poses: dict[str, Matrix | None]) -> int:
        """Pose each link in the root frame (None: unknown, hidden); return how many changed."""
        changed = 0
        for link, T_root_link in poses.items():
            frame = self.links.get(link)
            if frame is None:
                continue
            if T_root_link is None:
                if frame.visible:
                    frame.visible = False
                    changed += 1
                continue
            last = self._sent.get(link)
            if last is not None and same_pose(last, T_root_link):
                continue
            wxyz, position = pose_of(T_root_link)
            frame.wxyz, frame.position = wxyz, position
            if not frame.visible:
                frame.visible = True
            self._sent[link] = T_root_link.copy()
            changed += 1
        return changed

    def set_axes(self, show: bool) -> None:
        """Show or hide the link frames' axes."""
        for frame in self.links.values():
            frame.show_axes = show

    def remove(self) -> None:
        """Take the robot out of the scene."""
        self.root.remove()
