"""What a `<ros2_control>` tag says about one hardware component, as plain immutable data."""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class InterfaceInfo:
    """One `<command_interface>` or `<state_interface>`: name, limits, initial value, params."""

    name: str
    min: float = -math.inf
    max: float = math.inf
    initial_value: float = math.nan
    data_type: str = "double"
    parameters: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class ComponentInfo:
    """One `<joint>`, `<sensor>` or `<gpio>` of a hardware component."""

    name: str
    type: str
    command_interfaces: tuple[InterfaceInfo, ...] = ()
    state_interfaces: tuple[InterfaceInfo, ...] = ()
    parameters: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class MimicJoint:
    """A joint whose state follows another joint: pos = multiplier·source + offset."""

    joint_index: int
    mimicked_joint_index: int
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class HardwareInfo:
    """One `<ros2_control name= type=>` tag: the component's plugin, parameters and joints."""

    name: str
    type: str
    plugin_name: str
    hardware_parameters: dict[str, str] = field(default_factory=dict)
    joints: tuple[ComponentInfo, ...] = ()
    sensors: tuple[ComponentInfo, ...] = ()
    gpios: tuple[ComponentInfo, ...] = ()
    mimic_joints: tuple[MimicJoint, ...] = ()
    is_async: bool = False
    # The whole URDF the tag came from (ros2_control's `original_xml`): components that need
    # more than their own tag, such as a joint's `<limit>`, read it from here.
    original_xml: str = field(default="", repr=False, compare=False)

    @property
    def tf_prefix(self) -> str:
        """Return the `tf_prefix` hardware parameter ("" when absent)."""
        return self.hardware_parameters.get("tf_prefix", "")
