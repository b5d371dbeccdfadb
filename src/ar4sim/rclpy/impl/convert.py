"""The one place where the rclpy layer meets the rosidl-style message classes.

Every conversion between a rosidl message (what rclpy code builds) and a store message (what the
graph carries) goes through here, so the layer depends on `ar4sim.rclpy.rosidl` only by its
contract: `interface_class`, `type_name_of`, `to_store`, `from_store`.
"""

from __future__ import annotations

from typing import Any

from ar4sim.rclpy.rosidl import (
    copy_function,
    from_store,
    from_store_function,
    to_store,
    to_store_function,
    type_name_of,
)
from ar4sim.rclpy.rosidl import interface_class as _interface_class

__all__ = [
    "check_instance",
    "copy_function",
    "from_store",
    "from_store_function",
    "interface_class",
    "to_store",
    "to_store_function",
    "type_name_of",
]


def interface_class(name: str) -> Any:
    """Return the rosidl-style class of full type name `name` (default store).

    Typed as Any: callers build messages of it and read their fields.
    """
    return _interface_class(name)


def check_instance(msg: Any, cls: Any, what: str) -> None:
    """Raise TypeError, as rclpy does, when `msg` is not an instance of `cls`."""
    if not isinstance(msg, cls):
        raise TypeError(f"{what}: expected {cls!r}, got {type(msg)!r}")
