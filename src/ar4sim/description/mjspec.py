"""A URDF robot as MuJoCo bodies, joints, geoms, actuators and constraints, through MjSpec.

`robot_spec` builds one robot as a spec of its own; `attach_robot` places such a spec into a
world spec under a name prefix (`left/joint_1`) at a pose, so one description can be placed
several times. Inertials are taken exactly as written (full inertia tensor), mimic joints become
joint equality constraints, and the SRDF's disabled collision pairs become contact excludes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np

from ar4sim.description.actuation import (
    POSITION,
    ActuationOptions,
    ActuatorPlan,
    plan_actuators,
)
from ar4sim.description.errors import DescriptionError, InvalidModelError, expected_found
from ar4sim.description.kinematics import rotation_rpy
from ar4sim.description.meshes import resolve_mesh
from ar4sim.description.srdf import SemanticModel, parse_srdf
from ar4sim.description.urdf import Link, Shape, UrdfModel, parse_urdf

if TYPE_CHECKING:
    import mujoco

# MuJoCo's geom groups: drawn shapes in 2, collision shapes in 3 (hidden by default viewers).
VISUAL_GROUP = 2
COLLISION_GROUP = 3
_DEFAULT_RGBA = (0.7, 0.7, 0.7, 1.0)


class PoseLike(Protocol):
    """A pose with `position` (m) and unit `quaternion` (w x y z)."""

    @property
    def position(self) -> Sequence[float]:
        """Return the position (m)."""
        ...

    @property
    def quaternion(self) -> Sequence[float]:
        """Return the orientation (w x y z)."""
        ...


@dataclass(frozen=True)
class RobotInSpec:
    """A robot placed in a world spec: the MuJoCo names of its parts, by URDF name."""

    name_prefix: str
    root_body: str
    bodies: dict[str, str]
    joints: dict[str, str]
    actuators: dict[str, str]
    actuator_kinds: dict[str, str]
    frame: mujoco.MjsFrame | None = field(default=None, compare=False, repr=False)
    """The world frame the robot hangs from; deleting it takes the whole robot out."""


def quat_of_rpy(rpy: Sequence[float]) -> list[float]:
    """Return the quaternion (w x y z) of fixed-axis roll, pitch, yaw (rad)."""
    r, p, y = (v / 2.0 for v in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return [
        float(cr * cp * cy + sr * sp * sy),
        float(sr * cp * cy - cr * sp * sy),
        float(cr * sp * cy + sr * cp * sy),
        float(cr * cp * sy - sr * sp * cy),
    ]


def _semantic(semantic: SemanticModel | str | None) -> SemanticModel | None:
    if isinstance(semantic, str):
        return parse_srdf(semantic, source="<robot_description_semantic>")
    return semantic


def _model(robot: UrdfModel | str) -> UrdfModel:
    if isinstance(robot, str):
        return parse_urdf(robot, source="<robot_description>")
    return robot


def _set_inertial(body: mujoco.MjsBody, link: Link) -> None:
    inertial = link.inertial
    if inertial is None:
        return
    i = inertial.inertia
    tensor = np.array([[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]])
    rot = rotation_rpy(*inertial.origin.rpy)
    # Expressed in the link frame, so the inertial frame needs no orientation of its own.
    tensor = rot @ tensor @ rot.T
    body.mass = inertial.mass
    body.ipos = list(inertial.origin.xyz)
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    body.fullinertia = [
        tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2]
    ]
    body.explicitinertial = True


def _add_shape(
    spec: mujoco.MjSpec,
    body: mujoco.MjsBody,
    link: Link,
    shape: Shape,
    visual: bool,
    index: int,
    base_dir: Path | None,
    source: str,
) -> None:
    import mujoco

    geom = body.add_geom()
    role = "visual" if visual else "collision"
    geom.name = f"{link.name}/{role}_{index}"
    geom.pos = list(shape.origin.xyz)
    geom.quat = quat_of_rpy(shape.origin.rpy)
    g = shape.geometry
    if g.kind == "box":
        geom.type = mujoco.mjtGeom.mjGEOM_BOX
        geom.size = [g.size[0] / 2, g.size[1] / 2, g.size[2] / 2]
    elif g.kind == "cylinder":
        geom.type = mujoco.mjtGeom.mjGEOM_CYLINDER
        geom.size = [g.size[0], g.size[1] / 2, 0.0]
    elif g.kind == "capsule":
        geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE
        geom.size = [g.size[0], g.size[1] / 2, 0.0]
    elif g.kind == "sphere":
        geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
        geom.size = [g.size[0], 0.0, 0.0]
    else:
        path = resolve_mesh(g.filename, base_dir, source)
        mesh = spec.add_mesh()
        mesh.name = f"{link.name}/{role}_{index}"
        mesh.file = str(path)
        mesh.scale = list(g.scale)
        geom.type = mujoco.mjtGeom.mjGEOM_MESH
        geom.meshname = mesh.name
    if visual:
        geom.group = VISUAL_GROUP
        geom.contype = 0
        geom.conaffinity = 0
        geom.rgba = list(shape.rgba or _DEFAULT_RGBA)
    else:
        geom.group = COLLISION_GROUP
        geom.rgba = [0.5, 0.5, 0.5, 0.4]


def _add_actuator(spec: mujoco.MjSpec, plan: ActuatorPlan, damping_ratio: float) -> None:
    import mujoco

    actuator = spec.add_actuator()
    actuator.name = plan.joint
    actuator.target = plan.joint
    actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
    if plan.kind == POSITION:
        if plan.max_velocity is not None:
            # A PID servo whose set-point slews at the joint's velocity limit; one input (the
            # position), so ctrl keeps one entry per actuator.
            actuator.set_to_pid(
                kp=plan.kp, dampratio=damping_ratio, slewmax=plan.max_velocity, ctrlspec=1
            )
        else:
            actuator.set_to_position(kp=plan.kp, dampratio=damping_ratio)
    else:
        actuator.set_to_velocity(kv=plan.kv)
    if plan.ctrl_range is not None:
        actuator.ctrlrange = list(plan.ctrl_range)
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    if plan.force_limit is not None:
        actuator.forcerange = [-plan.force_limit, plan.force_limit]
        actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE


def robot_spec(
    robot: UrdfModel | str,
    semantic: SemanticModel | str | None = None,
    options: ActuationOptions | None = None,
    base_dir: Path | None = None,
) -> mujoco.MjSpec:
    """Return a spec holding one robot, its root link fixed at the world origin."""
    import mujoco

    model = _model(robot)
    srdf = _semantic(semantic)
    if srdf is not None:
        # An SRDF written for another prefix or robot would silently exclude nothing.
        srdf.check_against(model)
    opts = options or ActuationOptions()
    if base_dir is None and model.source not in ("<string>", "<robot_description>"):
        base_dir = Path(model.source).parent
    spec = mujoco.MjSpec()
    spec.modelname = model.name or "robot"
    spec.compiler.degree = False
    # URDF gives every moving link an inertial; a link without one is massless, not solid.
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    root = model.links[model.root]
    bodies: dict[str, mujoco.MjsBody] = {}
    if _is_empty(root):
        bodies[root.name] = spec.worldbody  # an empty root (`world`) is the world itself
    else:
        bodies[root.name] = spec.worldbody.add_body(name=root.name)
        _fill_link(spec, bodies[root.name], root, base_dir, model.source)
    plans = {p.joint: p for p in plan_actuators(model, opts)}
    for joint in model.walk():
        link = model.links[joint.child]
        massless = link.inertial is None or not link.inertial.mass
        if joint.moves and joint.mimic is None and massless:
            raise InvalidModelError(
                expected_found(
                    f"link '{link.name}' moved by joint '{joint.name}'",
                    "an <inertial> with a mass > 0",
                    "none",
                ),
                model.source,
                joint.line,
            )
        body = bodies[joint.parent].add_body(name=link.name)
        body.pos = list(joint.origin.xyz)
        body.quat = quat_of_rpy(joint.origin.rpy)
        bodies[link.name] = body
        _fill_link(spec, body, link, base_dir, model.source)
        _add_joint(body, joint.name, model, plans.get(joint.name))
    for joint in model.walk():
        if joint.mimic is None:
            continue
        eq = spec.add_equality()
        eq.type = mujoco.mjtEq.mjEQ_JOINT
        eq.objtype = mujoco.mjtObj.mjOBJ_JOINT
        eq.name = f"{joint.name}/mimic"
        eq.name1 = joint.name
        eq.name2 = joint.mimic.joint
        data = np.zeros(len(eq.data))
        data[0], data[1] = joint.mimic.offset, joint.mimic.multiplier
        eq.data = data
    for plan in plans.values():
        _add_actuator(spec, plan, opts.damping_ratio)
    if srdf is not None:
        for pair in srdf.disabled_collisions:
            first, second = bodies.get(pair.link1), bodies.get(pair.link2)
            if first is None or second is None or spec.worldbody in (first, second):
                continue
            spec.add_exclude(bodyname1=pair.link1, bodyname2=pair.link2)
    return spec


def _is_empty(link: Link) -> bool:
    """Return True for a link with no mass and no shapes, such as `world`: it adds no body."""
    return link.inertial is None and not link.visuals and not link.collisions


def _fill_link(
    spec: mujoco.MjSpec, body: mujoco.MjsBody, link: Link, base_dir: Path | None, source: str
) -> None:
    _set_inertial(body, link)
    for index, shape in enumerate(link.visuals):
        _add_shape(spec, body, link, shape, True, index, base_dir, source)
    for index, shape in enumerate(link.collisions):
        _add_shape(spec, body, link, shape, False, index, base_dir, source)


def _add_joint(
    body: mujoco.MjsBody, name: str, model: UrdfModel, plan: ActuatorPlan | None
) -> None:
    import mujoco

    joint = model.joints[name]
    if joint.type == "fixed":
        return
    if joint.type == "floating":
        body.add_freejoint(name=name)
        return
    if joint.type == "planar":
        raise InvalidModelError(
            expected_found(
                f"type of joint '{name}'", "revolute, continuous, prismatic, fixed or floating",
                "planar (not supported)",
            ),
            model.source,
            joint.line,
        )
    mj_joint = body.add_joint()
    mj_joint.name = name
    mj_joint.type = (
        mujoco.mjtJoint.mjJNT_SLIDE if joint.type == "prismatic" else mujoco.mjtJoint.mjJNT_HINGE
    )
    mj_joint.axis = list(joint.axis)
    if joint.type != "continuous" and joint.limit is not None:
        mj_joint.range = [joint.limit.lower, joint.limit.upper]
        mj_joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    else:
        mj_joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
    if plan is not None:
        mj_joint.armature = plan.armature


def attach_robot(
    world_spec: mujoco.MjSpec,
    robot: UrdfModel | str,
    name_prefix: str,
    pose: PoseLike | None = None,
    semantic: SemanticModel | str | None = None,
    options: ActuationOptions | None = None,
) -> RobotInSpec:
    """Place `robot` into `world_spec` under `name_prefix` at `pose`; return its MuJoCo names."""
    model = _model(robot)
    child = robot_spec(model, semantic, options)
    frame = world_spec.worldbody.add_frame()
    if pose is not None:
        frame.pos = [float(v) for v in pose.position]
        frame.quat = [float(v) for v in pose.quaternion]
    names = {body.name for body in world_spec.bodies}
    taken = sorted(names & {name_prefix + link for link in model.links})
    if taken:
        world_spec.delete(frame)
        raise InvalidModelError(
            f"the world already has bodies named {', '.join(taken)}; pick another name prefix "
            f"than '{name_prefix}'",
            model.source,
        )
    try:
        world_spec.attach(child, prefix=name_prefix, frame=frame)
    except ValueError as exc:
        world_spec.delete(frame)
        raise DescriptionError(f"cannot attach robot '{model.name}': {exc}", model.source) from exc
    return replace(robot_names(model, name_prefix, options), frame=frame)


def robot_names(
    robot: UrdfModel | str, name_prefix: str, options: ActuationOptions | None = None
) -> RobotInSpec:
    """Return the MuJoCo names `attach_robot` gives `robot`'s parts under `name_prefix`."""
    model = _model(robot)
    root = model.root
    root_is_world = _is_empty(model.links[root])
    body_links = [j.child for j in model.walk()] + ([] if root_is_world else [root])
    plans = plan_actuators(model, options)
    return RobotInSpec(
        name_prefix=name_prefix,
        root_body=name_prefix + (model.child_joints(root)[0].child if root_is_world else root),
        bodies={link: name_prefix + link for link in body_links},
        joints={j.name: name_prefix + j.name for j in model.walk() if j.type != "fixed"},
        actuators={p.joint: name_prefix + p.joint for p in plans},
        actuator_kinds={p.joint: p.kind for p in plans},
    )


def remove_robot(world_spec: mujoco.MjSpec, placed: RobotInSpec) -> None:
    """Take a robot that `attach_robot` placed out of `world_spec` again, with all its parts."""
    if placed.frame is not None:
        # The attached bodies, joints, actuators, equalities and excludes go with their frame.
        world_spec.delete(placed.frame)


def add_robot_to_spec(
    world_spec: mujoco.MjSpec,
    robot: UrdfModel | str,
    name: str = "",
    pose: PoseLike | None = None,
    *,
    name_prefix: str | None = None,
    semantic: SemanticModel | str | None = None,
    options: ActuationOptions | None = None,
) -> str:
    """Add `robot` (URDF text or model) to `world_spec`; return the name of its root body.

    Names are prefixed with `name_prefix`, by default `name + "/"` (none when `name` is empty).
    """
    prefix = name_prefix if name_prefix is not None else (f"{name}/" if name else "")
    return attach_robot(world_spec, robot, prefix, pose, semantic, options).root_body
