"""What the viewer draws of a robot: its links' visual shapes and the joints a user can move."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ar4sim.viewer.errors import ViewerError

if TYPE_CHECKING:
    from ar4sim.description.urdf import UrdfModel

Matrix = NDArray[np.float64]

#: Colour of a visual without a material (URDF leaves it to the viewer; RViz uses light grey).
DEFAULT_RGBA = (0.8, 0.8, 0.8, 1.0)
#: The link a planner aims: the AR4's tool frame, else the last link of the longest chain.
END_EFFECTOR_LINK = "ee_link"


@dataclass(frozen=True)
class VisualShape:
    """One visual of a link: kind (box, cylinder, capsule, sphere, mesh), size (m), pose, colour.

    `size` follows the URDF model (box: edges; cylinder/capsule: radius, length; sphere:
    radius). `T_link_shape` is the shape's pose in its link frame. `mesh_path` is set for meshes.
    """

    kind: str
    size: tuple[float, ...]
    T_link_shape: Matrix
    rgba: tuple[float, float, float, float]
    mesh_path: str = ""
    mesh_scale: tuple[float, float, float] = (1.0, 1.0, 1.0)


@dataclass(frozen=True)
class MovableJoint:
    """A joint a slider moves: name, kind (revolute, prismatic, continuous), limits (rad or m)."""

    name: str
    kind: str
    lower: float
    upper: float


@dataclass(frozen=True)
class RobotVisuals:
    """A robot as the viewer sees it: root frame, visuals per link, movable joints, tool link."""

    name: str
    root: str
    links: dict[str, tuple[VisualShape, ...]]
    joints: tuple[MovableJoint, ...]
    end_effector: str

    def joint(self, name: str) -> MovableJoint | None:
        """Return the movable joint called `name`, or None."""
        return next((j for j in self.joints if j.name == name), None)


def robot_visuals(urdf: str, source: str = "<robot_description>") -> RobotVisuals:
    """Return what to draw of the robot in URDF text `urdf`; raise ViewerError if it is bad."""
    from ar4sim.description.errors import DescriptionError
    from ar4sim.description.kinematics import origin_transform
    from ar4sim.description.meshes import resolve_mesh
    from ar4sim.description.urdf import parse_urdf

    try:
        model = parse_urdf(urdf, source)
    except DescriptionError as exc:
        raise ViewerError(f"cannot draw the robot of {source}: {exc}") from exc
    links: dict[str, tuple[VisualShape, ...]] = {}
    for link in model.links.values():
        shapes = []
        for visual in link.visuals:
            geometry = visual.geometry
            mesh_path = ""
            if geometry.kind == "mesh":
                try:
                    mesh_path = str(resolve_mesh(geometry.filename, source=source))
                except DescriptionError:
                    # A mesh this host cannot find is left out rather than failing the robot.
                    continue
            shapes.append(VisualShape(
                kind=geometry.kind, size=tuple(geometry.size),
                T_link_shape=origin_transform(visual.origin),
                rgba=visual.rgba or DEFAULT_RGBA, mesh_path=mesh_path,
                mesh_scale=geometry.scale,
            ))
        links[link.name] = tuple(shapes)
    joints = []
    for joint in model.walk():
        if not joint.moves or joint.mimic is not None:
            continue
        limit = joint.limit
        if joint.type == "continuous" or limit is None:
            lower, upper = -np.pi, np.pi
        else:
            lower, upper = float(limit.lower), float(limit.upper)
        joints.append(MovableJoint(joint.name, joint.type, lower, upper))
    return RobotVisuals(model.name, model.root, links, tuple(joints), _end_effector(model))


def _end_effector(model: UrdfModel) -> str:
    if END_EFFECTOR_LINK in model.links:
        return END_EFFECTOR_LINK
    return max(model.links, key=lambda name: len(model.chain(name)))
