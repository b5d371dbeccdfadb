"""The other arms of the running world, as this arm's move_group sees them.

The world's scene service (`/world/<name>/scene`) gives the compiled model and the joint state
of every spawned robot: that is the shared world state, read without topic lag. An arm spawned
as model `<m>` has MuJoCo names `<m>/base_link`, `<m>/joint_1`, …; this arm is the model
`<namespace>_arm` (the dual-arm launch's `-name`). Placements are returned in this arm's own
`world` frame (its base_link), which is MoveIt's model frame.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ar4sim.description.mjspec import COLLISION_GROUP
from ar4sim.planning.objects import CollisionObject, Shape, write_mesh_file
from ar4sim.sim.pose import Pose

if TYPE_CHECKING:
    from ar4sim.description.urdf import UrdfModel
    from ar4sim.graph import Node
    from ar4sim.planning.scene import PlanningScene

BASE_LINK = "base_link"


@dataclass(frozen=True)
class OtherArm:
    """One other arm: its id (the world's model name), placement in this arm's frame, joints."""

    robot_id: str
    placement: Pose
    positions: dict[str, float]


def own_model_name(namespace: str) -> str:
    """Return the world model of the arm in `namespace` (`/left` → `left_arm`)."""
    return f"{namespace.strip('/').replace('/', '_')}_arm"


def _body_pose(model: Any, data: Any, body: int) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = np.asarray(data.xmat[body]).reshape(3, 3)
    t[:3, 3] = data.xpos[body]
    return t


def _pose_of_matrix(t: np.ndarray) -> Pose:
    import mujoco

    quaternion = np.zeros(4)
    mujoco.mju_mat2Quat(quaternion, np.ascontiguousarray(t[:3, :3]).ravel())
    return Pose.from_arrays(t[:3, 3], quaternion)


@dataclass(frozen=True)
class _Arm:
    robot_id: str
    base_body: int
    qpos_of: tuple[tuple[str, int], ...]


@dataclass(frozen=True)
class _ModelLink:
    object_id: str
    body: int
    shapes: tuple[Shape, ...]


class WorldIndex:
    """Where one compiled world model keeps what planning reads: arm bases, joints, obstacles.

    Built once per model (the world recompiles it when a model is spawned or removed), so each
    poll reads positions by address instead of looking names up. An arm is a model with a
    `<model>/base_link` body; the world's own models (from SDF, bodies `<model>::<link>`) become
    collision objects of their collision geoms (group 3), planes and height fields left out.
    """

    def __init__(self, model: Any, own_model: str, joint_names: Sequence[str],
                 mesh_dir: Path | None) -> None:
        import mujoco

        self.model = model
        suffix = f"/{BASE_LINK}"
        bases: dict[str, int] = {}
        for body in range(model.nbody):
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body) or ""
            if name.endswith(suffix):
                bases[name[: -len(suffix)]] = body
        if own_model not in bases and len(bases) == 1:
            # One arm alone in the world is this one, whatever its model is called (the
            # one-arm gazebo.launch.py names it after ar_model).
            own_model = next(iter(bases))
        self.own_base = bases.get(own_model)
        arms = []
        for robot_id in sorted(bases):
            if robot_id == own_model:
                continue
            addresses = []
            for joint in joint_names:
                jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{robot_id}/{joint}")
                if jid >= 0:
                    addresses.append((joint, int(model.jnt_qposadr[jid])))
            arms.append(_Arm(robot_id.replace("/", "_"), bases[robot_id], tuple(addresses)))
        self.arms = tuple(arms)
        self.links = tuple(_model_links(model, mesh_dir))

    def other_arms(self, data: Any) -> list[OtherArm]:
        """Return every other arm, placed in the own arm's base frame (empty without it)."""
        if self.own_base is None:
            return []
        t_own_inv = np.linalg.inv(_body_pose(self.model, data, self.own_base))
        return [
            OtherArm(arm.robot_id,
                     _pose_of_matrix(t_own_inv @ _body_pose(self.model, data, arm.base_body)),
                     {joint: float(data.qpos[address]) for joint, address in arm.qpos_of})
            for arm in self.arms
        ]

    def world_models(self, data: Any) -> list[CollisionObject]:
        """Return the world's own models as collision objects in the own arm's base frame."""
        if self.own_base is None:
            return []
        t_own_inv = np.linalg.inv(_body_pose(self.model, data, self.own_base))
        return [
            CollisionObject(link.object_id, link.shapes,
                            _pose_of_matrix(t_own_inv @ _body_pose(self.model, data, link.body)))
            for link in self.links
        ]


def _model_links(model: Any, mesh_dir: Path | None) -> list[_ModelLink]:
    import mujoco

    by_body: dict[int, list[Shape]] = {}
    for geom in range(model.ngeom):
        body = int(model.geom_bodyid[geom])
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body) or ""
        if "::" not in name or int(model.geom_group[geom]) != COLLISION_GROUP:
            continue
        shape = _shape_of(model, geom, mesh_dir)
        if shape is not None:
            by_body.setdefault(body, []).append(shape)
    return [
        _ModelLink(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body), body, tuple(shapes))
        for body, shapes in sorted(by_body.items())
    ]


def _shape_of(model: Any, geom: int, mesh_dir: Path | None) -> Shape | None:
    """Return geom `geom` as a planning shape in its body's frame, None for what has none.

    Capsules and ellipsoids have no shape_msgs primitive: they become the cylinder and the
    sphere that enclose them, so that planning keeps clear of them rather than close to them.
    """
    import mujoco

    kind = int(model.geom_type[geom])
    size = [float(v) for v in model.geom_size[geom]]
    pose = Pose.from_arrays(model.geom_pos[geom], model.geom_quat[geom])
    t = mujoco.mjtGeom
    if kind == t.mjGEOM_BOX:
        return Shape.box(2 * size[0], 2 * size[1], 2 * size[2], pose)
    if kind == t.mjGEOM_SPHERE:
        return Shape.sphere(size[0], pose)
    if kind == t.mjGEOM_CYLINDER:
        return Shape.cylinder(2 * size[1], size[0], pose)
    if kind == t.mjGEOM_CAPSULE:
        return Shape.cylinder(2 * (size[1] + size[0]), size[0], pose)
    if kind == t.mjGEOM_ELLIPSOID:
        return Shape.sphere(max(size), pose)
    if kind == t.mjGEOM_MESH and mesh_dir is not None:
        mesh = int(model.geom_dataid[geom])
        v0, nv = int(model.mesh_vertadr[mesh]), int(model.mesh_vertnum[mesh])
        f0, nf = int(model.mesh_faceadr[mesh]), int(model.mesh_facenum[mesh])
        path = write_mesh_file(model.mesh_vert[v0:v0 + nv].tolist(),
                               model.mesh_face[f0:f0 + nf].tolist(), mesh_dir,
                               f"world geom {geom}")
        return Shape.mesh(path, pose=pose)
    return None  # planes and height fields: the arm stands on the ground plane


def other_arms(model: Any, data: Any, own_model: str, joint_names: Sequence[str]) -> list[OtherArm]:
    """Return every arm of the world except `own_model`, placed in `own_model`'s base frame.

    `data` must hold current kinematics (mj_kinematics after setting qpos). An arm is a model
    with a `<model>/base_link` body; `joint_names` are the joints read for each. Without
    `own_model` in the world the others cannot be placed: the answer is empty.
    """
    return WorldIndex(model, own_model, joint_names, None).other_arms(data)


@dataclass(frozen=True)
class WorldView:
    """What one poll of the world found: the other arms, and the world's own models."""

    arms: tuple[OtherArm, ...]
    models: tuple[CollisionObject, ...]


class SceneWorld:
    """Keeps the other arms and the world's models of one PlanningScene as a WorldFeed sees them.

    move_group's scene and servo's collision scene both follow the world through one of these.
    The caller holds whatever lock guards its scene around `take`.
    """

    def __init__(self, scene: PlanningScene, urdf: UrdfModel, log: Any) -> None:
        self.scene = scene
        self.urdf = urdf
        self.log = log
        self._placements: dict[str, Pose] = {}

    def take(self, view: WorldView) -> bool:
        """Put `view` into the scene; return whether the world's models changed."""
        from ar4sim.planning.errors import PlanningError

        try:
            for arm in view.arms:
                if self._placements.get(arm.robot_id) != arm.placement:
                    self.scene.add_robot(arm.robot_id, self.urdf, arm.placement, arm.positions)
                    self._placements[arm.robot_id] = arm.placement
                    self.log.info(f"arm '{arm.robot_id}' in the scene at "
                                  f"{tuple(round(v, 3) for v in arm.placement.position)}")
                else:
                    self.scene.set_robot_positions(arm.robot_id, arm.positions)
        except PlanningError as exc:
            self.log.warning(f"other arm not taken into the scene: {exc}")
        try:
            if view.models != tuple(self.scene.world_models().values()):
                self.scene.set_world_models(view.models)
                return True
        except PlanningError as exc:
            self.log.warning(f"the world's models not taken into the scene: {exc}")
        return False


class WorldFeed:
    """Polls the world's scene service and hands each changed view of it to `on_update`.

    `on_update` returns False when it could not take the view now (its scene was busy): the
    next poll offers it again even if nothing moved. The latest arms are also kept in `latest`
    and the latest models in `latest_models` (each replaced whole, never mutated), so an
    execution monitor reads them without a lock. Polling runs in its own thread until `stop()`.
    """

    def __init__(
        self,
        node: Node,
        own_model: str,
        joint_names: Sequence[str],
        on_update: Callable[[WorldView], bool | None],
        *,
        period_s: float = 0.01,
        mesh_dir: Path | None = None,
    ) -> None:
        self.node = node
        self.own_model = own_model
        self.joint_names = tuple(joint_names)
        self.on_update = on_update
        self.period_s = period_s
        self.mesh_dir = mesh_dir
        self.latest: tuple[OtherArm, ...] = ()
        self.latest_models: tuple[CollisionObject, ...] = ()
        self.updates = 0
        self._world: Any = None
        self._index: WorldIndex | None = None
        self._delivered: WorldView | None = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="move_group world feed",
                                        daemon=True)

    @property
    def found_own_arm(self) -> bool:
        """Return whether the last world polled holds this arm (so others can be placed)."""
        return self._index is not None and self._index.own_base is not None

    def start(self) -> None:
        """Start polling."""
        self._thread.start()

    def stop(self) -> None:
        """Stop polling and wait for the thread."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(2.0)

    def _connect(self) -> bool:
        from ar4sim.viewer.errors import ViewerError
        from ar4sim.viewer.remote_world import RemoteWorld, world_names

        names = world_names(self.node.context)
        if len(names) != 1:
            return False
        try:
            self._world = RemoteWorld(self.node, names[0])
        except ViewerError:
            return False
        return True

    def poll_once(self) -> bool:
        """Fetch the world once and hand on what changed; return whether it answered."""
        from ar4sim.planning.errors import PlanningError
        from ar4sim.viewer.errors import ViewerError

        if self._world is None and not self._connect():
            return False
        try:
            self._world.refresh(timeout_s=1.0)
        except ViewerError as exc:
            self.node.get_logger().debug(f"world scene not available: {exc}")
            return False
        if self._index is None or self._index.model is not self._world.model:
            try:
                self._index = WorldIndex(self._world.model, self.own_model, self.joint_names,
                                         self.mesh_dir)
            except PlanningError as exc:
                self.node.get_logger().warning(f"the world's models are not planned around: "
                                               f"{exc}")
                self._index = WorldIndex(self._world.model, self.own_model, self.joint_names,
                                         None)
        view = WorldView(tuple(self._index.other_arms(self._world.data)),
                         tuple(self._index.world_models(self._world.data)))
        self.latest, self.latest_models = view.arms, view.models
        self.updates += 1
        # An arm at rest is the usual case: the scene is left alone until something moves.
        if view != self._delivered and self.on_update(view) is not False:
            self._delivered = view
        return True

    def _run(self) -> None:
        while not self._stop.is_set():
            answered = self.poll_once()
            # A world not (yet) there is looked for again at a calmer pace.
            self._stop.wait(self.period_s if answered else 0.5)
