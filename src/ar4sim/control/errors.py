"""The root exception of `ar4sim.control` and its few specialisations."""

from __future__ import annotations


class ControlError(Exception):
    """Anything wrong with hardware descriptions, controller configuration or manager requests."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else self.__class__.__name__


class DescriptionError(ControlError):
    """A `<ros2_control>` tag or URDF field that cannot be read."""


class ParameterError(ControlError):
    """A controller or manager parameter of the wrong type, out of range, or missing."""


class InterfaceError(ControlError):
    """An interface that does not exist, is already claimed, or is exported twice."""
