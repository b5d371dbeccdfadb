"""Python source of rosidl-style message, service and action classes, compiled once per type.

A message class behaves as the one rosidl_generator_py writes for the type in ROS 2 Jazzy: a
``Metaclass_<Name>`` holding the constants and written defaults, ``__slots__``, one property per
field whose setter checks the value when the instance's ``_check_fields`` is set (the
``ROS_PYTHON_CHECK_FIELDS=1`` environment, or the ``check_fields`` keyword) and converts numeric
sequences to ``array.array`` and numeric arrays to numpy arrays either way, and rosidl's
``__repr__`` and ``__eq__``. The source of each class is generated from its fields and compiled,
so a field access or a construction costs what it costs in rosidl's own code.
"""

from __future__ import annotations

import array
import builtins
import math
import os
from collections import UserList, UserString
from collections.abc import Callable, Mapping, Sequence, Set
from copy import copy
from typing import Any

import numpy

from . import definition as d
from .fields import Field

#: The environment variable that turns the field checks on by default, as in rosidl.
CHECK_FIELDS_ENV = "ROS_PYTHON_CHECK_FIELDS"

# The largest finite value of each floating point type, as rosidl's range checks write it.
_FLOAT_BOUNDS = {"float": 3.402823466e38, "double": 1.7976931348623157e308}
_TYPE_SUPPORT_DOC = (
    "Mark the type as supported: the store serialises it under the name this sets."
)


def check_fields_default() -> bool:
    """Tell whether new messages check their fields unless told (``ROS_PYTHON_CHECK_FIELDS``)."""
    return os.environ.get(CHECK_FIELDS_ENV, "") == "1"


class _Source:
    """Lines of Python source with indentation."""

    def __init__(self) -> None:
        self.lines: list[str] = []

    def add(self, indent: int, *lines: str) -> None:
        self.lines.extend(("    " * indent + line) if line else "" for line in lines)

    def text(self) -> str:
        return "\n".join(self.lines) + "\n"


def _range_check(field: Field, value: str) -> tuple[str, str, str] | None:
    """Return a basic value's range check: condition, and how a field and an element say it.

    None where the type has no range to check (booleans, strings, messages, octets).
    """
    typename = field.typename
    if typename in d.SIGNED_INTEGER_TYPES:
        bound = 2 ** (int(typename[3:]) - 1)  # type: ignore[index]
        text = f"integer in [{-bound}, {bound - 1}]"
        return f"{value} >= -{bound} and {value} < {bound}", f"an {text}", text
    if typename in d.UNSIGNED_INTEGER_TYPES:
        bound = 2 ** int(typename[4:])  # type: ignore[index]
        text = f"unsigned integer in [0, {bound - 1}]"
        return f"{value} >= 0 and {value} < {bound}", f"an {text}", text
    if typename in _FLOAT_BOUNDS:
        limit = _FLOAT_BOUNDS[typename]  # type: ignore[index]
        # rosidl spells the bound with repr for a single value and with %f for an element.
        element_text = f"{typename} in [%f, %f]" % (-limit, limit)  # noqa: UP031
        return (
            f"not ({value} < -{limit!r} or {value} > {limit!r}) or math.isinf({value})",
            f"a {typename} in [{-limit!r}, {limit!r}]",
            element_text,
        )
    return None


def _nested_check(field: Field, index: int) -> tuple[str, str]:
    """Return the condition and message of an array or sequence field's check."""
    slot_type = field.slot_type
    element = field.element
    conditions = [
        "(isinstance(value, _Sequence) or isinstance(value, _Set) or "
        "isinstance(value, _UserList))",
        "not isinstance(value, str)",
        "not isinstance(value, _UserString)",
    ]
    parts = ["a set or sequence"]
    if isinstance(element, d.AbstractGenericString) and element.has_maximum_size():
        bound = element.maximum_size  # type: ignore[attr-defined]
        conditions.append(f"all(len(val) <= {bound} for val in value)")
        parts.append(f"and each string value not longer than {bound}")
    if isinstance(slot_type, d.BoundedSequence):
        conditions.append(f"len(value) <= {slot_type.maximum_size}")
        parts.insert(1, f"with length <= {slot_type.maximum_size}")
    elif isinstance(slot_type, d.Array):
        conditions.append(f"len(value) == {slot_type.size}")
        parts.insert(1, f"with length {slot_type.size}")
    checked = f"_T{index}" if field.message else field.python_type
    conditions.append(f"all(isinstance(v, {checked}) for v in value)")
    parts.append(f"and each value of type '{field.python_type}'")
    ranged = _range_check(field, "val")
    if ranged is not None:
        conditions.append(f"all({ranged[0]} for val in value)")
        parts.append(f"and each {ranged[2]}")
    return " and ".join(conditions), f"The '{field.name}' field must be {' '.join(parts)}"


def _scalar_check(field: Field, index: int) -> list[tuple[str, str]]:
    """Return the ``(condition, message)`` assertions of a field that is not a collection."""
    slot_type = field.slot_type
    name = field.name
    if field.message:
        return [
            (f"isinstance(value, _T{index})",
             f"The '{name}' field must be a sub message of type '{field.python_type}'")
        ]
    if isinstance(slot_type, d.AbstractGenericString):
        if slot_type.has_maximum_size():
            bound = slot_type.maximum_size  # type: ignore[attr-defined]
            return [
                (f"(isinstance(value, (str, _UserString)) and len(value) <= {bound})",
                 f"The '{name}' field must be string value not longer than {bound}")
            ]
        return [("isinstance(value, str)", f"The '{name}' field must be of type 'str'")]
    if field.typename == d.OCTET_TYPE:
        return [
            ("(isinstance(value, (bytes, bytearray)) and len(value) == 1)",
             f"The '{name}' field must be of type 'bytes' or 'ByteString' with length 1")
        ]
    checks = [(f"isinstance(value, {field.python_type})",
               f"The '{name}' field must be of type '{field.python_type}'")]
    ranged = _range_check(field, "value")
    if ranged is not None:
        checks.append((ranged[0], f"The '{name}' field must be {ranged[1]}"))
    return checks


def _add_property(src: _Source, field: Field, index: int) -> None:
    """Add the property of one field: the getter, and the setter with rosidl's checks."""
    name = field.name
    src.add(1, "", "@_property", f"def {name}(self):", f'    """Message field {name!r}."""',
            f"    return self._{name}", "", f"@{name}.setter", f"def {name}(self, value):",
            "    if self._check_fields:")
    numeric = field.numeric
    if numeric is not None:
        code, dtype = numeric
        if isinstance(field.slot_type, d.Array):
            src.add(3, "if isinstance(value, numpy.ndarray):",
                    f"    assert value.dtype == numpy.{dtype.name}, \\",
                    f"        \"The '{name}' numpy.ndarray() must have the dtype of "
                    f"'numpy.{dtype.name}'\"",
                    f"    assert value.size == {field.slot_type.size}, \\",
                    f"        \"The '{name}' numpy.ndarray() must have a size of "
                    f"{field.slot_type.size}\"",
                    f"    self._{name} = value", "    return")
        else:
            src.add(3, "if isinstance(value, array.array):",
                    f"    assert value.typecode == {code!r}, \\",
                    f"        \"The '{name}' array.array() must have the type code of '{code}'\"")
            if isinstance(field.slot_type, d.BoundedSequence):
                bound = field.slot_type.maximum_size
                src.add(3, f"    assert len(value) <= {bound}, \\",
                        f"        \"The '{name}' array.array() must have a size <= {bound}\"")
            src.add(3, f"    self._{name} = value", "    return")
    if isinstance(field.slot_type, d.AbstractNestedType):
        checks = [_nested_check(field, index)]
    else:
        checks = _scalar_check(field, index)
    for condition, message in checks:
        src.add(3, f"assert {condition}, \\", f"    {message!r}")
    if numeric is not None and isinstance(field.slot_type, d.Array):
        src.add(2, f"self._{name} = numpy.array(value, dtype=numpy.{numeric[1].name})")
    elif numeric is not None:
        src.add(2, f"self._{name} = array.array({numeric[0]!r}, value)")
    else:
        src.add(2, f"self._{name} = value")


def _default_expression(field: Field, index: int, class_name: str) -> str:
    """Return the expression ``__init__`` assigns to a field: the keyword or its default."""
    name = field.name
    if field.has_default:
        return f"kwargs.get({name!r}, {class_name}.{name.upper()}__DEFAULT)"
    slot_type = field.slot_type
    numeric = field.numeric
    if isinstance(slot_type, d.AbstractSequence):
        if numeric is not None:
            return f"array.array({numeric[0]!r}, kwargs.get({name!r}, []))"
        return f"kwargs.get({name!r}, [])"
    if isinstance(slot_type, d.Array):
        if numeric is not None:
            made = f"numpy.zeros({slot_type.size}, dtype=numpy.{numeric[1].name})"
        elif field.typename == d.OCTET_TYPE:
            made = f"[bytes([0]) for x in range({slot_type.size})]"
        else:
            element = f"_T{index}" if field.message else field.python_type
            made = f"[{element}() for x in range({slot_type.size})]"
    elif field.message:
        made = f"_T{index}()"
    elif field.typename == d.OCTET_TYPE:
        made = "bytes([0])"
    else:
        made = f"{field.python_type}()"
    return f"kwargs[{name!r}] if {name!r} in kwargs else {made}"


def message_class(
    type_name: str,
    module: str,
    class_name: str,
    fields: Sequence[Field],
    constants: Mapping[str, Any],
    nested: Mapping[int, type],
    defaults: Mapping[int, Callable[[], Any]],
) -> type:
    """Return the rosidl-style class of message type ``type_name`` (a store name).

    ``nested`` gives the class of each field (by index) that holds messages; ``defaults``
    makes a fresh value of each field whose definition writes a default.
    """
    meta = f"Metaclass_{class_name}"
    src = _Source()
    src.add(0, f"class {meta}(type):", f'    """Metaclass of message {class_name!r}."""', "",
            "    _CREATE_ROS_MESSAGE = None", "    _CONVERT_FROM_PY = None",
            "    _CONVERT_TO_PY = None", "    _DESTROY_ROS_MESSAGE = None",
            "    _TYPE_SUPPORT = None", "", "    __constants = dict(_CONSTANTS)", "",
            "    @classmethod", "    def __import_type_support__(cls):",
            f'        """{_TYPE_SUPPORT_DOC}"""',
            "        cls._CREATE_ROS_MESSAGE = cls._CONVERT_FROM_PY = _TYPE_NAME",
            "        cls._CONVERT_TO_PY = cls._DESTROY_ROS_MESSAGE = _TYPE_NAME",
            "        cls._TYPE_SUPPORT = _TYPE_NAME", "",
            "    @classmethod", "    def __prepare__(cls, name, bases, **kwargs):",
            "        return {")
    for cname in constants:
        src.add(3, f"{cname!r}: cls.__constants[{cname!r}],")
    for index, field in enumerate(fields):
        if field.has_default:
            src.add(3, f"{field.name.upper() + '__DEFAULT'!r}: _D{index}(),")
    src.add(2, "}")
    for cname in constants:
        src.add(1, "", "@property", f"def {cname}(self):",
                f'    """Message constant {cname!r}."""',
                f"    return {meta}.__constants[{cname!r}]")
    for index, field in enumerate(fields):
        if field.has_default:
            src.add(1, "", "@property", f"def {field.name.upper()}__DEFAULT(cls):",
                    f'    """Return default value for message field {field.name!r}."""',
                    f"    return _D{index}()")
    src.add(0, "", "", f"class {class_name}(metaclass={meta}):")
    if constants:
        src.add(1, '"""', f"Message class {class_name!r}.", "", "Constants:",
                *(f"  {cname}" for cname in constants), '"""')
    else:
        src.add(1, f'"""Message class {class_name!r}."""')
    slots = [f"_{field.name}" for field in fields] + ["_check_fields"]
    src.add(1, "", "__interface_type__ = _TYPE_NAME", f"__slots__ = {slots!r}", "",
            "_fields_and_field_types = _FIELDS", "", "SLOT_TYPES = _SLOT_TYPES", "",
            "def __init__(self, **kwargs):",
            "    if 'check_fields' in kwargs:",
            "        self._check_fields = kwargs['check_fields']",
            "    else:", "        self._check_fields = _CHECK", "    if self._check_fields:",
            "        assert all('_' + key in self.__slots__ for key in kwargs.keys()), \\",
            "            'Invalid arguments passed to constructor: %s' % ', '.join(",
            "                sorted(k for k in kwargs.keys() if '_' + k not in self.__slots__))")
    for index, field in enumerate(fields):
        src.add(2, f"self.{field.name} = {_default_expression(field, index, class_name)}")
    # Numeric sequences print as lists in rosidl's repr; everything else as its own repr.
    repr_fields = tuple(
        (f.name, isinstance(f.slot_type, d.AbstractSequence) and f.numeric is not None)
        for f in fields
    )
    src.add(1, "", "def __repr__(self):",
            "    typename = self.__class__.__module__.split('.')", "    typename.pop()",
            "    typename.append(self.__class__.__name__)", "    args = []",
            "    for s, as_list in _REPR_FIELDS:", "        field = getattr(self, s)",
            "        fieldstr = repr(field)", "        if as_list:",
            "            if len(field) == 0:", "                fieldstr = '[]'",
            "            else:",
            "                if self._check_fields:",
            "                    assert fieldstr.startswith('array(')",
            "                fieldstr = fieldstr[len(\"array('X', \"):-len(')')]",
            "        args.append(s + '=' + fieldstr)",
            "    return '%s(%s)' % ('.'.join(typename), ', '.join(args))",
            "", "def __eq__(self, other):", "    if not isinstance(other, self.__class__):",
            "        return False")
    for field in fields:
        if field.numeric is not None and isinstance(field.slot_type, d.Array):
            src.add(2, f"if any(self.{field.name} != other.{field.name}):", "    return False")
        else:
            src.add(2, f"if self.{field.name} != other.{field.name}:", "    return False")
    src.add(2, "return True")
    src.add(1, "", "@classmethod", "def get_fields_and_field_types(cls):",
            '    """Return the fields and the type of each, as ``{name: type}``."""',
            "    return _copy(cls._fields_and_field_types)")
    for index, field in enumerate(fields):
        _add_property(src, field, index)
    namespace: dict[str, Any] = {
        "__name__": module,
        "array": array,
        "builtins": builtins,
        "math": math,
        "numpy": numpy,
        "_copy": copy,
        "_property": property,
        "_Sequence": Sequence,
        "_Set": Set,
        "_UserList": UserList,
        "_UserString": UserString,
        "_CHECK": check_fields_default(),
        "_CONSTANTS": dict(constants),
        "_FIELDS": {f.name: d.describe(f.slot_type) for f in fields},
        "_SLOT_TYPES": tuple(f.slot_type for f in fields),
        "_REPR_FIELDS": repr_fields,
        "_TYPE_NAME": type_name,
        **{f"_T{index}": cls for index, cls in nested.items()},
        **{f"_D{index}": make for index, make in defaults.items()},
    }
    exec(compile(src.text(), f"<rosidl message {module}.{class_name}>", "exec"), namespace)
    cls: type = namespace[class_name]
    return cls


def service_class(
    type_name: str, module: str, class_name: str, request: type, response: type, event: type
) -> type:
    """Return the rosidl-style class of service ``type_name``, holding its message classes."""
    src = _Source()
    src.add(0, f"class Metaclass_{class_name}(type):",
            f'    """Metaclass of service {class_name!r}."""', "", "    _TYPE_SUPPORT = None", "",
            "    @classmethod", "    def __import_type_support__(cls):",
            f'        """{_TYPE_SUPPORT_DOC}"""', "        cls._TYPE_SUPPORT = _TYPE_NAME",
            "        for part in (_REQUEST, _RESPONSE, _EVENT):",
            "            if part.__class__._TYPE_SUPPORT is None:",
            "                part.__class__.__import_type_support__()",
            "", "", f"class {class_name}(metaclass=Metaclass_{class_name}):",
            "    __interface_type__ = _TYPE_NAME", "    Request = _REQUEST",
            "    Response = _RESPONSE", "    Event = _EVENT", "",
            "    def __init__(self):",
            "        raise NotImplementedError('Service classes can not be instantiated')")
    namespace: dict[str, Any] = {
        "__name__": module, "_REQUEST": request, "_RESPONSE": response, "_EVENT": event,
        "_TYPE_NAME": type_name,
    }
    exec(compile(src.text(), f"<rosidl service {module}.{class_name}>", "exec"), namespace)
    cls: type = namespace[class_name]
    return cls


def action_class(type_name: str, module: str, class_name: str, parts: Mapping[str, type]) -> type:
    """Return the rosidl-style class of action ``type_name``.

    ``parts`` holds the classes ``Goal``, ``Result``, ``Feedback``, ``SendGoalService``,
    ``GetResultService``, ``FeedbackMessage``, ``CancelGoalService`` and ``GoalStatusMessage``.
    """
    src = _Source()
    src.add(0, f"class Metaclass_{class_name}(type):",
            f'    """Metaclass of action {class_name!r}."""', "", "    _TYPE_SUPPORT = None", "",
            "    __constants = {}", "",
            "    @classmethod", "    def __import_type_support__(cls):",
            f'        """{_TYPE_SUPPORT_DOC}"""', "        cls._TYPE_SUPPORT = _TYPE_NAME",
            "        for part in _PARTS.values():",
            "            if part.__class__._TYPE_SUPPORT is None:",
            "                part.__class__.__import_type_support__()", "",
            "    @classmethod", "    def __prepare__(cls, name, bases, **kwargs):",
            "        return {}", "", "",
            f"class {class_name}(metaclass=Metaclass_{class_name}):",
            "    __interface_type__ = _TYPE_NAME",
            "    # The goal, result and feedback messages of the definition.",
            "    Goal = _PARTS['Goal']", "    Result = _PARTS['Result']",
            "    Feedback = _PARTS['Feedback']", "",
            "    class Impl:",
            "        # The services and topics the action runs on, with their own types.",
            "        SendGoalService = _PARTS['SendGoalService']",
            "        GetResultService = _PARTS['GetResultService']",
            "        FeedbackMessage = _PARTS['FeedbackMessage']",
            "        CancelGoalService = _PARTS['CancelGoalService']",
            "        GoalStatusMessage = _PARTS['GoalStatusMessage']", "",
            "    def __init__(self):",
            "        raise NotImplementedError('Action classes can not be instantiated')")
    namespace: dict[str, Any] = {
        "__name__": module, "_PARTS": dict(parts), "_TYPE_NAME": type_name
    }
    exec(compile(src.text(), f"<rosidl action {module}.{class_name}>", "exec"), namespace)
    cls: type = namespace[class_name]
    return cls
