"""move_group's planning scene interface: collision objects, attached objects, ACM, scene state.

One `SceneInterface` per move_group. It turns the moveit_msgs scene messages (topics
`collision_object`, `attached_collision_object`, `planning_scene`, `planning_scene_world`, services
`apply_planning_scene`, `get_planning_scene`) into operations on the node's `PlanningScene`, and
builds the `monitored_planning_scene` messages (a full scene first, then a full scene after every
world/ACM change, a state diff after own-arm motion, at most `publish_planning_scene_hz`).

The other arms are robots of the planning scene (`PlanningScene.add_robot`), not world objects:
none of these operations can reach them. They are *not* shown in `monitored_planning_scene` or
`get_planning_scene` either (no reserved ids appear): a client that copies the scene back with a
full `apply_planning_scene` (pymoveit2's clear-all) thus never sees, copies or deletes them, and
the ar4sim viewer shows every arm from the world itself. Ids with '/' and ids naming an arm link
are refused (`right_arm/link_3` style names belong to the other arms).

Deliberate choices where MoveIt leaves room: an empty `header.frame_id` means the model frame
`world` (for an attached object: the carrying link); a full scene whose ACM has no entries keeps
the current ACM (MoveIt would drop every SRDF pair and make the arm collide with itself); planes
and cones are refused with a warning (MuJoCo cannot check them as MoveIt's FCL does).
"""

from __future__ import annotations

import tempfile
import threading
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ar4sim.nodes.moveit_ros_move_group.conversions import ConversionError, pose_from_msg
from ar4sim.planning.collision import AllowedCollisionMatrix
from ar4sim.planning.errors import PlanningError
from ar4sim.planning.objects import CollisionObject, PlanningSceneError, Shape, write_mesh_file
from ar4sim.sim.pose import Pose

if TYPE_CHECKING:
    from ar4sim.planning.scene import PlanningScene

ADD, REMOVE, APPEND, MOVE = 0, 1, 2, 3
OPERATIONS = {ADD: "ADD", REMOVE: "REMOVE", APPEND: "APPEND", MOVE: "MOVE"}
BOX, SPHERE, CYLINDER = 1, 2, 3
# moveit_msgs/PlanningSceneComponents bits.
SCENE_SETTINGS = 1
ROBOT_STATE = 2
ROBOT_STATE_ATTACHED_OBJECTS = 4
WORLD_OBJECT_NAMES = 8
WORLD_OBJECT_GEOMETRY = 16
TRANSFORMS = 64
ALLOWED_COLLISION_MATRIX = 128
LINK_PADDING_AND_SCALING = 256
OBJECT_COLORS = 512
DEFAULT_SCENE_NAME = "(noname)"
MODEL_FRAME = "world"


DEFAULT_PUBLISH_HZ = 4.0


class SceneMessageError(PlanningError):
    """A scene message that cannot be applied; the text says which field and why."""


def publish_hz(parameters: Mapping[str, Any]) -> float:
    """Return `publish_planning_scene_hz` of move_group's parameters (MoveIt's default 4.0)."""
    value = parameters.get("publish_planning_scene_hz", DEFAULT_PUBLISH_HZ)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value <= 1000:
        raise SceneMessageError(
            f"parameter publish_planning_scene_hz: {value!r} is not a rate in (0, 1000] Hz")
    return float(value)


# -- messages → plain data ------------------------------------------------------------------------

def _shape_pose(poses: Sequence[Any], index: int) -> Pose:
    # MoveIt takes missing shape poses as identity.
    return pose_from_msg(poses[index]) if index < len(poses) else Pose()


def shapes_from_msg(msg: Any, mesh_dir: Path) -> tuple[Shape, ...]:
    """Return the shapes of a moveit_msgs CollisionObject, in the object's frame.

    Meshes are written as .obj files under `mesh_dir` (MuJoCo reads meshes from files).
    """
    where = f"collision object {str(msg.id)!r}"
    shapes: list[Shape] = []
    poses = list(msg.primitive_poses)
    for i, primitive in enumerate(msg.primitives):
        dims = tuple(float(d) for d in primitive.dimensions)
        pose = _shape_pose(poses, i)
        kind = int(primitive.type)
        try:
            if kind == BOX and len(dims) == 3:
                shapes.append(Shape.box(*dims, pose=pose))
            elif kind == SPHERE and len(dims) >= 1:
                shapes.append(Shape.sphere(dims[0], pose=pose))
            elif kind == CYLINDER and len(dims) >= 2:
                shapes.append(Shape.cylinder(dims[0], dims[1], pose=pose))
            else:
                raise SceneMessageError(
                    f"{where}: primitive {i} of type {kind} with {len(dims)} dimensions is not"
                    " supported; valid: BOX=1 [x, y, z], SPHERE=2 [r], CYLINDER=3 [h, r]")
        except SceneMessageError:
            raise
        except PlanningError as exc:
            raise SceneMessageError(f"{where}: primitive {i}: {exc}") from exc
    mesh_poses = list(msg.mesh_poses)
    for i, mesh in enumerate(msg.meshes):
        path = _write_obj(mesh, mesh_dir, where, i)
        shapes.append(Shape.mesh(path, pose=_shape_pose(mesh_poses, i)))
    if len(msg.planes):
        raise SceneMessageError(f"{where}: planes are not supported; use a thin box")
    return tuple(shapes)


def _write_obj(mesh: Any, mesh_dir: Path, where: str, index: int) -> Path:
    vertices = [(float(v.x), float(v.y), float(v.z)) for v in mesh.vertices]
    triangles = [tuple(int(k) for k in t.vertex_indices) for t in mesh.triangles]
    try:
        return write_mesh_file(vertices, triangles, mesh_dir, f"{where}: mesh {index}")
    except PlanningSceneError as exc:
        raise SceneMessageError(str(exc)) from exc


def acm_from_msg(msg: Any) -> AllowedCollisionMatrix:
    """Return the ACM of a moveit_msgs AllowedCollisionMatrix (square `entry_values`)."""
    names = [str(n) for n in msg.entry_names]
    rows = [list(e.enabled) for e in msg.entry_values]
    if len(rows) != len(names) or any(len(r) != len(names) for r in rows):
        raise SceneMessageError(
            f"allowed_collision_matrix: {len(names)} entry_names need as many entry_values of"
            f" {len(names)} values each")
    defaults = [str(n) for n in msg.default_entry_names]
    if len(defaults) != len(msg.default_entry_values):
        raise SceneMessageError("allowed_collision_matrix: default_entry_names and"
                                " default_entry_values differ in length")
    acm = AllowedCollisionMatrix()
    for i, first in enumerate(names):
        for j in range(i + 1, len(names)):
            acm.set_entry(first, names[j], bool(rows[i][j]))
    for name, value in zip(defaults, msg.default_entry_values, strict=True):
        acm.set_default(name, bool(value))
    return acm


# -- plain data → messages ------------------------------------------------------------------------

def pose_msg(store: Any, pose: Pose) -> Any:
    """Return a Pose as a geometry_msgs/msg/Pose (quaternion x y z w on the wire)."""
    w, x, y, z = pose.quaternion
    px, py, pz = pose.position
    return store.new(
        "geometry_msgs/msg/Pose",
        position=store.new("geometry_msgs/msg/Point", x=float(px), y=float(py), z=float(pz)),
        orientation=store.new("geometry_msgs/msg/Quaternion", x=float(x), y=float(y),
                              z=float(z), w=float(w)))


def object_msg(store: Any, obj: CollisionObject, frame: str, geometry: bool = True) -> Any:
    """Return `obj` as a moveit_msgs/msg/CollisionObject ADD in `frame` (without geometry: id)."""
    msg = store.new("moveit_msgs/msg/CollisionObject", id=obj.id, operation=ADD,
                    header=store.new("std_msgs/msg/Header", frame_id=frame))
    if not geometry:
        return msg
    msg.pose = pose_msg(store, obj.pose)
    primitives, poses = [], []
    kinds = {"box": BOX, "sphere": SPHERE, "cylinder": CYLINDER}
    for shape in obj.shapes:
        if shape.kind in kinds:
            primitives.append(store.new("shape_msgs/msg/SolidPrimitive", type=kinds[shape.kind],
                                        dimensions=[float(d) for d in shape.dimensions]))
            poses.append(pose_msg(store, shape.pose))
    msg.primitives = primitives
    msg.primitive_poses = poses
    # Meshes go out by reference only: the geometry lives in files of this process.
    return msg


def acm_msg(store: Any, acm: AllowedCollisionMatrix) -> Any:
    """Return the ACM as a moveit_msgs/msg/AllowedCollisionMatrix (true = collision allowed)."""
    names = acm.names()
    entries = acm.entries()
    rows = [store.new("moveit_msgs/msg/AllowedCollisionEntry", enabled=[
        a != b and entries.get(frozenset((a, b)), False) for b in names]) for a in names]
    defaults = acm.defaults()
    return store.new("moveit_msgs/msg/AllowedCollisionMatrix", entry_names=names,
                     entry_values=rows, default_entry_names=list(defaults),
                     default_entry_values=[bool(v) for v in defaults.values()])


@dataclass(frozen=True)
class SceneHooks:
    """What the interface needs from its node: the robot state, read and written."""

    state: Callable[[], dict[str, float]]
    set_state: Callable[[Mapping[str, float]], None]


class SceneInterface:
    """Applies scene messages to `scene` (under `lock`) and describes the scene as messages.

    `version` grows with every applied change of the world, attached objects or ACM, so an
    execution monitor knows when to re-check the path that is left.
    """

    def __init__(self, scene: PlanningScene, lock: threading.Lock, store: Any, log: Any,
                 hooks: SceneHooks, robot_model_name: str) -> None:
        self.scene = scene
        self.lock = lock
        self.store = store
        self.log = log
        self.hooks = hooks
        self.robot_model_name = robot_model_name
        self.name = DEFAULT_SCENE_NAME
        self.version = 0
        self._full_needed = True
        self._colors: dict[str, Any] = {}
        self._types: dict[str, Any] = {}
        self._mesh_dir = tempfile.TemporaryDirectory(prefix="move_group_meshes_")
        self._published_version = -1
        self._published_state: dict[str, float] | None = None

    @property
    def mesh_dir(self) -> Path:
        """Return the folder for the mesh files of this scene (removed by `close`)."""
        return Path(self._mesh_dir.name)

    def close(self) -> None:
        """Remove the mesh files this interface wrote."""
        self._mesh_dir.cleanup()

    # -- applying -----------------------------------------------------------------------------

    def world_models_changed(self) -> None:
        """Count a change of the world's own models (the caller holds the lock and set them)."""
        self._changed(full=True)

    def _changed(self, full: bool = False) -> None:
        self.version += 1
        self._full_needed = self._full_needed or full

    def _frame_pose(self, frame: str, default: str = MODEL_FRAME) -> Pose:
        frame = frame or default
        if frame in (MODEL_FRAME, self.scene.frame):
            return Pose()
        try:
            return self.scene.pose_of(frame)
        except PlanningError as exc:
            raise SceneMessageError(f"Unknown frame {frame!r}: {exc}") from exc

    def apply_collision_object(self, msg: Any) -> bool:
        """Apply one world CollisionObject operation; return success (failures are logged)."""
        with self.lock:
            return self._logged(self._collision_object, msg)

    def _logged(self, operation: Callable[[Any], None], msg: Any) -> bool:
        try:
            operation(msg)
        except (PlanningError, ConversionError) as exc:
            self.log.warning(str(exc))
            return False
        return True

    def _collision_object(self, msg: Any) -> None:
        op, object_id = int(msg.operation), str(msg.id)
        if op not in OPERATIONS:
            raise SceneMessageError(f"collision object {object_id!r}: operation {op} unknown;"
                                    " valid: ADD=0, REMOVE=1, APPEND=2, MOVE=3")
        if op == REMOVE:
            if not object_id:
                self.scene.clear_objects()
                self._colors.clear()
                self._types.clear()
            else:
                self.scene.remove_object(object_id)
                self._colors.pop(object_id, None)
                self._types.pop(object_id, None)
            self._changed()
            return
        frame = self._frame_pose(str(msg.header.frame_id))
        pose = frame.compose(pose_from_msg(msg.pose))
        if op == MOVE:
            if len(msg.primitives) or len(msg.meshes):
                self.log.warning(f"MOVE of {object_id!r}: geometry ignored")
            self.scene.move_object(object_id, pose)
        else:
            shapes = shapes_from_msg(msg, Path(self._mesh_dir.name))
            existing = self.scene.objects().get(object_id)
            if op == APPEND and existing is not None:
                # The new shapes are given at `pose`; express them in the object's own frame.
                to_object = existing.pose.inverse().compose(pose)
                moved = tuple(_posed(s, to_object.compose(s.pose)) for s in shapes)
                obj = CollisionObject(object_id, existing.shapes + moved, existing.pose)
            else:
                obj = CollisionObject(object_id, shapes, pose)
            self.scene.add_object(obj)
            self._types[object_id] = msg.type
        self._changed()

    def apply_attached_object(self, msg: Any) -> bool:
        """Apply one AttachedCollisionObject (attach with ADD/APPEND, detach with REMOVE)."""
        with self.lock:
            return self._logged(self._attached_object, msg)

    def _attached_object(self, msg: Any) -> None:
        obj, link = msg.object, str(msg.link_name)
        op, object_id = int(obj.operation), str(obj.id)
        attached = self.scene.attached_objects()
        if op == REMOVE:
            if object_id:
                if object_id not in attached:
                    raise SceneMessageError(f"detach: no attached object {object_id!r}; attached:"
                                            f" {', '.join(attached) or 'none'}")
                if link and attached[object_id].link != link:
                    raise SceneMessageError(f"detach {object_id!r}: it is on link"
                                            f" {attached[object_id].link!r}, not {link!r}")
                ids = [object_id]
            else:
                ids = [i for i, a in attached.items() if not link or a.link == link]
            for i in ids:
                self.scene.detach_object(i)
            self._changed()
            return
        if op not in (ADD, APPEND):
            raise SceneMessageError(f"attached object {object_id!r}: operation "
                                    f"{OPERATIONS.get(op, op)} unsupported; valid: ADD, APPEND,"
                                    " REMOVE")
        touch = [str(t) for t in msg.touch_links]
        has_shapes = bool(len(obj.primitives) or len(obj.meshes))
        if not has_shapes and object_id in self.scene.objects():
            self.scene.attach_object(object_id, link, touch)
        else:
            if not has_shapes:
                raise SceneMessageError(f"attach {object_id!r}: no such world object and the"
                                        " message has no shapes")
            shapes = shapes_from_msg(obj, Path(self._mesh_dir.name))
            in_scene = self._frame_pose(str(obj.header.frame_id), link).compose(
                pose_from_msg(obj.pose))
            in_link = self._frame_pose(link).inverse().compose(in_scene)
            self.scene.attach_object(object_id, link, touch, shapes, in_link)
        self._changed()

    def apply_world(self, msg: Any) -> bool:
        """Replace every world object by those of a PlanningSceneWorld."""
        with self.lock:
            return self._logged(self._world, msg)

    def _world(self, msg: Any) -> None:
        self.scene.clear_objects()
        self._colors.clear()
        self._types.clear()
        self._changed(full=True)
        for obj in msg.collision_objects:
            self._collision_object(obj)

    def apply_scene(self, msg: Any) -> bool:
        """Apply a PlanningScene: a diff, or (is_diff false) a whole new scene."""
        with self.lock:
            return self._logged(self._scene_msg, msg)

    def _scene_msg(self, msg: Any) -> None:
        acm_named = bool(len(msg.allowed_collision_matrix.entry_names))
        acm = acm_from_msg(msg.allowed_collision_matrix) if acm_named else None
        if not msg.is_diff:
            self.name = str(msg.name) or DEFAULT_SCENE_NAME
            for object_id in list(self.scene.attached_objects()):
                self.scene.detach_object(object_id)
            self._world(msg.world)
        elif str(msg.name):
            self.name = str(msg.name)
            self._changed(full=True)
        if acm is not None:
            self.scene.set_allowed_collision_matrix(acm)
            self._changed(full=True)
        self._robot_state(msg.robot_state)
        for color in msg.object_colors:
            self._colors[str(color.id)] = color
        if msg.is_diff:
            for obj in msg.world.collision_objects:
                self._collision_object(obj)

    def _robot_state(self, msg: Any) -> None:
        names = [str(n) for n in msg.joint_state.name]
        positions = list(msg.joint_state.position)
        if len(names) != len(positions):
            raise SceneMessageError(f"robot_state: {len(names)} joint names but"
                                    f" {len(positions)} positions")
        known = self.scene.positions()
        # Joints this arm does not have are ignored, as MoveIt does.
        state = {n: float(p) for n, p in zip(names, positions, strict=True) if n in known}
        if state:
            self.hooks.set_state(state)
        for attached in msg.attached_collision_objects:
            self._attached_object(attached)

    # -- describing ---------------------------------------------------------------------------

    def scene_msg(self, components: int = 0) -> Any:
        """Return the scene as a full moveit_msgs/msg/PlanningScene with `components` (0: all)."""
        bits = components or 0xFFFFFFFF
        store = self.store
        msg = store.new("moveit_msgs/msg/PlanningScene", is_diff=False)
        with self.lock:
            if bits & SCENE_SETTINGS:
                msg.name = self.name
                msg.robot_model_name = self.robot_model_name
            if bits & (ROBOT_STATE | ROBOT_STATE_ATTACHED_OBJECTS):
                msg.robot_state = self._state_msg(bool(bits & ROBOT_STATE_ATTACHED_OBJECTS))
            if bits & (WORLD_OBJECT_NAMES | WORLD_OBJECT_GEOMETRY):
                geometry = bool(bits & WORLD_OBJECT_GEOMETRY)
                # The running world's own models come too (ids `<model>::<link>`), so that a
                # viewer draws what planning avoids; clients cannot remove them.
                msg.world.collision_objects = [
                    self._with_type(object_msg(store, o, MODEL_FRAME, geometry))
                    for o in (*self.scene.objects().values(),
                              *self.scene.world_models().values())]
            if bits & ALLOWED_COLLISION_MATRIX:
                msg.allowed_collision_matrix = acm_msg(store, self.scene.allowed_collision_matrix())
            if bits & LINK_PADDING_AND_SCALING:
                links = sorted(set(self.scene.arm.links) - {self.scene.frame})
                msg.link_padding = [store.new("moveit_msgs/msg/LinkPadding", link_name=n,
                                              padding=0.0) for n in links]
                msg.link_scale = [store.new("moveit_msgs/msg/LinkScale", link_name=n, scale=1.0)
                                  for n in links]
            if bits & OBJECT_COLORS:
                msg.object_colors = list(self._colors.values())
        return msg

    def _with_type(self, msg: Any) -> Any:
        kind = self._types.get(str(msg.id))
        if kind is not None:
            msg.type = kind
        return msg

    def _state_msg(self, attached: bool) -> Any:
        from ar4sim.nodes.moveit_ros_move_group.conversions import robot_state_msg

        msg = robot_state_msg(self.store, self.hooks.state())
        if attached:
            out = []
            for object_id, body in self.scene.attached_objects().items():
                obj = object_msg(self.store, body.object, body.link)
                obj.id = object_id
                out.append(self.store.new(
                    "moveit_msgs/msg/AttachedCollisionObject", link_name=body.link, object=obj,
                    touch_links=sorted(body.touch_links)))
            msg.attached_collision_objects = out
        return msg

    def monitored_update(self) -> Any | None:
        """Return the next `monitored_planning_scene` message, or None when nothing changed.

        The first answer and every answer after a world, attached-object or ACM change is a full
        scene; own-arm motion alone gives a diff with the robot state (attached objects left out).
        """
        if self._full_needed or self.version != self._published_version:
            self._full_needed = False
            self._published_version = self.version
            self._published_state = self.hooks.state()
            return self.scene_msg()
        state = self.hooks.state()
        if state == self._published_state:
            return None
        self._published_state = state
        robot_state = self._state_msg(attached=False)
        robot_state.is_diff = True
        return self.store.new("moveit_msgs/msg/PlanningScene", is_diff=True,
                              robot_state=robot_state)

    # -- on the graph -------------------------------------------------------------------------

    def offer(self, node: Any, callback_group: Any, publish_hz: float) -> None:
        """Create move_group's scene topics and services on `node` (relative names)."""
        services_qos = 10  # reliable, volatile, keep-last 10
        node.create_subscription("moveit_msgs/msg/CollisionObject", "collision_object",
                                 self.apply_collision_object, services_qos,
                                 callback_group=callback_group)
        node.create_subscription("moveit_msgs/msg/AttachedCollisionObject",
                                 "attached_collision_object", self.apply_attached_object,
                                 services_qos, callback_group=callback_group)
        node.create_subscription("moveit_msgs/msg/PlanningScene", "planning_scene",
                                 self.apply_scene, services_qos, callback_group=callback_group)
        node.create_subscription("moveit_msgs/msg/PlanningSceneWorld", "planning_scene_world",
                                 self.apply_world, services_qos, callback_group=callback_group)
        node.create_service("moveit_msgs/srv/GetPlanningScene", "get_planning_scene",
                            self._srv_get, callback_group=callback_group)
        node.create_service("moveit_msgs/srv/ApplyPlanningScene", "apply_planning_scene",
                            self._srv_apply, callback_group=callback_group)
        publisher = node.create_publisher("moveit_msgs/msg/PlanningScene",
                                          "monitored_planning_scene", 100)

        def publish() -> None:
            update = self.monitored_update()
            if update is not None:
                publisher.publish(update)

        node.create_timer(1.0 / publish_hz, publish, callback_group=callback_group)

    def _srv_get(self, request: Any, response: Any) -> Any:
        response.scene = self.scene_msg(int(request.components.components))
        return response

    def _srv_apply(self, request: Any, response: Any) -> Any:
        response.success = self.apply_scene(request.scene)
        return response


def _posed(shape: Shape, pose: Pose) -> Shape:
    from dataclasses import replace

    return replace(shape, pose=pose)
