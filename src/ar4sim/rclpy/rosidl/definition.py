"""Field type objects as ``rosidl_parser.definition`` names them, for classes' ``SLOT_TYPES``.

Code written for rclpy reads ``SLOT_TYPES`` by class name and a few attributes (``typename``,
``value_type``, ``size``, ``maximum_size``, ``namespaces``, ``name``); these classes carry
exactly those, compare by value as rosidl's do, and know nothing else of IDL.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

#: The basic type names a field can have in rosidl (``char`` of a .msg file is ``uint8``).
FLOATING_POINT_TYPES = ("float", "double", "long double")
SIGNED_INTEGER_TYPES = ("short", "long", "long long", "int8", "int16", "int32", "int64")
UNSIGNED_INTEGER_TYPES = (
    "unsigned short",
    "unsigned long",
    "unsigned long long",
    "uint8",
    "uint16",
    "uint32",
    "uint64",
)
INTEGER_TYPES = SIGNED_INTEGER_TYPES + UNSIGNED_INTEGER_TYPES
CHARACTER_TYPES = ("char", "wchar")
BOOLEAN_TYPE = "boolean"
OCTET_TYPE = "octet"
BASIC_TYPES = (
    *INTEGER_TYPES,
    *FLOATING_POINT_TYPES,
    *CHARACTER_TYPES,
    BOOLEAN_TYPE,
    OCTET_TYPE,
)
EMPTY_STRUCTURE_REQUIRED_MEMBER_NAME = "structure_needs_at_least_one_member"


class AbstractType:
    """Any field type; two are equal when they are the same kind with the same parameters."""

    __slots__ = ()

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other)

    __hash__ = None  # type: ignore[assignment]  # mutable, compared by value, as rosidl's


class AbstractNestableType(AbstractType):
    """A type that can be the element of an array or sequence."""

    __slots__ = ()


class BasicType(AbstractNestableType):
    """A numeric, boolean or octet type, named by ``typename`` (``'double'``, ``'uint8'``)."""

    __slots__ = ("typename",)

    def __init__(self, typename: str) -> None:
        if typename not in BASIC_TYPES:
            raise ValueError(
                f"unknown basic type {typename!r}; basic types are {', '.join(BASIC_TYPES)}"
            )
        self.typename = typename

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self.typename == other.typename  # type: ignore[attr-defined]


class NamedType(AbstractNestableType):
    """A type known only by its name."""

    __slots__ = ("name",)

    def __init__(self, name: str) -> None:
        self.name = name

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self.name == other.name  # type: ignore[attr-defined]


class NamespacedType(AbstractNestableType):
    """A message type: ``NamespacedType(['std_msgs', 'msg'], 'Header')``."""

    __slots__ = ("namespaces", "name")

    def __init__(self, namespaces: Iterable[str], name: str) -> None:
        self.namespaces = list(namespaces)
        self.name = name

    def namespaced_name(self) -> tuple[str, ...]:
        """Return the namespaces and the name, ``('std_msgs', 'msg', 'Header')``."""
        return (*self.namespaces, self.name)

    def __eq__(self, other: object) -> bool:
        return (
            type(self) is type(other)
            and self.namespaces == other.namespaces  # type: ignore[attr-defined]
            and self.name == other.name  # type: ignore[attr-defined]
        )


class AbstractGenericString(AbstractNestableType):
    """A string of 8-bit or wide characters, bounded or not."""

    __slots__ = ()

    def has_maximum_size(self) -> bool:
        """Tell whether the string has a maximum length."""
        raise NotImplementedError(f"{type(self).__name__}.has_maximum_size")


class AbstractString(AbstractGenericString):
    """A string of 8-bit characters."""

    __slots__ = ()


class BoundedString(AbstractString):
    """A string of at most ``maximum_size`` characters."""

    __slots__ = ("maximum_size",)

    def __init__(self, maximum_size: int) -> None:
        self.maximum_size = maximum_size

    def has_maximum_size(self) -> bool:
        """Tell whether the string has a maximum length: it has."""
        return True

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self.maximum_size == other.maximum_size  # type: ignore[attr-defined]


class UnboundedString(AbstractString):
    """A string of any length."""

    __slots__ = ()

    def has_maximum_size(self) -> bool:
        """Tell whether the string has a maximum length: it has not."""
        return False


class AbstractWString(AbstractGenericString):
    """A string of wide characters."""

    __slots__ = ()


class BoundedWString(AbstractWString):
    """A wide string of at most ``maximum_size`` characters."""

    __slots__ = ("maximum_size",)

    def __init__(self, maximum_size: int) -> None:
        self.maximum_size = maximum_size

    def has_maximum_size(self) -> bool:
        """Tell whether the string has a maximum length: it has."""
        return True

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self.maximum_size == other.maximum_size  # type: ignore[attr-defined]


class UnboundedWString(AbstractWString):
    """A wide string of any length."""

    __slots__ = ()

    def has_maximum_size(self) -> bool:
        """Tell whether the string has a maximum length: it has not."""
        return False


class AbstractNestedType(AbstractType):
    """An array or sequence of ``value_type`` elements."""

    __slots__ = ("value_type",)

    def __init__(self, value_type: AbstractNestableType) -> None:
        self.value_type = value_type

    def has_maximum_size(self) -> bool:
        """Tell whether the number of elements is limited."""
        raise NotImplementedError(f"{type(self).__name__}.has_maximum_size")

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self.value_type == other.value_type  # type: ignore[attr-defined]


class Array(AbstractNestedType):
    """Exactly ``size`` elements."""

    __slots__ = ("size",)

    def __init__(self, value_type: AbstractNestableType, size: int) -> None:
        super().__init__(value_type)
        self.size = size

    def has_maximum_size(self) -> bool:
        """Tell whether the number of elements is limited: it is fixed."""
        return True

    def __eq__(self, other: object) -> bool:
        return super().__eq__(other) and self.size == other.size  # type: ignore[attr-defined]


class AbstractSequence(AbstractNestedType):
    """Any number of elements, bounded or not."""

    __slots__ = ()


class BoundedSequence(AbstractSequence):
    """At most ``maximum_size`` elements."""

    __slots__ = ("maximum_size",)

    def __init__(self, value_type: AbstractNestableType, maximum_size: int) -> None:
        super().__init__(value_type)
        self.maximum_size = maximum_size

    def has_maximum_size(self) -> bool:
        """Tell whether the number of elements is limited: it is."""
        return True

    def __eq__(self, other: object) -> bool:
        return super().__eq__(other) and self.maximum_size == other.maximum_size  # type: ignore[attr-defined]


class UnboundedSequence(AbstractSequence):
    """Any number of elements."""

    __slots__ = ()

    def has_maximum_size(self) -> bool:
        """Tell whether the number of elements is limited: it is not."""
        return False


def describe(slot_type: Any) -> str:
    """Return a type as ``_fields_and_field_types`` spells it: ``'sequence<double, 3>'``."""
    inner = slot_type.value_type if isinstance(slot_type, AbstractNestedType) else slot_type
    if isinstance(inner, BasicType):
        text = inner.typename
    elif isinstance(inner, AbstractGenericString):
        text = ("w" if isinstance(inner, AbstractWString) else "") + "string"
        if inner.has_maximum_size():
            text += f"<{inner.maximum_size}>"  # type: ignore[attr-defined]
    elif isinstance(inner, NamespacedType):
        text = f"{inner.namespaces[0]}/{inner.name}"
    else:
        raise TypeError(f"describe() expects a field type, got {type(slot_type).__name__}")
    if isinstance(slot_type, BoundedSequence):
        return f"sequence<{text}, {slot_type.maximum_size}>"
    if isinstance(slot_type, AbstractSequence):
        return f"sequence<{text}>"
    if isinstance(slot_type, Array):
        return f"{text}[{slot_type.size}]"
    return text
