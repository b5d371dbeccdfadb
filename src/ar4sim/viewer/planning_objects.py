"""The collision objects of an arm's planning scene, as the page draws them, and boxes to add.

A moveit_msgs/CollisionObject carries a pose in its header's frame and primitives posed in the
object's frame; the page draws each primitive as a shape in that header frame (the arm's
planning frame, or one of its links). Meshes are not drawn: move_group sends them by
reference only. The panel's boxes are ADD diffs of one box each, removed by REMOVE diffs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ar4sim.viewer.errors import ViewerError
from ar4sim.viewer.robot_visuals import VisualShape

ADD, REMOVE = 0, 1
BOX, SPHERE, CYLINDER = 1, 2, 3
#: The colour of scene objects: RViz's default scene-object green, half transparent.
OBJECT_RGBA = (0.0, 0.8, 0.2, 0.6)
COLLISION_OBJECT = "moveit_msgs/msg/CollisionObject"
WORLD_OBJECT_GEOMETRY = 16  # moveit_msgs/PlanningSceneComponents


@dataclass(frozen=True)
class SceneObject:
    """One collision object as drawn: its id, the frame its shapes are posed in, the shapes."""

    object_id: str
    frame: str
    shapes: tuple[VisualShape, ...]
    skipped: int = 0  # primitives or meshes the page cannot draw

    def signature(self) -> tuple[Any, ...]:
        """Return what decides whether a drawn object must be drawn again."""
        return (self.object_id, self.frame, tuple(
            (s.kind, s.size, tuple(np.round(s.T_link_shape, 6).ravel())) for s in self.shapes))


def pose_matrix(pose: Any) -> np.ndarray:
    """Return the 4×4 matrix of a geometry_msgs/Pose (a zero quaternion is the identity)."""
    from ar4sim.sim.pose import quat_to_matrix

    q = np.array([pose.orientation.w, pose.orientation.x, pose.orientation.y,
                  pose.orientation.z], dtype=float)
    norm = float(np.linalg.norm(q))
    T = np.eye(4)
    if norm > 1e-9:
        T[:3, :3] = quat_to_matrix(q / norm)
    T[:3, 3] = (pose.position.x, pose.position.y, pose.position.z)
    return T


def primitive_shape(primitive: Any, T_frame_shape: np.ndarray, where: str) -> VisualShape:
    """Return a shape_msgs/SolidPrimitive as a drawable shape; raise ViewerError if unknown."""
    kind = int(primitive.type)
    dims = [float(d) for d in primitive.dimensions]
    if kind == BOX and len(dims) == 3:
        return VisualShape("box", tuple(dims), T_frame_shape, OBJECT_RGBA)
    if kind == SPHERE and len(dims) >= 1:
        return VisualShape("sphere", (dims[0],), T_frame_shape, OBJECT_RGBA)
    if kind == CYLINDER and len(dims) >= 2:
        # SolidPrimitive lists a cylinder as [height, radius]; a visual shape as radius, length.
        return VisualShape("cylinder", (dims[1], dims[0]), T_frame_shape, OBJECT_RGBA)
    raise ViewerError(f"{where}: primitive of type {kind} with {len(dims)} dimensions cannot be"
                      " drawn; drawn: BOX=1 [x, y, z], SPHERE=2 [r], CYLINDER=3 [h, r]")


def scene_object(msg: Any) -> SceneObject:
    """Return a CollisionObject's drawable shapes, posed in its header's frame."""
    where = f"collision object {str(msg.id)!r}"
    T_frame_object = pose_matrix(msg.pose)
    poses = list(msg.primitive_poses)
    shapes = []
    skipped = len(msg.meshes) + len(msg.planes)
    for i, primitive in enumerate(msg.primitives):
        # MoveIt takes a missing primitive pose as the object's own.
        T_object_shape = pose_matrix(poses[i]) if i < len(poses) else np.eye(4)
        try:
            shapes.append(primitive_shape(primitive, T_frame_object @ T_object_shape, where))
        except ViewerError:
            skipped += 1
    return SceneObject(str(msg.id), str(msg.header.frame_id), tuple(shapes), skipped)


def scene_objects(planning_scene: Any) -> list[SceneObject]:
    """Return the world collision objects of a moveit_msgs/PlanningScene, by id order."""
    objects = [scene_object(o) for o in planning_scene.world.collision_objects]
    return sorted(objects, key=lambda o: o.object_id)


def box_object(store: Any, object_id: str, size: Sequence[float], position: Sequence[float],
               frame: str) -> Any:
    """Return a CollisionObject ADD of an axis-aligned box of `size` (m) centred at `position`."""
    from ar4sim.msgs.yaml import fill_message

    dims = [float(v) for v in size]
    centre = [float(v) for v in position]
    if len(dims) != 3 or not all(np.isfinite(dims)) or min(dims) <= 0.0:
        raise ViewerError(f"a box's size is three edges > 0 m, got {dims}")
    if len(centre) != 3 or not all(np.isfinite(centre)):
        raise ViewerError(f"a box's position is three finite coordinates in m, got {centre}")
    if not object_id or "/" in object_id:
        raise ViewerError(f"object id {object_id!r} must be non-empty and hold no '/'")
    x, y, z = centre
    return fill_message(store, COLLISION_OBJECT, {
        "id": object_id, "operation": ADD, "header": {"frame_id": frame},
        "pose": {"position": {"x": x, "y": y, "z": z}, "orientation": {"w": 1.0}},
        "primitives": [{"type": BOX, "dimensions": dims}],
        "primitive_poses": [{"orientation": {"w": 1.0}}],
    })


def remove_object(store: Any, object_id: str, frame: str) -> Any:
    """Return a CollisionObject REMOVE of `object_id`."""
    return store.new(COLLISION_OBJECT, id=object_id, operation=REMOVE,
                     header=store.new("std_msgs/msg/Header", frame_id=frame))


def apply_request(store: Any, objects: Sequence[Any]) -> Any:
    """Return an ApplyPlanningScene request: a scene diff of these collision object changes."""
    world = store.new("moveit_msgs/msg/PlanningSceneWorld", collision_objects=list(objects))
    scene = store.new("moveit_msgs/msg/PlanningScene", is_diff=True, world=world,
                      robot_state=store.new("moveit_msgs/msg/RobotState", is_diff=True))
    return store.new("moveit_msgs/srv/ApplyPlanningScene_Request", scene=scene)


def geometry_request(store: Any) -> Any:
    """Return a GetPlanningScene request for the world objects' geometry."""
    components = store.new("moveit_msgs/msg/PlanningSceneComponents",
                           components=WORLD_OBJECT_GEOMETRY)
    return store.new("moveit_msgs/srv/GetPlanningScene_Request", components=components)
