"""rosidl-style message, service and action classes of the store's types, and their modules.

``interface_class("sensor_msgs/msg/JointState")`` is the class ``from sensor_msgs.msg import
JointState`` gives once :func:`install_interface_finder` is in place: it behaves as the class
rosidl_generator_py writes for ROS 2 Jazzy. :func:`to_store` and :func:`from_store` copy a
message to and from the store's own (rosbags) messages, which the store serialises.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ar4sim.msgs.store import TypeStore, default_store

from .modules import InterfaceFinder, install_interface_finder, remove_interface_finder
from .registry import registry_of

__all__ = [
    "InterfaceFinder",
    "copy_function",
    "from_store",
    "from_store_function",
    "install_interface_finder",
    "interface_class",
    "remove_interface_finder",
    "to_store",
    "to_store_function",
    "type_name_of",
]

_EXPECTED = "a rosidl-style message, service or action class, or a message"


def interface_class(name: str, store: TypeStore | None = None) -> type:
    """Return the class of a full type name: a message, service or action class.

    Derived names work too (``std_srvs/srv/SetBool_Request`` is ``SetBool.Request``). One
    class per type and store; UnknownTypeError for a name the store does not hold.
    """
    return registry_of(default_store() if store is None else store).get(name)


def type_name_of(obj: Any) -> str:
    """Return the store type name of a class made here, or of a message of one."""
    cls = obj if isinstance(obj, type) else type(obj)
    name = getattr(cls, "__interface_type__", None)
    if not isinstance(name, str):
        raise TypeError(f"type_name_of() expects {_EXPECTED}, got {_describe(obj)}")
    return name


def to_store(msg: Any, store: TypeStore) -> Any:
    """Return the store message with the content of rosidl-style message ``msg``, a copy."""
    return to_store_function(type(msg), store)(msg)


def to_store_function(cls: type, store: TypeStore) -> Callable[[Any], Any]:
    """Return the function ``to_store`` applies to messages of ``cls``, for a caller to keep.

    A publisher converts every message it sends; looking the converter up once saves most of
    a conversion's cost. A field of the wrong type raises TypeError naming the type.
    """
    registry = getattr(cls, "__interface_registry__", None)
    if registry is None or getattr(cls, "_fields_and_field_types", None) is None:
        raise TypeError(f"to_store() expects a rosidl-style message, got {_describe(cls)}")
    if registry.store is not store:
        registry = registry_of(store)
    convert = registry.to_store_converter(cls)

    def converted(msg: Any) -> Any:
        try:
            return convert(msg)
        except (AttributeError, TypeError, ValueError, OverflowError) as exc:
            raise TypeError(
                f"to_store(): cannot convert {type_name_of(cls)}: a field holds a value of the "
                f"wrong type ({exc})"
            ) from exc

    return converted


def from_store(cls: type, obj: Any) -> Any:
    """Return a new message of rosidl-style message class ``cls`` with the content of ``obj``.

    ``obj`` is a store message of the same type; nothing mutable is shared with it.
    """
    return from_store_function(cls)(obj)


def from_store_function(cls: type) -> Callable[[Any], Any]:
    """Return the function ``from_store(cls, …)`` applies, for a caller to keep (a subscription)."""
    registry = getattr(cls, "__interface_registry__", None)
    if registry is None or getattr(cls, "_fields_and_field_types", None) is None:
        raise TypeError(f"from_store() expects a rosidl-style message class, got {_describe(cls)}")
    expected = cls.__interface_type__  # type: ignore[attr-defined]
    convert = registry.from_store_converter(cls)

    def converted(obj: Any) -> Any:
        if getattr(obj, "__msgtype__", None) != expected:
            raise TypeError(
                f"from_store() expects a {expected} store message, got {_describe(obj)}"
            )
        return convert(obj)

    return converted


def copy_function(cls: type) -> Callable[[Any], Any]:
    """Return the function copying messages of rosidl-style class ``cls``, for a caller to keep.

    The copy shares nothing mutable with the original, as a message that crossed the wire
    would not. Its values are taken as the original's setters left them, without checks again.
    """
    registry = getattr(cls, "__interface_registry__", None)
    if registry is None or getattr(cls, "_fields_and_field_types", None) is None:
        raise TypeError(
            f"copy_function() expects a rosidl-style message class, got {_describe(cls)}"
        )
    convert: Callable[[Any], Any] = registry.copy_converter(cls)
    return convert


def _describe(obj: Any) -> str:
    """Return what an unexpected argument is, for an error message."""
    if isinstance(obj, type):
        return f"class {obj.__module__}.{obj.__qualname__}"
    declared = getattr(obj, "__msgtype__", None)
    if isinstance(declared, str):
        return f"a {declared} store message"
    return f"{type(obj).__module__}.{type(obj).__qualname__} {obj!r:.60}"
