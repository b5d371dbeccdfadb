"""A message field as rosidl sees it, made from the store's descriptor of that field.

The store describes fields the rosbags way (``(Nodetype.BASE, ('float64', 0))``); rosidl names
the same things differently (``double``, ``octet`` for ``byte``, ``uint8`` for ``char``) and
keeps them differently in Python. :class:`Field` holds both views, so the class and converter
generators read one description.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from rosbags.interfaces import Nodetype
from rosbags.typesys.base import normalize_fieldname

from . import definition as d

# .msg base type → rosidl basic type name (``byte`` is an octet, ``char`` an unsigned byte).
_BASIC_NAMES = {
    "bool": "boolean",
    "byte": "octet",
    "octet": "octet",
    "char": "uint8",
    "float32": "float",
    "float64": "double",
    **{n: n for n in ("int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64")},
}

#: Basic types whose sequences rosidl keeps as ``array.array`` and arrays as numpy arrays:
#: ``{typename: (array type code, numpy dtype)}``.
NUMERIC_TYPES: dict[str, tuple[str, Any]] = {
    "float": ("f", np.dtype(np.float32)),
    "double": ("d", np.dtype(np.float64)),
    "int8": ("b", np.dtype(np.int8)),
    "uint8": ("B", np.dtype(np.uint8)),
    "int16": ("h", np.dtype(np.int16)),
    "uint16": ("H", np.dtype(np.uint16)),
    "int32": ("i", np.dtype(np.int32)),
    "uint32": ("I", np.dtype(np.uint32)),
    "int64": ("q", np.dtype(np.int64)),
    "uint64": ("Q", np.dtype(np.uint64)),
}

#: The Python type of a basic element, as rosidl's checks and messages name it.
PYTHON_TYPES = {
    "boolean": "bool",
    "octet": "bytes",
    "float": "float",
    "double": "float",
    **{n: "int" for n in d.INTEGER_TYPES},
}


@dataclass(frozen=True)
class Field:
    """One field of a message type: its names, its rosidl type and where its value comes from."""

    name: str  #: the field's name, the rosidl property (``position``)
    key: str  #: the attribute of the store's message (the same unless a Python keyword)
    slot_type: d.AbstractType  #: its rosidl type, as ``SLOT_TYPES`` holds it
    message: str | None  #: the full store name of the message type in it, if any
    has_default: bool  #: whether its definition writes a default value

    @property
    def element(self) -> d.AbstractType:
        """Return the element type of an array or sequence, else the field's type."""
        if isinstance(self.slot_type, d.AbstractNestedType):
            return self.slot_type.value_type
        return self.slot_type

    @property
    def typename(self) -> str | None:
        """Return the rosidl basic type name of the field or its elements, or None."""
        element = self.element
        return element.typename if isinstance(element, d.BasicType) else None

    @property
    def numeric(self) -> tuple[str, Any] | None:
        """Return ``(type code, dtype)`` for an array or sequence rosidl keeps in numbers."""
        if isinstance(self.slot_type, d.AbstractNestedType) and self.typename in NUMERIC_TYPES:
            return NUMERIC_TYPES[self.typename]  # type: ignore[index]
        return None

    @property
    def python_type(self) -> str:
        """Return the Python type rosidl checks an element against (``float``, ``Header``)."""
        element = self.element
        if isinstance(element, d.NamespacedType):
            return element.name
        if isinstance(element, d.AbstractGenericString):
            return "str"
        return PYTHON_TYPES[self.typename]  # type: ignore[index]


def _nestable(desc: Any) -> tuple[d.AbstractNestableType, str | None]:
    """Return the rosidl type of a base or named descriptor, and the message name if named."""
    if desc[0] == Nodetype.NAME:
        package, kind, base = desc[1].split("/")
        return d.NamespacedType([package, kind], base), desc[1]
    base, bound = desc[1]
    if base == "string":
        return (d.BoundedString(bound) if bound else d.UnboundedString()), None
    if base == "wstring":
        return (d.BoundedWString(bound) if bound else d.UnboundedWString()), None
    return d.BasicType(_BASIC_NAMES[base]), None


def make_field(name: str, desc: Any, has_default: bool) -> Field:
    """Return the :class:`Field` of a store field ``(name, descriptor)``."""
    node = desc[0]
    slot_type: d.AbstractType
    if node in (Nodetype.ARRAY, Nodetype.SEQUENCE):
        inner, size = desc[1]
        value_type, message = _nestable(inner)
        if node == Nodetype.ARRAY:
            slot_type = d.Array(value_type, size)
        elif size:
            slot_type = d.BoundedSequence(value_type, size)
        else:
            slot_type = d.UnboundedSequence(value_type)
    else:
        slot_type, message = _nestable(desc)
    return Field(name, normalize_fieldname(name), slot_type, message, has_default)
