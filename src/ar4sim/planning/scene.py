"""move_group's planning scene for one planning arm in a world shared with other robots.

The scene holds what MoveIt's holds (the arm's state, world collision objects, attached objects,
the allowed collision matrix) plus the other robots of the world at their true placement and
current joint positions: obstacles that are never planned for and that no object operation
removes. Its frame is the planning arm's root link (`world` of its URDF), as move_group's model
frame is. Collision checks run on a compiled planning copy (`collision.py`), rebuilt only when
the set of things changes; moving an object or another robot's joints only updates the state.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

from ar4sim.description.errors import DescriptionError
from ar4sim.description.srdf import SemanticModel, parse_srdf
from ar4sim.description.urdf import UrdfModel, parse_urdf
from ar4sim.planning.collision import (
    AllowedCollisionMatrix,
    CollisionModel,
    OtherRobot,
    PathValidity,
    SceneLayout,
    StateValidityChecker,
    Validity,
    build_collision_model,
)
from ar4sim.planning.objects import (
    AttachedObject,
    CollisionObject,
    PlanningSceneError,
    Shape,
)
from ar4sim.sim.pose import Pose

DEFAULT_GROUP = "ar_manipulator"


@dataclass(frozen=True)
class JointBounds:
    """One group joint's limits: position (rad or m) from the URDF, velocity and acceleration.

    `max_velocity` (rad/s, m/s) is the URDF's, narrowed by joint_limits.yaml; `max_acceleration`
    (rad/s², m/s²) comes only from joint_limits.yaml and is None where it gives none.
    """

    name: str
    lower: float
    upper: float
    max_velocity: float | None
    max_acceleration: float | None

    def contains(self, value: float) -> bool:
        """Return True if `value` lies within [lower, upper]."""
        return self.lower <= value <= self.upper


@dataclass
class _Robot:
    model: UrdfModel
    placement: Pose
    positions: dict[str, float]


class PlanningScene:
    """The planning scene of one arm: its group, state, other robots, objects and ACM."""

    def __init__(
        self,
        urdf: UrdfModel | str,
        srdf: SemanticModel | str,
        group: str = DEFAULT_GROUP,
        placement: Pose = Pose(),
        joint_limits: Mapping[str, Any] | None = None,
    ) -> None:
        """Build the scene of the arm `urdf` with semantics `srdf`, planning for `group`.

        `placement` is where the arm's root sits in the world that other robots' placements are
        given in; `joint_limits` is the parsed joint_limits.yaml (with or without its top-level
        `joint_limits` key).
        """
        try:
            self.arm = urdf if isinstance(urdf, UrdfModel) else parse_urdf(urdf, "<arm URDF>")
            self.semantic = (
                srdf if isinstance(srdf, SemanticModel) else parse_srdf(srdf, "<arm SRDF>")
            )
            self.semantic.check_against(self.arm)
        except DescriptionError as exc:
            raise PlanningSceneError(f"the planning arm's description is unusable: {exc}") from exc
        self.group = group
        self.placement = placement
        self.group_joints = _group_joints(self.arm, self.semantic, group)
        self._joint_limits: Mapping[str, Any] = joint_limits or {}
        self.bounds = group_bounds(self.arm, self.group_joints, self._joint_limits)
        self._links = {name for name in self.arm.links if name != self.arm.root}
        self._acm = default_acm(self.arm, self.semantic)
        self._arm_positions = {
            j.name: _clamp(0.0, j.limit.lower, j.limit.upper) if j.limit else 0.0
            for j in self.arm.moving_joints()
            if j.mimic is None
        }
        self._robots: dict[str, _Robot] = {}
        self._objects: dict[str, CollisionObject] = {}
        self._world_models: dict[str, CollisionObject] = {}
        self._attached: dict[str, AttachedObject] = {}
        self._compiled: CollisionModel | None = None
        self._checker: StateValidityChecker | None = None

    # -- the planning arm ---------------------------------------------------------------------

    @property
    def frame(self) -> str:
        """Return the scene's frame: the planning arm's root link."""
        return self.arm.root

    def set_positions(self, positions: Mapping[str, float]) -> None:
        """Set the planning arm's current joint positions (any of its joints, by name)."""
        unknown = sorted(set(positions) - set(self._arm_positions))
        if unknown:
            raise PlanningSceneError(
                f"unknown joints of the planning arm: {', '.join(unknown)}; valid: "
                + ", ".join(self._arm_positions)
            )
        self._arm_positions.update({k: float(v) for k, v in positions.items()})
        if self._checker is not None:
            self._checker.set_joint_positions(positions)

    def positions(self) -> dict[str, float]:
        """Return the planning arm's current joint positions by name."""
        return dict(self._arm_positions)

    def group_positions(self, overrides: Mapping[str, float] | None = None) -> list[float]:
        """Return the group's current positions in group order, with `overrides` applied."""
        values = {**self._arm_positions, **(overrides or {})}
        unknown = sorted(set(overrides or {}) - set(self.group_joints))
        if unknown:
            raise PlanningSceneError(
                f"not joints of group '{self.group}': {', '.join(unknown)}; valid: "
                + ", ".join(self.group_joints)
            )
        return [values[j] for j in self.group_joints]

    # -- other robots -------------------------------------------------------------------------

    def add_robot(
        self,
        robot_id: str,
        urdf: UrdfModel | str,
        placement: Pose = Pose(),
        positions: Mapping[str, float] | None = None,
    ) -> None:
        """Add (or replace) robot `robot_id`, an obstacle whose root is at `placement`.

        `placement` is given in the same world as the planning arm's; its links are named
        `robot_id/link` in contacts and in the ACM.
        """
        if not robot_id or "/" in robot_id or robot_id in self._links:
            raise PlanningSceneError(
                f"robot id {robot_id!r} must be non-empty, hold no '/', and name no arm link"
            )
        try:
            model = urdf if isinstance(urdf, UrdfModel) else parse_urdf(urdf, f"<{robot_id} URDF>")
        except DescriptionError as exc:
            raise PlanningSceneError(f"robot {robot_id!r}: unusable URDF: {exc}") from exc
        moving = {j.name: 0.0 for j in model.moving_joints() if j.mimic is None}
        self._robots[robot_id] = _Robot(model, placement, moving)
        self._invalidate()
        if positions:
            self.set_robot_positions(robot_id, positions)

    def set_robot_positions(self, robot_id: str, positions: Mapping[str, float]) -> None:
        """Set joint positions (by the robot's own joint names) of other robot `robot_id`."""
        robot = self._robot(robot_id)
        unknown = sorted(set(positions) - set(robot.positions))
        if unknown:
            raise PlanningSceneError(
                f"unknown joints of robot {robot_id!r}: {', '.join(unknown)}; valid: "
                + ", ".join(robot.positions)
            )
        robot.positions.update({k: float(v) for k, v in positions.items()})
        if self._checker is not None:
            self._checker.set_joint_positions(
                {f"{robot_id}/{k}": float(v) for k, v in positions.items()}
            )

    def remove_robot(self, robot_id: str) -> None:
        """Take robot `robot_id` out of the scene."""
        self._robot(robot_id)
        del self._robots[robot_id]
        self._invalidate()

    def robots(self) -> list[str]:
        """Return the ids of the other robots."""
        return sorted(self._robots)

    def _robot(self, robot_id: str) -> _Robot:
        robot = self._robots.get(robot_id)
        if robot is None:
            raise PlanningSceneError(
                f"no robot {robot_id!r} in the scene; valid: {', '.join(self._robots) or 'none'}"
            )
        return robot

    # -- world objects --------------------------------------------------------------------------

    def add_object(self, obj: CollisionObject, frame: str = "") -> None:
        """Add `obj` (its pose in `frame`, default the scene frame), replacing one of its id."""
        self._check_object_id(obj.id)
        pose = self._in_scene(obj.pose, frame)
        self._attached.pop(obj.id, None)
        self._objects[obj.id] = replace(obj, pose=pose)
        self._invalidate()

    def move_object(self, object_id: str, pose: Pose, frame: str = "") -> None:
        """Move world object `object_id` to `pose` in `frame`; its shapes stay as they are."""
        obj = self._world_object(object_id)
        moved = replace(obj, pose=self._in_scene(pose, frame))
        self._objects[object_id] = moved
        if self._checker is not None:
            self._checker.set_object_pose(object_id, moved.pose)

    def remove_object(self, object_id: str) -> None:
        """Remove world object `object_id` and its ACM entries."""
        self._world_object(object_id)
        del self._objects[object_id]
        self._acm.remove(object_id)
        self._invalidate()

    def clear_objects(self) -> None:
        """Remove every world object (MoveIt's REMOVE with an empty id); other robots stay."""
        for object_id in self._objects:
            self._acm.remove(object_id)
        self._objects.clear()
        self._invalidate()

    def objects(self) -> dict[str, CollisionObject]:
        """Return the world objects by id, poses in the scene frame."""
        return dict(self._objects)

    # -- the world's own models ----------------------------------------------------------------

    def set_world_models(self, models: Sequence[CollisionObject]) -> None:
        """Replace the obstacles the running world holds (its SDF models), poses in scene frame.

        They are the world's, not a client's: `objects()`, `remove_object` and `clear_objects`
        do not see them, and no client object may take one of their ids.
        """
        fresh = {m.id: m for m in models}
        if len(fresh) != len(models):
            raise PlanningSceneError("world models need distinct ids")
        clash = sorted(set(fresh) & (set(self._objects) | set(self._attached)))
        if clash:
            raise PlanningSceneError(
                f"world models {clash} have the ids of client objects; world models are named "
                "<model>::<link> and client objects may not use those names")
        same_shapes = set(fresh) == set(self._world_models) and all(
            fresh[k].shapes == self._world_models[k].shapes for k in fresh)
        self._world_models = fresh
        if not same_shapes:
            self._invalidate()
        elif self._checker is not None:
            for model in fresh.values():
                self._checker.set_object_pose(model.id, model.pose)

    def world_models(self) -> dict[str, CollisionObject]:
        """Return the world's own obstacles by id, poses in the scene frame."""
        return dict(self._world_models)

    def _world_object(self, object_id: str) -> CollisionObject:
        obj = self._objects.get(object_id)
        if obj is None and object_id in self._world_models:
            raise PlanningSceneError(
                f"{object_id!r} is a model of the running world: it follows the world and "
                "cannot be moved, removed or attached through the planning scene")
        if obj is None:
            raise PlanningSceneError(
                f"no world object {object_id!r}; valid: {', '.join(self._objects) or 'none'}"
            )
        return obj

    def _check_object_id(self, object_id: str) -> None:
        if (object_id in self._links or object_id == self.frame or "/" in object_id
                or object_id in self._world_models):
            raise PlanningSceneError(
                f"object id {object_id!r} is reserved: ids may not name an arm link, the scene"
                " frame or a model of the world (<model>::<link>), or hold '/' (other robots'"
                " links are named robot/link)"
            )

    def _in_scene(self, pose: Pose, frame: str) -> Pose:
        if frame in ("", self.frame):
            return pose
        return self.pose_of(frame).compose(pose)

    # -- attached objects -------------------------------------------------------------------

    def attach_object(
        self,
        object_id: str,
        link: str,
        touch_links: Iterable[str] = (),
        shapes: Sequence[Shape] | None = None,
        pose: Pose = Pose(),
    ) -> None:
        """Attach an object to planning-arm `link`; it then moves with the link.

        Without `shapes` the world object `object_id` is taken off the world and attached where
        it is; with `shapes` a new object is made at `pose` in the link's frame (a world object
        of that id is removed). `touch_links` (and `link`) may touch it.
        """
        self._check_object_id(object_id)
        touch = frozenset(touch_links)
        unknown = sorted((touch | {link}) - self._links)
        if unknown:
            raise PlanningSceneError(
                f"attach {object_id!r}: {', '.join(unknown)} not links of the planning arm;"
                f" valid: {', '.join(sorted(self._links))}"
            )
        if shapes is None:
            world = self._world_object(object_id)
            in_link = self.pose_of(link).inverse().compose(world.pose)
            obj = replace(world, pose=in_link)
        else:
            obj = CollisionObject(object_id, tuple(shapes), pose)
        self._objects.pop(object_id, None)
        self._attached[object_id] = AttachedObject(obj, link, touch)
        self._invalidate()

    def detach_object(self, object_id: str) -> None:
        """Detach `object_id`; it goes back to the world where it is now."""
        attached = self._attached.get(object_id)
        if attached is None:
            raise PlanningSceneError(
                f"no attached object {object_id!r}; valid: {', '.join(self._attached) or 'none'}"
            )
        pose = self.pose_of(object_id)
        del self._attached[object_id]
        self._objects[object_id] = replace(attached.object, pose=pose)
        self._invalidate()

    def attached_objects(self) -> dict[str, AttachedObject]:
        """Return the attached objects by id, poses in their link's frame."""
        return dict(self._attached)

    # -- allowed collisions ---------------------------------------------------------------------

    def allowed_collision_matrix(self) -> AllowedCollisionMatrix:
        """Return a copy of the ACM (SRDF pairs, adjacent links, what was allowed since)."""
        return self._acm.copy()

    def set_allowed_collision_matrix(self, acm: AllowedCollisionMatrix) -> None:
        """Replace the ACM (other robots stay obstacles whatever it says of the world)."""
        self._acm = acm.copy()
        self._invalidate()

    def allow_collision(self, first: str, second: str, allowed: bool = True) -> None:
        """Allow (or forbid) the named pair to touch."""
        self._acm.set_entry(first, second, allowed)
        self._invalidate()

    # -- checks -------------------------------------------------------------------------------

    def is_state_valid(self, group_positions: Sequence[float]) -> Validity:
        """Return whether the group at `group_positions` (group order) is collision-free.

        The rest of the arm, the other robots and the objects are at their current state.
        """
        return self._live().check(group_positions)

    def path_is_valid(self, states: Sequence[Sequence[float]], resolution: float) -> PathValidity:
        """Check group states and the segments between them at most `resolution` apart.

        `resolution` is the largest step of any joint (rad or m) between checked states.
        """
        return self._live().check_path(states, resolution)

    def pose_of(self, name: str, group_positions: Sequence[float] | None = None) -> Pose:
        """Return the pose in the scene frame of a link, `robot/link` or object id."""
        if name == self.frame:
            return Pose()
        positions = group_positions if group_positions is not None else self.group_positions()
        return self._live().pose_of(name, positions)

    def validity_checker(self, group_joints: Sequence[str] | None = None) -> StateValidityChecker:
        """Return a checker of its own over the scene as it is now (one per planning thread).

        Later changes of the scene do not reach it: planning works on a copy, as in MoveIt. Its
        checks move the scene's group, or the planning arm's joints `group_joints`.
        """
        model = self._collision_model()
        if group_joints is not None and tuple(group_joints) != model.group_joints:
            unknown = sorted(set(group_joints) - set(self._arm_positions))
            if unknown:
                raise PlanningSceneError(
                    f"not joints of the planning arm: {', '.join(unknown)}; valid: "
                    + ", ".join(self._arm_positions))
            model = replace(model, group_joints=tuple(group_joints))
        checker = StateValidityChecker(model)
        self._load_state(checker)
        return checker

    def group_view(self, group: str) -> GroupScene:
        """Return this scene as a planner of another group of the same arm sees it."""
        return GroupScene(self, group)

    def collision_names(self) -> list[str]:
        """Return every name a contact or an ACM entry may use: links, robot/link, objects."""
        return sorted(self._collision_model().body_of)

    def _live(self) -> StateValidityChecker:
        if self._checker is None:
            self._checker = self.validity_checker()
        return self._checker

    def _collision_model(self) -> CollisionModel:
        if self._compiled is None:
            layout = SceneLayout(
                arm=self.arm,
                group_joints=self.group_joints,
                acm=self._acm,
                others=tuple(
                    OtherRobot(rid, r.model, self.placement.inverse().compose(r.placement))
                    for rid, r in sorted(self._robots.items())
                ),
                objects=(*self._objects.values(), *self._world_models.values()),
                attached=tuple(self._attached.values()),
            )
            self._compiled = build_collision_model(layout)
        return self._compiled

    def _load_state(self, checker: StateValidityChecker) -> None:
        checker.set_joint_positions(self._arm_positions)
        for rid, robot in self._robots.items():
            checker.set_joint_positions({f"{rid}/{k}": v for k, v in robot.positions.items()})
        for obj in (*self._objects.values(), *self._world_models.values()):
            checker.set_object_pose(obj.id, obj.pose)

    def _invalidate(self) -> None:
        self._compiled = None
        self._checker = None


class GroupScene:
    """A planning scene seen by one more planning group of its arm (the gripper, say).

    Everything but the group is the scene's own (state, other robots, objects, ACM), so one
    scene serves every group of the arm; what a planner reads of it is here.
    """

    def __init__(self, scene: PlanningScene, group: str) -> None:
        self.scene = scene
        self.group = group
        self.group_joints = _group_joints(scene.arm, scene.semantic, group)
        self.bounds = group_bounds(scene.arm, self.group_joints, scene._joint_limits)

    @property
    def arm(self) -> UrdfModel:
        """Return the planning arm's description."""
        return self.scene.arm

    @property
    def frame(self) -> str:
        """Return the scene's frame."""
        return self.scene.frame

    def positions(self) -> dict[str, float]:
        """Return the planning arm's current joint positions by name."""
        return self.scene.positions()

    def validity_checker(self) -> StateValidityChecker:
        """Return a checker over the scene as it is now whose checks move this group."""
        return self.scene.validity_checker(self.group_joints)


def _clamp(value: float, lower: float, upper: float) -> float:
    return min(max(value, lower), upper)


def _group_joints(arm: UrdfModel, semantic: SemanticModel, group: str) -> tuple[str, ...]:
    """Return the active joints of `group` (moving, not mimic, not passive), parents first."""
    if group not in semantic.groups:
        raise PlanningSceneError(
            f"no planning group {group!r} in the SRDF; valid: {', '.join(semantic.groups)}"
        )
    members: set[str] = set()
    pending = [group]
    while pending:
        g = semantic.groups[pending.pop()]
        members.update(g.joints)
        members.update(j.name for base, tip in g.chains for j in arm.chain(tip, base))
        members.update(
            joint.name for link in g.links if (joint := arm.parent_joint(link)) is not None
        )
        pending.extend(g.subgroups)
    passive = set(semantic.passive_joints)
    active = tuple(
        j.name
        for j in arm.moving_joints()
        if j.name in members and j.mimic is None and j.name not in passive
    )
    if not active:
        raise PlanningSceneError(f"planning group {group!r} has no active joint")
    return active


def group_bounds(
    arm: UrdfModel, joints: Sequence[str], joint_limits: Mapping[str, Any]
) -> tuple[JointBounds, ...]:
    """Return the bounds of `joints`: URDF positions, velocity narrowed and acceleration from YAML.

    `joint_limits` is joint_limits.yaml as parsed: `{joint: {has_velocity_limits, max_velocity,
    has_acceleration_limits, max_acceleration}}`, optionally under a `joint_limits` key.
    """
    table = joint_limits.get("joint_limits", joint_limits)
    if not isinstance(table, Mapping):
        raise PlanningSceneError("joint_limits: expected a mapping of joint name to limits")
    bounds = []
    for name in joints:
        joint = arm.joints[name]
        limit = joint.limit
        lower, upper = (limit.lower, limit.upper) if limit else (-math.inf, math.inf)
        if joint.type == "continuous":
            lower, upper = -math.pi, math.pi
        velocity = limit.velocity if limit and limit.velocity > 0 else None
        acceleration = None
        entry = table.get(name, {})
        if not isinstance(entry, Mapping):
            raise PlanningSceneError(f"joint_limits.{name}: expected a mapping, got {entry!r}")
        if entry.get("has_velocity_limits", False):
            v = _positive(entry, "max_velocity", name)
            velocity = v if velocity is None else min(velocity, v)
        if entry.get("has_acceleration_limits", False):
            acceleration = _positive(entry, "max_acceleration", name)
        bounds.append(JointBounds(name, lower, upper, velocity, acceleration))
    return tuple(bounds)


def _positive(entry: Mapping[str, Any], key: str, joint: str) -> float:
    value = entry.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
        raise PlanningSceneError(
            f"joint_limits.{joint}.{key}: expected a number > 0 (has_{key[4:]}_limits is true),"
            f" got {value!r}"
        )
    return float(value)


def default_acm(arm: UrdfModel, semantic: SemanticModel) -> AllowedCollisionMatrix:
    """Return the ACM MoveIt starts from: the SRDF's disabled pairs and every parent-child pair."""
    acm = AllowedCollisionMatrix()
    for pair in semantic.disabled_collisions:
        acm.set_entry(pair.link1, pair.link2)
    for joint in arm.joints.values():
        acm.set_entry(joint.parent, joint.child)
    return acm

