"""Collision objects of a planning scene: shapes, their poses, and the scene's root exception.

Dimensions follow shape_msgs/SolidPrimitive as MoveIt reads them: a box gives its three full
edge lengths, a sphere its radius, a cylinder (height, radius). Lengths are in m.
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ar4sim.planning.errors import PlanningError
from ar4sim.sim.pose import Pose

BOX = "box"
SPHERE = "sphere"
CYLINDER = "cylinder"
MESH = "mesh"
SHAPE_KINDS = (BOX, SPHERE, CYLINDER, MESH)
# How many dimensions each primitive needs, in shape_msgs order.
_DIMENSIONS = {BOX: ("x", "y", "z"), SPHERE: ("radius",), CYLINDER: ("height", "radius")}


class PlanningSceneError(PlanningError):
    """A planning scene asked for something it cannot hold or does not know."""


@dataclass(frozen=True)
class Shape:
    """One shape of an object at `pose` in the object's frame.

    `dimensions` as shape_msgs orders them (box x y z, sphere r, cylinder height radius); a mesh
    names a file MuJoCo reads (.stl, .obj) in `mesh_file` and is scaled by `scale`. MuJoCo
    collides a mesh as its convex hull.
    """

    kind: str
    dimensions: tuple[float, ...] = ()
    pose: Pose = Pose()
    mesh_file: str = ""
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)

    def __post_init__(self) -> None:
        if self.kind not in SHAPE_KINDS:
            raise PlanningSceneError(
                f"shape kind {self.kind!r} is not supported; valid: {', '.join(SHAPE_KINDS)}"
            )
        if self.kind == MESH:
            if not Path(self.mesh_file).is_file():
                raise PlanningSceneError(f"mesh shape: no such file {self.mesh_file!r}")
            if any(not s > 0 for s in self.scale):
                raise PlanningSceneError(f"mesh shape: scale must be > 0, got {self.scale}")
            return
        names = _DIMENSIONS[self.kind]
        if len(self.dimensions) != len(names) or not all(
            math.isfinite(d) and d > 0 for d in self.dimensions
        ):
            raise PlanningSceneError(
                f"{self.kind} shape needs {len(names)} dimensions > 0 m ({', '.join(names)}),"
                f" got {self.dimensions}"
            )

    @classmethod
    def box(cls, x: float, y: float, z: float, pose: Pose = Pose()) -> Shape:
        """Return a box of full edge lengths x, y, z (m)."""
        return cls(BOX, (x, y, z), pose)

    @classmethod
    def sphere(cls, radius: float, pose: Pose = Pose()) -> Shape:
        """Return a sphere of `radius` (m)."""
        return cls(SPHERE, (radius,), pose)

    @classmethod
    def cylinder(cls, height: float, radius: float, pose: Pose = Pose()) -> Shape:
        """Return a cylinder along its z axis of `height` and `radius` (m)."""
        return cls(CYLINDER, (height, radius), pose)

    @classmethod
    def mesh(
        cls,
        path: str | Path,
        scale: tuple[float, float, float] = (1.0, 1.0, 1.0),
        pose: Pose = Pose(),
    ) -> Shape:
        """Return the mesh in file `path`, scaled by `scale`."""
        return cls(MESH, (), pose, str(path), scale)


@dataclass(frozen=True)
class CollisionObject:
    """An object `id` made of `shapes`, at `pose` in the scene's frame (the planning arm's root)."""

    id: str
    shapes: tuple[Shape, ...]
    pose: Pose = Pose()

    def __post_init__(self) -> None:
        if not self.id:
            raise PlanningSceneError("a collision object needs a non-empty id")
        if not self.shapes:
            raise PlanningSceneError(f"collision object {self.id!r} has no shapes")


@dataclass(frozen=True)
class AttachedObject:
    """An object carried by planning-arm `link`, its pose given in that link's frame.

    It may touch `touch_links` (and always the carrying link) without that being a collision.
    """

    object: CollisionObject
    link: str
    touch_links: frozenset[str] = field(default_factory=frozenset)


def write_mesh_file(
    vertices: Sequence[Sequence[float]], triangles: Sequence[Sequence[int]], directory: Path,
    where: str = "mesh",
) -> Path:
    """Write a triangle mesh as a Wavefront .obj file in `directory` and return its path.

    MuJoCo reads meshes only from files; a mesh given as data (a shape_msgs/Mesh, a model of
    the running world) goes through one. Raises PlanningSceneError, naming `where`, for a mesh
    MuJoCo could not take: under 4 vertices, no triangle, or an index out of range.
    """
    if len(vertices) < 4 or not len(triangles):
        raise PlanningSceneError(f"{where}: a mesh needs at least 4 vertices and a triangle")
    count = len(vertices)
    if any(not 0 <= int(k) < count for t in triangles for k in t):
        raise PlanningSceneError(f"{where}: a triangle index is out of range 0..{count - 1}")
    lines = [f"v {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in vertices]
    lines += [f"f {int(a) + 1} {int(b) + 1} {int(c) + 1}" for a, b, c in triangles]
    fd, name = tempfile.mkstemp(suffix=".obj", dir=directory)
    with open(fd, "w", encoding="ascii") as out:
        out.write("\n".join(lines) + "\n")
    return Path(name)
