"""Converters between rosidl-style messages and the store's messages, generated per type.

Both directions copy every mutable value, so neither side sees the other's changes. Each
converter is one generated function (fields read and written in line, nested types through
their own converters), because a joint state crosses this boundary on every publish and every
callback:

    def from_store(o):
        m = _new(_CLASS)
        m._check_fields = _CHECK
        v = o.position
        m._position = _array('d', v.tobytes()) if v.__class__ is _ndarray and ... else ...

Numbers: sequences become ``array.array`` (typecode as rosidl's), arrays numpy arrays; an octet
(``byte``) is a one-byte ``bytes`` in rosidl and an int in the store.
"""

from __future__ import annotations

import array
import operator
import re
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from . import definition as d
from .fields import Field

Converter = Callable[[Any], Any]
"""Takes a message of one side, returns a new message of the other."""

_WORD_V = re.compile(r"\bv\b")


def _to_array(code: str, dtype: Any, value: Any) -> array.array[Any]:
    """Return a numeric store sequence (numpy array or list) as an ``array.array``."""
    if isinstance(value, np.ndarray):
        return array.array(code, np.ascontiguousarray(value, dtype=dtype).tobytes())
    return array.array(code, value)


def _bools(value: Any) -> list[bool]:
    """Return a store boolean sequence as a list of bools."""
    if isinstance(value, np.ndarray):
        listed: list[bool] = value.tolist()
        return listed
    return [bool(item) for item in value]


def _octets(value: Any) -> list[bytes]:
    """Return a store byte sequence (uint8 numbers) as rosidl's list of one-byte ``bytes``."""
    if isinstance(value, np.ndarray):
        value = value.astype(np.uint8, copy=False).tobytes()
    return [bytes((item,)) for item in value]


def _octet_in(value: Any) -> int:
    """Return a rosidl octet (a one-byte ``bytes``, or already a number) as the store's int."""
    if isinstance(value, bytes | bytearray):
        return value[0]
    return operator.index(value)


def _octets_in(value: Any) -> np.ndarray[Any, Any]:
    """Return a rosidl octet sequence as the store's uint8 array."""
    return np.array([_octet_in(item) for item in value], dtype=np.uint8)


# What every generated converter may call.
_RUNTIME: Mapping[str, Any] = {
    "_new": object.__new__,
    "_array": array.array,
    "_ndarray": np.ndarray,
    "_numpy_array": np.array,
    "_index": operator.index,
    "_to_array": _to_array,
    "_bools": _bools,
    "_octets": _octets,
    "_octet_in": _octet_in,
    "_octets_in": _octets_in,
    "_BOOL": np.dtype(np.bool_),
}


def _from_expression(field: Field, index: int) -> str:
    """Return the expression of a rosidl value made from the store value ``v``."""
    slot_type = field.slot_type
    numeric = field.numeric
    if isinstance(slot_type, d.AbstractNestedType):
        if numeric is not None and isinstance(slot_type, d.Array):
            return f"_numpy_array(v, dtype=_DT{index})"
        if numeric is not None:
            code = numeric[0]
            # A native-order numpy array copies in one call; anything else goes the long way.
            return (f"_array({code!r}, v.tobytes()) if v.__class__ is _ndarray and "
                    f"v.dtype is _DT{index} else _to_array({code!r}, _DT{index}, v)")
        if field.message:
            return f"[_F{index}(x) for x in v]"
        if field.typename == d.BOOLEAN_TYPE:
            return "_bools(v)"
        if field.typename == d.OCTET_TYPE:
            return "_octets(v)"
        return "list(v)"
    if field.message:
        return f"_F{index}(v)"
    typename = field.typename
    if typename == d.OCTET_TYPE:
        return "bytes((v,))"
    # The store may hold numpy scalars (a value computed with numpy); rosidl holds Python's.
    if typename == d.BOOLEAN_TYPE:
        return "v if v.__class__ is bool else bool(v)"
    if typename in d.INTEGER_TYPES:
        return "v if v.__class__ is int else _index(v)"
    if typename in d.FLOATING_POINT_TYPES:
        return "v if v.__class__ is float else float(v)"
    return "v"


def _to_expression(field: Field, index: int) -> str:
    """Return the expression of a store value made from the rosidl value ``v``."""
    slot_type = field.slot_type
    if isinstance(slot_type, d.AbstractNestedType):
        if field.numeric is not None:
            return f"_numpy_array(v, dtype=_DT{index})"
        if field.message:
            return f"[_G{index}(x) for x in v]"
        if field.typename == d.BOOLEAN_TYPE:
            return "_numpy_array(v, dtype=_BOOL)"
        if field.typename == d.OCTET_TYPE:
            return "_octets_in(v)"
        return "list(v)"
    if field.message:
        return f"_G{index}(v)"
    if field.typename == d.OCTET_TYPE:
        return "_octet_in(v)"
    return "v"


def _dtypes(fields: Sequence[Field]) -> dict[str, Any]:
    """Return the numpy dtype of each numeric field, by its generated name."""
    return {f"_DT{i}": f.numeric[1] for i, f in enumerate(fields) if f.numeric is not None}


def _compile(source: str, label: str, namespace: dict[str, Any]) -> Converter:
    """Compile a converter's source and return its function."""
    exec(compile(source, f"<rosidl {label}>", "exec"), namespace)
    function: Converter = namespace["convert"]
    return function


def from_store_converter(
    cls: type,
    fields: Sequence[Field],
    nested: Mapping[int, Converter],
    check_fields: bool,
) -> Converter:
    """Return the function making a ``cls`` message from a store message.

    ``nested`` gives, by field index, the converter of the message type a field holds.
    """
    lines = ["def convert(o):", "    m = _new(_CLASS)", "    m._check_fields = _CHECK"]
    for index, field in enumerate(fields):
        lines.append(f"    v = o.{field.key}")
        lines.append(f"    m._{field.name} = {_from_expression(field, index)}")
    lines.append("    return m")
    namespace = {
        **_RUNTIME,
        **_dtypes(fields),
        "_CLASS": cls,
        "_CHECK": check_fields,
        **{f"_F{i}": convert for i, convert in nested.items()},
    }
    return _compile("\n".join(lines) + "\n", f"from store {cls.__name__}", namespace)


def to_store_converter(
    store_class: type,
    fields: Sequence[Field],
    nested: Mapping[int, Converter],
    placeholder: str | None,
) -> Converter:
    """Return the function making a ``store_class`` message from a rosidl-style message.

    ``placeholder`` names the member the store gives an empty message, set to 0.
    """
    # Each expression reads its value once: the slot goes where ``v`` stands.
    arguments = [
        f"{field.key}=" + _WORD_V.sub(f"m._{field.name}", _to_expression(field, index), count=1)
        for index, field in enumerate(fields)
    ]
    if placeholder is not None:
        arguments.append(f"{placeholder}=0")
    source = f"def convert(m):\n    return _STORE_CLASS({', '.join(arguments)})\n"
    namespace = {
        **_RUNTIME,
        **_dtypes(fields),
        "_STORE_CLASS": store_class,
        **{f"_G{i}": convert for i, convert in nested.items()},
    }
    return _compile(source, f"to store {store_class.__name__}", namespace)


def _copy_expression(field: Field, index: int) -> str:
    """Return the expression of a copy of the rosidl value ``v`` that shares nothing mutable."""
    slot_type = field.slot_type
    numeric = field.numeric
    if isinstance(slot_type, d.AbstractNestedType):
        # A setter stores numeric sequences as array.array and arrays as numpy arrays; only a
        # slot written around the setters holds anything else, and that goes the long way.
        if numeric is not None and isinstance(slot_type, d.Array):
            return f"v.copy() if v.__class__ is _ndarray else _numpy_array(v, dtype=_DT{index})"
        if numeric is not None:
            return f"v[:] if v.__class__ is _array else _array({numeric[0]!r}, v)"
        if field.message:
            return f"[_C{index}(x) for x in v]"
        return "list(v)"
    if field.message:
        return f"_C{index}(v)"
    return "v"


def copy_converter(
    cls: type, fields: Sequence[Field], nested: Mapping[int, Converter]
) -> Converter:
    """Return the function making a copy of a ``cls`` message, sharing nothing mutable with it.

    A publisher hands one to each subscription of its own process that takes ``cls``, in
    place of a store message converted there and back.
    """
    lines = ["def convert(m):", "    c = _new(_CLASS)", "    c._check_fields = m._check_fields"]
    for index, field in enumerate(fields):
        lines.append(f"    v = m._{field.name}")
        lines.append(f"    c._{field.name} = {_copy_expression(field, index)}")
    lines.append("    return c")
    namespace = {
        **_RUNTIME,
        **_dtypes(fields),
        "_CLASS": cls,
        **{f"_C{i}": convert for i, convert in nested.items()},
    }
    return _compile("\n".join(lines) + "\n", f"copy {cls.__name__}", namespace)


def field_reader(field: Field) -> Converter:
    """Return the function making the rosidl value of a field from its store value.

    For fields of primitive types (those a definition can give a default).
    """
    if field.message:
        raise ValueError(f"field {field.name!r} holds messages; its reader is its converter")
    source = f"def convert(v):\n    return {_from_expression(field, 0)}\n"
    namespace = {**_RUNTIME, **_dtypes([field])}
    return _compile(source, f"reader of {field.name}", namespace)
