"""Interface type names: ``pkg/msg/Name`` and the DDS spelling rmw puts on the wire."""

from __future__ import annotations

from typing import NamedTuple

from .errors import UnknownTypeError

#: The three kinds of interface folder a ROS 2 package can hold.
KINDS = ("msg", "srv", "action")


class InterfaceName(NamedTuple):
    """A type name split into its package, kind folder and base name."""

    package: str
    kind: str
    base: str

    def __str__(self) -> str:
        return f"{self.package}/{self.kind}/{self.base}"


def split_name(name: str) -> InterfaceName:
    """Split ``pkg/kind/Name`` into its parts; raise UnknownTypeError when it has another shape."""
    parts = name.split("/")
    if len(parts) != 3 or not all(parts) or parts[1] not in KINDS:
        raise UnknownTypeError(
            name, detail="a full type name has three parts, 'package/msg|srv|action/Name'"
        )
    return InterfaceName(parts[0], parts[1], parts[2])


def dds_type_name(name: str) -> str:
    """Return the DDS type name rmw uses in keys, e.g. ``std_msgs::msg::dds_::String_``."""
    pkg, kind, base = split_name(name)
    return f"{pkg}::{kind}::dds_::{base}_"
