"""Interface names and handles: one named double shared by a hardware component and a controller.

A hardware component exports `StateInterface` and `CommandInterface` objects and owns them; the
resource manager lends them to controllers as `LoanedStateInterface` (read only) and
`LoanedCommandInterface` (read and write). The full name is `<prefix>/<interface>`, e.g.
`joint_1/position`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

HW_IF_POSITION = "position"
HW_IF_VELOCITY = "velocity"
HW_IF_ACCELERATION = "acceleration"
HW_IF_EFFORT = "effort"
STANDARD_INTERFACES: tuple[str, ...] = (
    HW_IF_POSITION,
    HW_IF_VELOCITY,
    HW_IF_ACCELERATION,
    HW_IF_EFFORT,
)


def full_name(prefix_name: str, interface_name: str) -> str:
    """Return `<prefix>/<interface>`, the name an interface is claimed by."""
    return f"{prefix_name}/{interface_name}"


class Handle:
    """One named double value; NaN means "no value yet"."""

    __slots__ = ("prefix_name", "interface_name", "_value")

    def __init__(self, prefix_name: str, interface_name: str, value: float = math.nan) -> None:
        self.prefix_name = prefix_name
        self.interface_name = interface_name
        self._value = float(value)

    @property
    def name(self) -> str:
        """Return the full name `<prefix>/<interface>`."""
        return full_name(self.prefix_name, self.interface_name)

    def get_value(self) -> float:
        """Return the current value."""
        return self._value

    def set_value(self, value: float) -> None:
        """Store `value`."""
        self._value = float(value)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, {self._value!r})"


class StateInterface(Handle):
    """A value the hardware measures and controllers read."""

    __slots__ = ()


class CommandInterface(Handle):
    """A value controllers write and the hardware acts on."""

    __slots__ = ()


class _LoanedInterface:
    """What a controller sees of an interface it holds: its names and its value."""

    __slots__ = ("_handle",)

    def __init__(self, handle: Handle) -> None:
        self._handle = handle

    @property
    def name(self) -> str:
        """Return the full interface name."""
        return self._handle.name

    @property
    def prefix_name(self) -> str:
        """Return the joint (or sensor, GPIO) name in front of the slash."""
        return self._handle.prefix_name

    @property
    def interface_name(self) -> str:
        """Return the interface name after the slash (`position` …)."""
        return self._handle.interface_name

    def get_value(self) -> float:
        """Return the interface's value: measured for a state, last commanded for a command."""
        # The handle's slot directly: controllers read every interface every cycle.
        return self._handle._value


class LoanedStateInterface(_LoanedInterface):
    """A controller's read-only view of a state interface."""

    __slots__ = ()

    def __init__(self, handle: StateInterface) -> None:
        super().__init__(handle)


class LoanedCommandInterface(_LoanedInterface):
    """A controller's exclusive handle on a command interface."""

    __slots__ = ()

    def __init__(self, handle: CommandInterface) -> None:
        super().__init__(handle)

    def set_value(self, value: float) -> None:
        """Command `value`."""
        self._handle._value = float(value)


class InterfaceConfigurationType(Enum):
    """How a controller names the interfaces it needs."""

    ALL = 0
    INDIVIDUAL = 1
    NONE = 2


@dataclass(frozen=True)
class InterfaceConfiguration:
    """The interfaces a controller asks for: all there are, none, or the listed full names."""

    type: InterfaceConfigurationType
    names: tuple[str, ...] = ()

    @classmethod
    def individual(cls, names: list[str] | tuple[str, ...]) -> InterfaceConfiguration:
        """Return a configuration asking for exactly `names`."""
        return cls(InterfaceConfigurationType.INDIVIDUAL, tuple(names))

    @classmethod
    def all(cls) -> InterfaceConfiguration:
        """Return a configuration asking for every interface there is."""
        return cls(InterfaceConfigurationType.ALL)

    @classmethod
    def none(cls) -> InterfaceConfiguration:
        """Return a configuration asking for nothing."""
        return cls(InterfaceConfigurationType.NONE)
