"""Collision checking of a planning scene on MuJoCo's collision pipeline.

`build_collision_model` compiles a `SceneLayout` (the planning arm, other robots, world and
attached objects, the allowed collision matrix) into a planning copy of the world: a MuJoCo
model of its own, never the simulation's. A `StateValidityChecker` owns one MjData over such a
model and answers "is this group configuration collision-free?" with one mj_kinematics and one
mj_collision; each planning thread takes its own checker, the compiled model is shared and never
written.

Which pairs are checked is decided once, at compile time, so the check itself filters nothing:
planning-arm and attached geoms collide with everything (contype and conaffinity bit 1);
obstacles (other robots, world objects) only with those (contype bit 2, conaffinity bit 1), so
obstacle pairs never reach the narrow phase; every allowed pair becomes a MuJoCo body exclude.
MuJoCo's own parent-child filter is switched off so that the matrix alone decides.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ar4sim.description.mjspec import COLLISION_GROUP, attach_robot, robot_spec
from ar4sim.description.urdf import UrdfModel
from ar4sim.planning.objects import (
    BOX,
    CYLINDER,
    SPHERE,
    AttachedObject,
    CollisionObject,
    PlanningSceneError,
    Shape,
)
from ar4sim.sim.pose import Pose

if TYPE_CHECKING:
    import mujoco

Vector = NDArray[np.float64]

# Collision bits: "robot" geoms (the planning arm and what it carries) and obstacles.
_ROBOT_BIT = 1
_OBSTACLE_BIT = 2
# Object and attached bodies get a prefix so that an object id can never clash with a link.
_OBJECT_BODY = "object:"
_ATTACHED_BODY = "attached:"


@dataclass(frozen=True)
class Contact:
    """Two scene names in contact (a link, `robot/link` or an object id), in name order.

    `depth_m` is the penetration depth (m, ≥ 0) and `position` a point of the contact in the
    scene's frame (m).
    """

    first: str
    second: str
    depth_m: float
    position: tuple[float, float, float]


@dataclass(frozen=True)
class Validity:
    """Whether a state is valid; if not, the contacts that make it so, or why it was not checked."""

    valid: bool
    contacts: tuple[Contact, ...] = ()
    reason: str = ""

    def pairs(self) -> set[frozenset[str]]:
        """Return the colliding pairs as unordered pairs of names."""
        return {frozenset((c.first, c.second)) for c in self.contacts}


VALID = Validity(True)


@dataclass(frozen=True)
class PathValidity:
    """Whether every interpolated state of a path is valid.

    On failure, `segment` is the index of the waypoint whose segment (towards the next one) holds
    the first invalid state, `state` that state and `validity` its contacts.
    """

    valid: bool
    segment: int = -1
    state: tuple[float, ...] = ()
    validity: Validity = VALID
    states_checked: int = 0


class AllowedCollisionMatrix:
    """Pairs of names allowed to touch, and per-name defaults, as MoveIt's ACM holds them.

    An explicit entry for a pair wins; without one, a pair is allowed if the default of either
    name allows it. Names are planning-arm links, `robot/link` of other robots, or object ids.
    """

    def __init__(self) -> None:
        self._entries: dict[frozenset[str], bool] = {}
        self._defaults: dict[str, bool] = {}

    def set_entry(self, first: str, second: str, allowed: bool = True) -> None:
        """Allow (or forbid) `first` and `second` to touch."""
        if first == second:
            raise PlanningSceneError(f"an ACM entry needs two different names, got {first!r} twice")
        self._entries[frozenset((first, second))] = allowed

    def set_default(self, name: str, allowed: bool) -> None:
        """Allow (or forbid) `name` to touch anything that has no entry with it."""
        self._defaults[name] = allowed

    def remove(self, name: str) -> None:
        """Drop every entry and the default that mention `name`."""
        self._entries = {pair: v for pair, v in self._entries.items() if name not in pair}
        self._defaults.pop(name, None)

    def is_allowed(self, first: str, second: str) -> bool:
        """Return True if `first` and `second` may touch."""
        entry = self._entries.get(frozenset((first, second)))
        if entry is not None:
            return entry
        return self._defaults.get(first, False) or self._defaults.get(second, False)

    def names(self) -> list[str]:
        """Return every name with an entry or a default, sorted (the message's entry_names)."""
        names = {n for pair in self._entries for n in pair} | set(self._defaults)
        return sorted(names)

    def entries(self) -> dict[frozenset[str], bool]:
        """Return a copy of the explicit entries."""
        return dict(self._entries)

    def defaults(self) -> dict[str, bool]:
        """Return a copy of the per-name defaults."""
        return dict(self._defaults)

    def copy(self) -> AllowedCollisionMatrix:
        """Return an independent copy."""
        other = AllowedCollisionMatrix()
        other._entries = dict(self._entries)
        other._defaults = dict(self._defaults)
        return other


@dataclass(frozen=True)
class OtherRobot:
    """A robot that is only an obstacle: its model and its root's pose in the scene's frame."""

    robot_id: str
    model: UrdfModel
    pose: Pose


@dataclass(frozen=True)
class SceneLayout:
    """Everything a collision model is compiled from; the planning arm's root is the frame."""

    arm: UrdfModel
    group_joints: tuple[str, ...]
    acm: AllowedCollisionMatrix
    others: tuple[OtherRobot, ...] = ()
    objects: tuple[CollisionObject, ...] = ()
    attached: tuple[AttachedObject, ...] = ()


@dataclass(frozen=True)
class CollisionModel:
    """A compiled planning copy of the world and the maps from scene names to MuJoCo indices."""

    model: mujoco.MjModel = field(repr=False)
    group_joints: tuple[str, ...]
    joint_qpos: dict[str, int]
    """qpos address of every moving joint: planning-arm joint names, `robot/joint` for others."""
    body_of: dict[str, int]
    """Body id of every scene name: links, `robot/link`, object ids (world and attached)."""
    mocap_of: dict[str, int]
    """Mocap index of every world object."""
    owner_of_geom: tuple[str, ...] = field(repr=False)
    mimics: tuple[tuple[int, int, float, float], ...] = ()
    """(qpos of the mimic joint, qpos of its source, multiplier, offset)."""

    def group_addresses(self) -> NDArray[np.intp]:
        """Return the qpos addresses of the group's joints, in group order."""
        return np.array([self.joint_qpos[j] for j in self.group_joints], dtype=np.intp)


def build_collision_model(layout: SceneLayout) -> CollisionModel:
    """Compile `layout` into a CollisionModel; raise PlanningSceneError if MuJoCo refuses it."""
    import mujoco

    spec = robot_spec(layout.arm)
    spec.modelname = "planning_scene"
    spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_FILTERPARENT)
    arm_links = {b.name for b in spec.bodies if b.name and b.name != "world"}
    owner_of_body: dict[str, str] = {name: name for name in arm_links}
    robot_names: set[str] = set()
    for body, geom in _collision_geoms(spec):
        _set_bits(geom, _ROBOT_BIT, _ROBOT_BIT)
        robot_names.add(body)
    obstacle_names: set[str] = set()
    for other in layout.others:
        prefix = f"{other.robot_id}/"
        placed = attach_robot(spec, other.model, prefix, other.pose)
        owner_of_body.update({body: body for body in placed.bodies.values()})
    for body, geom in _collision_geoms(spec):
        if body not in arm_links:
            _set_bits(geom, _OBSTACLE_BIT, _ROBOT_BIT)
            obstacle_names.add(body)
    for obj in layout.objects:
        body = spec.worldbody.add_body(name=_OBJECT_BODY + obj.id, mocap=True)
        _place(body, obj.pose)
        _add_shapes(spec, body, obj, _OBSTACLE_BIT)
        owner_of_body[body.name] = obj.id
        obstacle_names.add(obj.id)
    touch: dict[str, set[str]] = {}
    for att in layout.attached:
        parent = spec.body(att.link)
        if parent is None or att.link not in arm_links:
            raise PlanningSceneError(
                f"attached object {att.object.id!r}: link {att.link!r} is not a planning-arm"
                f" link; valid: {', '.join(sorted(arm_links))}"
            )
        body = parent.add_body(name=_ATTACHED_BODY + att.object.id)
        _place(body, att.object.pose)
        _add_shapes(spec, body, att.object, _ROBOT_BIT)
        owner_of_body[body.name] = att.object.id
        robot_names.add(att.object.id)
        touch[att.object.id] = {att.link, *att.touch_links}
    body_of_name = {owner: body for body, owner in owner_of_body.items()}
    _add_excludes(spec, layout.acm, robot_names, obstacle_names, touch, body_of_name)
    try:
        model = spec.compile()
    except ValueError as exc:
        raise PlanningSceneError(f"the planning scene does not compile: {exc}") from exc
    return _index(model, layout, owner_of_body)


def _collision_geoms(spec: mujoco.MjSpec) -> list[tuple[str, mujoco.MjsGeom]]:
    """Return (body name, geom) of every collision geom a robot description made."""
    return [
        (body.name, geom)
        for body in spec.bodies
        for geom in body.geoms
        if geom.group == COLLISION_GROUP
    ]


def _set_bits(geom: mujoco.MjsGeom, contype: int, conaffinity: int) -> None:
    geom.contype = contype
    geom.conaffinity = conaffinity


def _place(body: mujoco.MjsBody, pose: Pose) -> None:
    body.pos = list(pose.position)
    body.quat = list(pose.quaternion)


def _add_shapes(
    spec: mujoco.MjSpec, body: mujoco.MjsBody, obj: CollisionObject, contype: int
) -> None:
    import mujoco

    for index, shape in enumerate(obj.shapes):
        geom = body.add_geom()
        geom.name = f"{body.name}/{index}"
        _place_geom(geom, shape)
        geom.group = COLLISION_GROUP
        geom.rgba = [0.2, 0.6, 0.9, 0.5]
        _set_bits(geom, contype, _ROBOT_BIT)
        if shape.kind == BOX:
            geom.type = mujoco.mjtGeom.mjGEOM_BOX
            geom.size = [d / 2 for d in shape.dimensions]
        elif shape.kind == SPHERE:
            geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
            geom.size = [shape.dimensions[0], 0.0, 0.0]
        elif shape.kind == CYLINDER:
            height, radius = shape.dimensions
            geom.type = mujoco.mjtGeom.mjGEOM_CYLINDER
            geom.size = [radius, height / 2, 0.0]
        else:
            mesh = spec.add_mesh()
            mesh.name = geom.name
            mesh.file = shape.mesh_file
            mesh.scale = list(shape.scale)
            geom.type = mujoco.mjtGeom.mjGEOM_MESH
            geom.meshname = mesh.name


def _place_geom(geom: mujoco.MjsGeom, shape: Shape) -> None:
    geom.pos = list(shape.pose.position)
    geom.quat = list(shape.pose.quaternion)


def _add_excludes(
    spec: mujoco.MjSpec,
    acm: AllowedCollisionMatrix,
    robot_names: set[str],
    obstacle_names: set[str],
    touch: Mapping[str, set[str]],
    body_of_name: Mapping[str, str],
) -> None:
    """Turn every allowed pair that the bitmasks would check into a body exclude."""
    robot = sorted(robot_names)
    candidates = [(a, b) for i, a in enumerate(robot) for b in robot[i + 1:]]
    candidates += [(a, b) for a in robot for b in sorted(obstacle_names)]
    for first, second in candidates:
        touching = second in touch.get(first, ()) or first in touch.get(second, ())
        # Another robot's links (`<id>/link`) are never the client's to allow: an ACM (its
        # default entries included) cannot let this arm pass through the other one.
        other_robot = "/" in first or "/" in second
        if touching or (not other_robot and acm.is_allowed(first, second)):
            spec.add_exclude(bodyname1=body_of_name[first], bodyname2=body_of_name[second])


def _index(
    model: mujoco.MjModel, layout: SceneLayout, owner_of_body: Mapping[str, str]
) -> CollisionModel:
    import mujoco

    joint_qpos = {}
    for j in range(model.njnt):
        if int(model.jnt_type[j]) in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE):
            joint_qpos[model.joint(j).name] = int(model.jnt_qposadr[j])
    missing = [j for j in layout.group_joints if j not in joint_qpos]
    if missing:
        raise PlanningSceneError(
            f"group joints {', '.join(missing)} are not moving joints of the planning arm"
        )
    body_of = {}
    mocap_of = {}
    for b in range(model.nbody):
        owner = owner_of_body.get(model.body(b).name)
        if owner is None:
            continue
        body_of[owner] = b
        if model.body_mocapid[b] >= 0:
            mocap_of[owner] = int(model.body_mocapid[b])
    body_names = [model.body(b).name for b in range(model.nbody)]
    owner_of_geom = tuple(
        owner_of_body.get(body_names[model.geom_bodyid[g]], "") for g in range(model.ngeom)
    )
    mimics = []
    for joint in layout.arm.joints.values():
        if joint.mimic is not None and joint.name in joint_qpos:
            mimics.append(
                (
                    joint_qpos[joint.name],
                    joint_qpos[joint.mimic.joint],
                    joint.mimic.multiplier,
                    joint.mimic.offset,
                )
            )
    return CollisionModel(
        model=model,
        group_joints=layout.group_joints,
        joint_qpos=joint_qpos,
        body_of=body_of,
        mocap_of=mocap_of,
        owner_of_geom=owner_of_geom,
        mimics=tuple(mimics),
    )


class StateValidityChecker:
    """One MjData over a CollisionModel: the rest of the state, and checks of group states.

    Joints outside the group and object poses keep the values last set; `check` writes only the
    group's joints. Not thread-safe: give each planning thread its own checker.
    """

    def __init__(self, collision_model: CollisionModel) -> None:
        import mujoco

        self.collision_model = collision_model
        self._model = collision_model.model
        self._data = mujoco.MjData(self._model)
        self._group = collision_model.group_addresses()
        mimics = collision_model.mimics
        self._mimic_to = np.array([m[0] for m in mimics], dtype=np.intp)
        self._mimic_from = np.array([m[1] for m in mimics], dtype=np.intp)
        self._mimic_gain = np.array([m[2] for m in mimics])
        self._mimic_offset = np.array([m[3] for m in mimics])
        self._kinematics = mujoco.mj_kinematics
        self._collision = mujoco.mj_collision
        # A check runs tens of thousands of times per plan: write the group's positions as one
        # slice where its addresses are contiguous, and mimic joints only where they follow a
        # group joint (others follow their source in set_joint_positions).
        group = self._group
        contiguous = len(group) > 0 and np.array_equal(
            group, np.arange(group[0], group[0] + len(group)))
        self._group_slice: slice | NDArray[np.intp] = (
            slice(int(group[0]), int(group[0]) + len(group)) if contiguous else group)
        self._mimic_follows_group = bool(np.isin(self._mimic_from, group).any())

    @property
    def group_size(self) -> int:
        """Return how many positions `check` takes."""
        return len(self._group)

    def set_joint_positions(self, positions: Mapping[str, float]) -> None:
        """Set joints by scene name (`joint_1`, `right/joint_1`); raise on an unknown name."""
        addresses = self.collision_model.joint_qpos
        unknown = sorted(set(positions) - set(addresses))
        if unknown:
            raise PlanningSceneError(
                f"unknown joints {', '.join(unknown)}; valid: {', '.join(sorted(addresses))}"
            )
        for name, value in positions.items():
            self._data.qpos[addresses[name]] = value
        self._write_mimics()

    def set_object_pose(self, object_id: str, pose: Pose) -> None:
        """Move world object `object_id` to `pose` (scene frame)."""
        index = self.collision_model.mocap_of[object_id]
        self._data.mocap_pos[index] = pose.position
        self._data.mocap_quat[index] = pose.quaternion

    def check(self, group_positions: Sequence[float] | Vector) -> Validity:
        """Return whether the group at `group_positions` (rad, m) collides with anything."""
        q = np.asarray(group_positions, dtype=float)
        if q.shape != self._group.shape or not np.isfinite(q).all():
            return Validity(
                False, reason=f"expected {len(self._group)} finite positions, got {q.tolist()}"
            )
        if not self._collides(q):
            return VALID
        return Validity(False, self._contacts())

    def _collides(self, q: Vector) -> bool:
        """Place the group at `q` (checked by the caller) and return whether anything touches."""
        self._write_group(q)
        self._kinematics(self._model, self._data)
        self._collision(self._model, self._data)
        return self._data.ncon > 0

    def _write_group(self, q: Vector) -> None:
        self._data.qpos[self._group_slice] = q
        if self._mimic_follows_group:
            self._write_mimics()

    def _write_mimics(self) -> None:
        if len(self._mimic_to):
            qpos = self._data.qpos
            qpos[self._mimic_to] = self._mimic_gain * qpos[self._mimic_from] + self._mimic_offset

    def _contacts(self) -> tuple[Contact, ...]:
        owners = self.collision_model.owner_of_geom
        contact = self._data.contact
        found = []
        for (g1, g2), dist, pos in zip(contact.geom, contact.dist, contact.pos, strict=True):
            first, second = sorted((owners[g1], owners[g2]))
            found.append(
                Contact(first, second, float(-dist), (float(pos[0]), float(pos[1]), float(pos[2])))
            )
        found.sort(key=lambda c: -c.depth_m)
        return tuple(found)

    def check_path(
        self, states: Sequence[Sequence[float]] | Vector, max_step: float
    ) -> PathValidity:
        """Check `states` and the straight segments between them, at most `max_step` apart.

        `max_step` is the largest change of any one joint (rad or m) between two checked states.
        """
        if not (math.isfinite(max_step) and max_step > 0):
            return PathValidity(
                False, validity=Validity(False, reason=f"max_step must be > 0, got {max_step}")
            )
        path = np.asarray(states, dtype=float)
        if path.ndim != 2 or len(path) == 0:
            return PathValidity(
                False, validity=Validity(False, reason="a path needs at least one state")
            )
        checked = 1
        validity = self.check(path[0])
        if not validity.valid:
            return PathValidity(False, 0, tuple(path[0].tolist()), validity, checked)
        # The first check has vetted the shape; the loop checks finiteness once for all states.
        if not np.isfinite(path).all():
            return PathValidity(False, 0, tuple(path[0].tolist()), Validity(
                False, reason="the path holds a non-finite position"), checked)
        for index in range(len(path) - 1):
            start, end = path[index], path[index + 1]
            steps = max(1, math.ceil(float(np.max(np.abs(end - start))) / max_step))
            between = start + np.outer(np.arange(1, steps + 1) / steps, end - start)
            for state in between:
                checked += 1
                if self._collides(state):
                    return PathValidity(False, index, tuple(state.tolist()),
                                        Validity(False, self._contacts()), checked)
        return PathValidity(True, states_checked=checked)

    def pose_of(self, name: str, group_positions: Sequence[float] | None = None) -> Pose:
        """Return the pose (scene frame) of link or object `name`, the group at the given state.

        Without `group_positions` the group keeps the values of the last check or set.
        """
        body = self.collision_model.body_of.get(name)
        if body is None:
            raise PlanningSceneError(
                f"no link or object named {name!r}; valid: "
                + ", ".join(sorted(self.collision_model.body_of))
            )
        if group_positions is not None:
            self._write_group(np.asarray(group_positions, dtype=float))
        self._kinematics(self._model, self._data)
        return Pose.from_arrays(self._data.xpos[body], self._data.xquat[body])

