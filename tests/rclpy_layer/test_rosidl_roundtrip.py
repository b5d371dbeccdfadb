"""Every message type of the store survives rosidl message → store message → CDR → back."""

from __future__ import annotations

from typing import Any

import pytest

from ar4sim.msgs.store import default_store
from ar4sim.rclpy.rosidl import copy_function, from_store, interface_class, to_store
from ar4sim.rclpy.rosidl import definition as d

STORE = default_store()
MESSAGES = [n for n in STORE.names(derived=True) if STORE.kind(n) == "msg"]

# A value of each basic type away from its default, and for the integers near their limits.
BASIC_VALUES: dict[str, Any] = {
    "boolean": True,
    "octet": b"\xc8",
    "float": -1.5,
    "double": 2.25,
    "int8": -128,
    "uint8": 255,
    "int16": -300,
    "uint16": 65535,
    "int32": -70000,
    "uint32": 4_000_000_000,
    "int64": -(2**40),
    "uint64": 2**64 - 1,
}


def _filled_element(slot_type: Any) -> Any:
    """Return a non-default value of one element (a basic value, a string or a message)."""
    if isinstance(slot_type, d.BasicType):
        return BASIC_VALUES[slot_type.typename]
    if isinstance(slot_type, d.AbstractGenericString):
        return "ab"[: slot_type.maximum_size] if slot_type.has_maximum_size() else "ab"
    package, kind = slot_type.namespaces
    return filled(interface_class(f"{package}/{kind}/{slot_type.name}"))


def filled(cls: type) -> Any:
    """Return a message of ``cls`` with every field set, checked, to a non-default value."""
    values = {}
    for (name, _), slot_type in zip(
        cls.get_fields_and_field_types().items(), cls.SLOT_TYPES, strict=True
    ):
        if isinstance(slot_type, d.AbstractNestedType):
            count = 2
            if isinstance(slot_type, d.Array):
                count = slot_type.size
            elif isinstance(slot_type, d.BoundedSequence):
                count = min(count, slot_type.maximum_size)
            values[name] = [_filled_element(slot_type.value_type) for _ in range(count)]
        else:
            values[name] = _filled_element(slot_type)
    return cls(check_fields=True, **values)


def _round_trip(cls: type, name: str, msg: Any) -> Any:
    data = STORE.serialize(to_store(msg, STORE), name)
    return from_store(cls, STORE.deserialize(data, name))


def test_every_message_type_round_trips_default_and_filled() -> None:
    assert len(MESSAGES) > 300
    for name in MESSAGES:
        cls = interface_class(name)
        for msg in (cls(), filled(cls)):
            back = _round_trip(cls, name, msg)
            assert back == msg, name
            assert repr(back) == repr(msg), name


def _shared(a: Any, b: Any, path: str) -> list[str]:
    """Return where ``a`` and ``b`` share a mutable object (a message or a collection)."""
    if isinstance(a, str | bytes | int | float | bool) or a is None:
        return []
    if a is b:
        return [path]
    if hasattr(a, "get_fields_and_field_types"):
        return [p for f in a.get_fields_and_field_types()
                for p in _shared(getattr(a, f), getattr(b, f), f"{path}.{f}")]
    if isinstance(a, list):
        return [p for i, (x, y) in enumerate(zip(a, b, strict=True))
                for p in _shared(x, y, f"{path}[{i}]")]
    return []  # array.array and numpy arrays hold numbers only: not being `b` is enough


def test_every_message_type_copies_equal_and_sharing_nothing_mutable() -> None:
    # What a publisher hands to each subscription of its own process instead of a store message.
    for name in MESSAGES:
        cls = interface_class(name)
        msg = filled(cls)
        copied = copy_function(cls)(msg)
        assert type(copied) is cls and copied == msg and repr(copied) == repr(msg), name
        assert _shared(copied, msg, name) == [], name


def test_copy_function_rejects_what_is_not_a_message_class() -> None:
    with pytest.raises(TypeError, match="expects a rosidl-style message class, got"):
        copy_function(str)


def test_a_filled_message_differs_from_the_default() -> None:
    # The round trip above would pass for a converter that drops fields if nothing were set.
    cls = interface_class("sensor_msgs/msg/JointState")
    assert filled(cls) != cls()
    assert filled(cls).header.stamp.nanosec == 4_000_000_000
    assert repr(filled(interface_class("std_msgs/msg/Byte"))) == "std_msgs.msg.Byte(data=b'\\xc8')"
