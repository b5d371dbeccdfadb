"""The URDF robot model: links, joints, limits, mimics, inertials, ros2_control and gazebo blocks.

`parse_urdf` reads URDF text (what xacro prints, what `robot_description` holds) and checks that
it describes one tree of links rooted at a single link; errors name the file and line.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from ar4sim.description.errors import (
    InvalidModelError,
    MalformedDescriptionError,
    expected_found,
)
from ar4sim.description.xml_document import XmlElement, parse_root, read_document

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
# Joint types whose <limit> must give lower and upper bounds.
BOUNDED_TYPES = ("revolute", "prismatic")
MOVING_TYPES = ("revolute", "continuous", "prismatic")

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Origin:
    """A frame in its parent: `xyz` (m) and fixed-axis roll, pitch, yaw `rpy` (rad)."""

    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Inertia:
    """The inertia tensor (kg·m²) about the centre of mass, in the inertial frame."""

    ixx: float
    ixy: float
    ixz: float
    iyy: float
    iyz: float
    izz: float


@dataclass(frozen=True)
class Inertial:
    """Mass (kg), centre-of-mass frame `origin` in the link frame, and `inertia`."""

    mass: float
    origin: Origin
    inertia: Inertia


@dataclass(frozen=True)
class Geometry:
    """A shape of kind box, cylinder, capsule, sphere or mesh; lengths in m.

    `size` holds a box's 3 edge lengths, a cylinder's or capsule's (radius, length), a sphere's
    (radius,); a mesh has `filename` and `scale` instead.
    """

    kind: str
    size: tuple[float, ...] = ()
    filename: str = ""
    scale: Vec3 = (1.0, 1.0, 1.0)


@dataclass(frozen=True)
class Shape:
    """A visual or collision element: its `origin` in the link frame, geometry and colour."""

    origin: Origin
    geometry: Geometry
    rgba: tuple[float, float, float, float] | None = None
    name: str = ""


@dataclass(frozen=True)
class Link:
    """A rigid body; `inertial` is None for a massless frame such as ee_link."""

    name: str
    inertial: Inertial | None = None
    visuals: tuple[Shape, ...] = ()
    collisions: tuple[Shape, ...] = ()


@dataclass(frozen=True)
class Limit:
    """Joint limits: position `lower`/`upper`, `effort` and `velocity`.

    Units are rad, N·m, rad/s for revolute joints and m, N, m/s for prismatic ones; an effort of
    -1 means unlimited.
    """

    lower: float
    upper: float
    effort: float
    velocity: float


@dataclass(frozen=True)
class Mimic:
    """A joint that follows `joint`: q = multiplier · q_joint + offset."""

    joint: str
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class Joint:
    """A joint from `parent` to `child` at `origin`, moving about (or along) unit `axis`."""

    name: str
    type: str
    parent: str
    child: str
    origin: Origin = Origin()
    axis: Vec3 = (1.0, 0.0, 0.0)
    limit: Limit | None = None
    mimic: Mimic | None = None
    line: int = 0

    @property
    def moves(self) -> bool:
        """Return True for revolute, continuous and prismatic joints."""
        return self.type in MOVING_TYPES


@dataclass(frozen=True)
class Interface:
    """A ros2_control command or state interface (`position`, `velocity`, ...) and its params."""

    name: str
    params: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class ControlJoint:
    """A joint as a ros2_control component sees it: its interfaces and joint params."""

    name: str
    command_interfaces: tuple[Interface, ...] = ()
    state_interfaces: tuple[Interface, ...] = ()
    params: dict[str, str] = field(default_factory=dict)

    def command_names(self) -> list[str]:
        """Return the names of the command interfaces, in order."""
        return [i.name for i in self.command_interfaces]

    def state_names(self) -> list[str]:
        """Return the names of the state interfaces, in order."""
        return [i.name for i in self.state_interfaces]


@dataclass(frozen=True)
class ControlSystem:
    """One `<ros2_control>` block: its name, type, hardware plugin and params, and joints."""

    name: str
    type: str
    plugin: str
    hardware_params: dict[str, str] = field(default_factory=dict)
    joints: tuple[ControlJoint, ...] = ()
    line: int = 0


@dataclass(frozen=True)
class GazeboPlugin:
    """A `<plugin>` of a `<gazebo>` block.

    `parameters` holds the controllers files, `namespace` the ROS namespace it runs in (empty
    where not given).
    """

    name: str
    filename: str
    parameters: tuple[str, ...] = ()
    namespace: str = ""
    line: int = 0


@dataclass(frozen=True)
class GazeboSensor:
    """A `<sensor>` of a `<gazebo reference="LINK">` block, kept as written for the simulator.

    The simulator reads the element and checks `reference` (its sensor types are its own),
    as ROS's URDF parser leaves `<gazebo>` blocks to Gazebo.
    """

    reference: str
    name: str
    type: str
    element: XmlElement = field(compare=False, repr=False)


@dataclass(frozen=True)
class UrdfModel:
    """A robot: named links and joints forming one tree, with its control and gazebo blocks."""

    name: str
    links: dict[str, Link]
    joints: dict[str, Joint]
    ros2_control: tuple[ControlSystem, ...] = ()
    gazebo_plugins: tuple[GazeboPlugin, ...] = ()
    source: str = "<string>"
    gazebo_sensors: tuple[GazeboSensor, ...] = ()

    @property
    def root(self) -> str:
        """Return the name of the one link that is no joint's child."""
        children = {j.child for j in self.joints.values()}
        return next(name for name in self.links if name not in children)

    def child_joints(self, link: str) -> list[Joint]:
        """Return the joints whose parent is `link`, in document order."""
        return [j for j in self.joints.values() if j.parent == link]

    def parent_joint(self, link: str) -> Joint | None:
        """Return the joint whose child is `link`, None for the root."""
        return next((j for j in self.joints.values() if j.child == link), None)

    def walk(self) -> Iterator[Joint]:
        """Yield every joint, parents before children (depth first from the root)."""
        stack = list(reversed(self.child_joints(self.root)))
        while stack:
            joint = stack.pop()
            yield joint
            stack.extend(reversed(self.child_joints(joint.child)))

    def chain(self, tip: str, base: str | None = None) -> list[Joint]:
        """Return the joints from `base` (default: the root) down to link `tip`."""
        if tip not in self.links:
            raise InvalidModelError(
                expected_found("chain tip", "one of " + ", ".join(self.links), repr(tip)),
                self.source,
            )
        joints: list[Joint] = []
        link = tip
        while link != base:
            joint = self.parent_joint(link)
            if joint is None:
                if base is None:
                    break
                raise InvalidModelError(f"link '{tip}' does not descend from '{base}'", self.source)
            joints.append(joint)
            link = joint.parent
        return list(reversed(joints))

    def moving_joints(self) -> list[Joint]:
        """Return the revolute, continuous and prismatic joints, parents first."""
        return [j for j in self.walk() if j.moves]

    def control_joint(self, name: str) -> ControlJoint | None:
        """Return joint `name` as the ros2_control blocks describe it, or None."""
        for system in self.ros2_control:
            for joint in system.joints:
                if joint.name == name:
                    return joint
        return None


def load_urdf(path: str | Path) -> UrdfModel:
    """Read and parse the URDF file at `path`."""
    text, source = read_document(path, "URDF")
    return parse_urdf(text, source=source)


def parse_urdf(text: str, source: str = "<string>") -> UrdfModel:
    """Parse URDF text into a UrdfModel, checking names, the tree, limits and mimics."""
    root = parse_root(text, source, "robot")
    materials: dict[str, tuple[float, float, float, float]] = {}
    for element in root.findall("material"):
        rgba = _rgba(element)
        if rgba is not None:
            materials[element.require("name")] = rgba
    links: dict[str, Link] = {}
    for element in root.findall("link"):
        link = _link(element, materials)
        if link.name in links:
            raise InvalidModelError(f"link '{link.name}' defined twice", source, element.line)
        links[link.name] = link
    joints: dict[str, Joint] = {}
    for element in root.findall("joint"):
        joint = _joint(element)
        if joint.name in joints:
            raise InvalidModelError(f"joint '{joint.name}' defined twice", source, element.line)
        joints[joint.name] = joint
    model = UrdfModel(
        name=root.get("name", "") or "",
        links=links,
        joints=joints,
        ros2_control=tuple(_control_system(e) for e in root.findall("ros2_control")),
        gazebo_plugins=tuple(
            _gazebo_plugin(p) for g in root.findall("gazebo") for p in g.findall("plugin")
        ),
        source=source,
        gazebo_sensors=tuple(
            _gazebo_sensor(g, s) for g in root.findall("gazebo") for s in g.findall("sensor")
        ),
    )
    _check_tree(model)
    _check_control(model)
    return model


def _origin(element: XmlElement | None) -> Origin:
    if element is None:
        return Origin()
    xyz = element.floats("xyz", 3, "0 0 0")
    rpy = element.floats("rpy", 3, "0 0 0")
    return Origin((xyz[0], xyz[1], xyz[2]), (rpy[0], rpy[1], rpy[2]))


def _rgba(material: XmlElement | None) -> tuple[float, float, float, float] | None:
    if material is None:
        return None
    color = material.find("color")
    if color is None:
        return None
    r, g, b, a = color.floats("rgba", 4)
    return (r, g, b, a)


def _inertial(element: XmlElement) -> Inertial:
    mass_element = element.find("mass")
    inertia_element = element.find("inertia")
    if mass_element is None or inertia_element is None:
        raise MalformedDescriptionError(
            expected_found("<inertial>", "<mass> and <inertia>", "only part of them"),
            element.source,
            element.line,
        )
    mass = mass_element.number("value")
    if mass < 0:
        raise InvalidModelError(
            expected_found("<mass value>", "a mass >= 0 kg", str(mass)),
            element.source,
            mass_element.line,
        )
    names = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    values = [inertia_element.number(n) for n in names]
    return Inertial(mass, _origin(element.find("origin")), Inertia(*values))


def _geometry(element: XmlElement) -> Geometry:
    holder = element.find("geometry")
    if holder is None or not holder.children:
        raise MalformedDescriptionError(
            expected_found(f"<{element.tag}>", "a <geometry> with one shape", "none"),
            element.source,
            element.line,
        )
    shape = holder.children[0]
    if shape.tag == "box":
        return Geometry("box", shape.floats("size", 3))
    if shape.tag in ("cylinder", "capsule"):
        return Geometry(shape.tag, (shape.number("radius"), shape.number("length")))
    if shape.tag == "sphere":
        return Geometry("sphere", (shape.number("radius"),))
    if shape.tag == "mesh":
        sx, sy, sz = shape.floats("scale", 3, "1 1 1")
        return Geometry("mesh", filename=shape.require("filename"), scale=(sx, sy, sz))
    raise MalformedDescriptionError(
        expected_found("geometry", "box, cylinder, capsule, sphere or mesh", f"<{shape.tag}>"),
        shape.source,
        shape.line,
    )


def _link(element: XmlElement, materials: dict[str, tuple[float, float, float, float]]) -> Link:
    name = element.require("name")
    inertial_element = element.find("inertial")
    visuals = []
    for v in element.findall("visual"):
        material = v.find("material")
        rgba = _rgba(material)
        if rgba is None and material is not None:
            rgba = materials.get(material.get("name", "") or "")
        shape_name = v.get("name", "") or ""
        visuals.append(Shape(_origin(v.find("origin")), _geometry(v), rgba, shape_name))
    collisions = [
        Shape(_origin(c.find("origin")), _geometry(c), None, c.get("name", "") or "")
        for c in element.findall("collision")
    ]
    return Link(
        name,
        _inertial(inertial_element) if inertial_element is not None else None,
        tuple(visuals),
        tuple(collisions),
    )


def _joint(element: XmlElement) -> Joint:
    name = element.require("name")
    kind = element.require("type")
    where = (element.source, element.line)
    if kind not in JOINT_TYPES:
        raise MalformedDescriptionError(
            expected_found(f"type of joint '{name}'", "one of " + ", ".join(JOINT_TYPES), kind),
            *where,
        )
    parent, child = element.find("parent"), element.find("child")
    if parent is None or child is None:
        raise MalformedDescriptionError(
            expected_found(f"joint '{name}'", "<parent link=...> and <child link=...>", "none"),
            *where,
        )
    axis_element = element.find("axis")
    axis = axis_element.floats("xyz", 3) if axis_element is not None else (1.0, 0.0, 0.0)
    norm = sum(a * a for a in axis) ** 0.5
    if kind in MOVING_TYPES and norm < 1e-12:
        raise InvalidModelError(
            expected_found(f"axis of joint '{name}'", "a non-zero vector", "0 0 0"), *where
        )
    if norm > 0:
        axis = tuple(a / norm for a in axis)
    limit_element = element.find("limit")
    limit = None
    if limit_element is not None:
        bounded = kind in BOUNDED_TYPES
        limit = Limit(
            lower=limit_element.number("lower", None if bounded else 0.0),
            upper=limit_element.number("upper", None if bounded else 0.0),
            effort=limit_element.number("effort"),
            velocity=limit_element.number("velocity"),
        )
        if limit.lower > limit.upper:
            raise InvalidModelError(
                expected_found(
                    f"limits of joint '{name}'", "lower <= upper", f"{limit.lower} > {limit.upper}"
                ),
                element.source,
                limit_element.line,
            )
    elif kind in BOUNDED_TYPES:
        raise InvalidModelError(
            expected_found(
                f"{kind} joint '{name}'",
                "a <limit lower= upper= effort= velocity=> element",
                "no <limit>",
            ),
            *where,
        )
    mimic_element = element.find("mimic")
    mimic = None
    if mimic_element is not None:
        mimic = Mimic(
            mimic_element.require("joint"),
            mimic_element.number("multiplier", 1.0),
            mimic_element.number("offset", 0.0),
        )
    return Joint(
        name=name,
        type=kind,
        parent=parent.require("link"),
        child=child.require("link"),
        origin=_origin(element.find("origin")),
        axis=(axis[0], axis[1], axis[2]),
        limit=limit,
        mimic=mimic,
        line=element.line,
    )


def _params(element: XmlElement) -> dict[str, str]:
    return {p.require("name"): p.text for p in element.findall("param")}


def _control_system(element: XmlElement) -> ControlSystem:
    hardware = element.find("hardware")
    plugin = hardware.find("plugin") if hardware is not None else None
    if hardware is None or plugin is None or not plugin.text:
        raise MalformedDescriptionError(
            expected_found("<ros2_control>", "<hardware><plugin>NAME</plugin></hardware>", "none"),
            element.source,
            element.line,
        )
    joints = tuple(
        ControlJoint(
            name=j.require("name"),
            command_interfaces=tuple(
                Interface(i.require("name"), _params(i)) for i in j.findall("command_interface")
            ),
            state_interfaces=tuple(
                Interface(i.require("name"), _params(i)) for i in j.findall("state_interface")
            ),
            params=_params(j),
        )
        for j in element.findall("joint")
    )
    return ControlSystem(
        name=element.require("name"),
        type=element.get("type", "system") or "system",
        plugin=plugin.text,
        hardware_params=_params(hardware),
        joints=joints,
        line=element.line,
    )


def _gazebo_plugin(element: XmlElement) -> GazeboPlugin:
    ros = element.find("ros")
    namespace = ros.find("namespace") if ros is not None else None
    return GazeboPlugin(
        name=element.get("name", "") or "",
        filename=element.get("filename", "") or "",
        parameters=tuple(p.text for p in element.findall("parameters")),
        namespace=namespace.text if namespace is not None else "",
        line=element.line,
    )


def _gazebo_sensor(block: XmlElement, element: XmlElement) -> GazeboSensor:
    # ROS's own parser skips <gazebo> blocks: a bad one fails the simulator's spawn, not this.
    return GazeboSensor(reference=(block.get("reference") or "").strip(),
                        name=element.get("name", "") or "", type=element.get("type", "") or "",
                        element=element)


def _check_tree(model: UrdfModel) -> None:
    source = model.source
    if not model.links:
        raise InvalidModelError("the robot has no <link>", source)
    parent_of: dict[str, str] = {}
    for joint in model.joints.values():
        for role, link in (("parent", joint.parent), ("child", joint.child)):
            if link not in model.links:
                raise InvalidModelError(
                    expected_found(
                        f"{role} link of joint '{joint.name}'", "a link of the robot", repr(link)
                    ),
                    source,
                    joint.line,
                )
        if joint.child in parent_of:
            raise InvalidModelError(
                f"link '{joint.child}' is the child of two joints (a tree has one parent per link)",
                source,
                joint.line,
            )
        parent_of[joint.child] = joint.parent
    roots = [name for name in model.links if name not in parent_of]
    if len(roots) != 1:
        raise InvalidModelError(
            expected_found("root links", "exactly one", ", ".join(roots) or "none (a cycle)"),
            source,
        )
    for joint in model.joints.values():
        if joint.mimic is None:
            continue
        target = model.joints.get(joint.mimic.joint)
        if target is None:
            raise InvalidModelError(
                expected_found(
                    f"mimic of joint '{joint.name}'",
                    "a joint of the robot",
                    f"'{joint.mimic.joint}', which does not exist",
                ),
                source,
                joint.line,
            )
        if not target.moves or target.mimic is not None:
            raise InvalidModelError(
                f"joint '{joint.name}' mimics '{target.name}', which is {target.type}"
                + (" and itself a mimic" if target.mimic is not None else "")
                + "; a mimic must follow a moving joint that is not a mimic",
                source,
                joint.line,
            )
    # Every link must hang from the root: a cycle leaves links unreachable.
    reached = {model.root} | {j.child for j in model.walk()}
    unreachable = sorted(set(model.links) - reached)
    if unreachable:
        raise InvalidModelError(
            "links not connected to the root '" + model.root + "': " + ", ".join(unreachable),
            source,
        )


def _check_control(model: UrdfModel) -> None:
    for system in model.ros2_control:
        for joint in system.joints:
            if joint.name not in model.joints:
                raise InvalidModelError(
                    expected_found(
                        f"joint of <ros2_control name='{system.name}'>",
                        "a joint of the robot",
                        repr(joint.name),
                    ),
                    model.source,
                    system.line,
                )
