"""Read a URDF's `<ros2_control>` tags into `HardwareInfo`, and its joints into `JointLimits`."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

from ar4sim.control.errors import DescriptionError
from ar4sim.control.hardware.info import ComponentInfo, HardwareInfo, InterfaceInfo, MimicJoint

_COMPONENT_TYPES = ("system", "actuator", "sensor")


@dataclass(frozen=True)
class JointLimits:
    """A URDF joint's type and `<limit>` (radians or metres; velocity per second)."""

    name: str
    type: str
    lower: float = -math.inf
    upper: float = math.inf
    velocity: float = math.inf
    effort: float = math.inf
    mimic: str | None = None
    mimic_multiplier: float = 1.0
    mimic_offset: float = 0.0

    @property
    def has_position_limits(self) -> bool:
        """Return True when positions are bounded (revolute, prismatic; not continuous)."""
        return self.type in ("revolute", "prismatic") and self.lower <= self.upper

    @property
    def is_continuous(self) -> bool:
        """Return True for a continuous joint (angles wrap)."""
        return self.type == "continuous"


def _root(urdf: str) -> ET.Element:
    try:
        root = ET.fromstring(urdf)
    except ET.ParseError as exc:
        raise DescriptionError(f"robot_description is not valid XML: {exc}") from exc
    if root.tag != "robot":
        raise DescriptionError(
            f"robot_description root element is <{root.tag}>; a URDF starts with <robot>"
        )
    return root


def _float(text: str | None, what: str, default: float) -> float:
    if text is None or text.strip() == "":
        return default
    try:
        return float(text)
    except ValueError:
        raise DescriptionError(f"{what}: '{text}' is not a number") from None


def _params(element: ET.Element) -> dict[str, str]:
    out: dict[str, str] = {}
    for param in element.findall("param"):
        name = param.get("name")
        if not name:
            raise DescriptionError(f"<param> without a name inside <{element.tag}>")
        out[name] = (param.text or "").strip()
    return out


def _interface(element: ET.Element, where: str) -> InterfaceInfo:
    name = element.get("name")
    if not name:
        raise DescriptionError(f"<{element.tag}> without a name in {where}")
    params = _params(element)
    what = f"{where}/{name}"
    init_text = element.get("initial_value", params.pop("initial_value", None))
    return InterfaceInfo(
        name=name,
        min=_float(params.pop("min", None), f"{what} min", -math.inf),
        max=_float(params.pop("max", None), f"{what} max", math.inf),
        initial_value=_float(init_text, f"{what} initial_value", math.nan),
        data_type=element.get("data_type", "double"),
        parameters=params,
    )


def _component(element: ET.Element, hw_name: str) -> ComponentInfo:
    name = element.get("name")
    if not name:
        raise DescriptionError(f"<{element.tag}> without a name in <ros2_control name='{hw_name}'>")
    where = f"<ros2_control name='{hw_name}'> {element.tag} '{name}'"
    params = _params(element)
    if element.get("mimic") is not None:
        params["mimic_enabled"] = element.get("mimic", "")
    return ComponentInfo(
        name=name,
        type=element.tag,
        command_interfaces=tuple(
            _interface(e, where) for e in element.findall("command_interface")
        ),
        state_interfaces=tuple(
            _interface(e, where) for e in element.findall("state_interface")
        ),
        parameters=params,
    )


def parse_joint_limits(urdf: str) -> dict[str, JointLimits]:
    """Return each URDF joint's type, limits and mimic source by joint name."""
    limits: dict[str, JointLimits] = {}
    for joint in _root(urdf).findall("joint"):
        name = joint.get("name", "")
        jtype = joint.get("type", "")
        lim = joint.find("limit")
        mimic = joint.find("mimic")
        what = f"URDF joint '{name}' <limit>"
        kwargs: dict[str, float] = {}
        if lim is not None:
            kwargs = {
                "lower": _float(lim.get("lower"), f"{what} lower", 0.0),
                "upper": _float(lim.get("upper"), f"{what} upper", 0.0),
                "velocity": _float(lim.get("velocity"), f"{what} velocity", math.inf),
                "effort": _float(lim.get("effort"), f"{what} effort", math.inf),
            }
        if jtype == "continuous":
            kwargs.pop("lower", None)
            kwargs.pop("upper", None)
        limits[name] = JointLimits(
            name=name,
            type=jtype,
            mimic=mimic.get("joint") if mimic is not None else None,
            mimic_multiplier=_float(
                mimic.get("multiplier") if mimic is not None else None, "mimic multiplier", 1.0
            ),
            mimic_offset=_float(
                mimic.get("offset") if mimic is not None else None, "mimic offset", 0.0
            ),
            **kwargs,
        )
    return limits


def _mimics(joints: tuple[ComponentInfo, ...], urdf_limits: dict[str, JointLimits], hw: str) -> (
    tuple[MimicJoint, ...]
):
    index = {j.name: i for i, j in enumerate(joints)}
    out: list[MimicJoint] = []
    for i, joint in enumerate(joints):
        if joint.parameters.get("mimic_enabled", "true").lower() == "false":
            continue
        source = joint.parameters.get("mimic")
        multiplier = _float(joint.parameters.get("multiplier"), f"{joint.name} multiplier", 1.0)
        offset = _float(joint.parameters.get("offset"), f"{joint.name} offset", 0.0)
        urdf = urdf_limits.get(joint.name)
        if source is None and urdf is not None and urdf.mimic is not None:
            source, multiplier, offset = urdf.mimic, urdf.mimic_multiplier, urdf.mimic_offset
        if source is None:
            continue
        if source not in index:
            raise DescriptionError(
                f"<ros2_control name='{hw}'> joint '{joint.name}' mimics '{source}', which is not "
                f"a joint of that component; its joints: {', '.join(index)}"
            )
        if joint.command_interfaces:
            raise DescriptionError(
                f"<ros2_control name='{hw}'> mimic joint '{joint.name}' has command interfaces; "
                "a mimic joint may only have state interfaces"
            )
        out.append(MimicJoint(i, index[source], multiplier, offset))
    return tuple(out)


def parse_control_resources(urdf: str) -> list[HardwareInfo]:
    """Return one `HardwareInfo` per `<ros2_control>` tag of the URDF text, in document order."""
    root = _root(urdf)
    urdf_limits = parse_joint_limits(urdf)
    infos: list[HardwareInfo] = []
    for tag in root.findall("ros2_control"):
        name = tag.get("name")
        if not name:
            raise DescriptionError("<ros2_control> tag without a name attribute")
        ctype = tag.get("type", "").lower()
        if ctype not in _COMPONENT_TYPES:
            raise DescriptionError(
                f"<ros2_control name='{name}'> has type '{tag.get('type')}'; "
                f"valid: {', '.join(_COMPONENT_TYPES)}"
            )
        hardware = tag.find("hardware")
        plugin = None if hardware is None else hardware.find("plugin")
        if plugin is None:
            plugin = None if hardware is None else hardware.find("class")
        if hardware is None or plugin is None or not (plugin.text or "").strip():
            raise DescriptionError(
                f"<ros2_control name='{name}'> needs <hardware><plugin>NAME</plugin></hardware>"
            )
        joints = tuple(_component(e, name) for e in tag.findall("joint"))
        infos.append(
            HardwareInfo(
                name=name,
                type=ctype,
                plugin_name=(plugin.text or "").strip(),
                hardware_parameters=_params(hardware),
                joints=joints,
                sensors=tuple(_component(e, name) for e in tag.findall("sensor")),
                gpios=tuple(_component(e, name) for e in tag.findall("gpio")),
                mimic_joints=_mimics(joints, urdf_limits, name),
                is_async=tag.get("is_async", "false").lower() == "true",
                original_xml=urdf,
            )
        )
    names = [i.name for i in infos]
    duplicates = {n for n in names if names.count(n) > 1}
    if duplicates:
        raise DescriptionError(
            f"<ros2_control> names must be unique; repeated: {', '.join(sorted(duplicates))}"
        )
    return infos
