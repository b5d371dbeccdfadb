"""Messages to and from YAML, the way ``ros2 topic echo`` prints and ``ros2 topic pub`` reads.

:func:`to_yaml` follows rosidl_runtime_py's ``message_to_yaml``; :func:`fill_message` reads the
``"{field: value}"`` text of ``ros2 topic pub`` and ``ros2 action send_goal``, but refuses what
does not fit the type instead of guessing.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from typing import Any

import numpy as np
import yaml
from rosbags.interfaces import Nodetype
from rosbags.typesys.base import normalize_fieldname

from .errors import FieldError, NotAMessageError
from .store import NUMPY_DTYPES, TypeStore, default_store
from .values import base_value, describe

# IDL names that rosidl_runtime_py prints in abbreviated arrays (.msg char is IDL uint8).
_IDL_NAMES = {
    "float64": "double",
    "float32": "float",
    "bool": "boolean",
    "byte": "octet",
    "char": "uint8",
}
_TRUNCATED = "..."


class _Options:
    """How to shorten values while converting (``ros2 topic echo`` options)."""

    __slots__ = ("no_arr", "no_str", "truncate_length")

    def __init__(self, truncate_length: int | None, no_arr: bool, no_str: bool) -> None:
        self.truncate_length = truncate_length
        self.no_arr = no_arr
        self.no_str = no_str


def _type_name(desc: Any) -> str:
    """Return the element type name rosidl_runtime_py prints for an abbreviated array."""
    if desc[0] == Nodetype.NAME:
        return str(desc[1])
    base = desc[1][0]
    return _IDL_NAMES.get(base, base)


def _abbreviated(value: Any, desc: Any) -> str:
    """Return the ``<array type: ...>`` text that replaces an array under ``no_arr``."""
    inner, size = desc[1]
    name = _type_name(inner)
    if desc[0] == Nodetype.ARRAY:
        return f"<array type: {name}[{size}]>"
    if size:
        return f"<sequence type: {name}[{size}], length: {len(value)}>"
    return f"<sequence type: {name}, length: {len(value)}>"


def _convert(value: Any, desc: Any, store: TypeStore, options: _Options) -> Any:
    """Return one field value as plain Python data, shortened as ``options`` say."""
    node = desc[0] if desc is not None else None
    if isinstance(value, str):
        if options.no_str:
            return f"<string length: <{len(value)}>>"
        limit = options.truncate_length
        if limit is not None and len(value) > limit:
            return value[:limit] + _TRUNCATED
        return value
    if isinstance(value, list | tuple | np.ndarray):
        if options.no_arr and node in (Nodetype.ARRAY, Nodetype.SEQUENCE):
            return _abbreviated(value, desc)
        inner = desc[1][0] if node in (Nodetype.ARRAY, Nodetype.SEQUENCE) else None
        limit = options.truncate_length
        items = value if limit is None or len(value) <= limit else value[:limit]
        converted = [_convert(v, inner, store, options) for v in items]
        if len(items) < len(value):
            converted.append(_TRUNCATED)
        return converted
    if isinstance(value, np.generic):
        value = value.item()
    if node is not None and node == Nodetype.BASE and desc[1][0] == "byte":
        # rclpy holds a byte as a one-byte bytes object and prints its character.
        return chr(value)
    if isinstance(value, bool | int | float):
        return value
    return _message_dict(value, store, options)


def _message_dict(msg: Any, store: TypeStore, options: _Options) -> dict[str, Any]:
    """Return a message as an ordered dict of its fields."""
    name = getattr(msg, "__msgtype__", None)
    if not isinstance(name, str):
        raise NotAMessageError(
            f"expected a message (e.g. from store.new('std_msgs/msg/String')), got {describe(msg)}"
        )
    out: dict[str, Any] = {}
    for fname, desc in store.fields(name):
        out[fname] = _convert(getattr(msg, normalize_fieldname(fname)), desc, store, options)
    return out


def to_dict(msg: Any, *, store: TypeStore | None = None) -> dict[str, Any]:
    """Return a message as nested dicts and lists of plain Python values, fields in order."""
    return _message_dict(msg, store or default_store(), _Options(None, False, False))


def to_yaml(
    msg: Any,
    *,
    truncate_length: int | None = 128,
    no_arr: bool = False,
    no_str: bool = False,
    flow_style: bool = False,
    store: TypeStore | None = None,
) -> str:
    """Return a message as ``ros2 topic echo`` prints it (without the ``---`` line).

    ``truncate_length`` cuts strings and arrays longer than it, ending them with ``...``;
    None keeps them whole. ``no_arr`` and ``no_str`` replace arrays and strings by a summary.
    """
    data = _message_dict(msg, store or default_store(), _Options(truncate_length, no_arr, no_str))
    return yaml.dump(
        data,
        allow_unicode=True,
        width=sys.maxsize,
        default_flow_style=flow_style,
        sort_keys=False,
    )


# -- filling ---------------------------------------------------------------------------------


def _field_value(store: TypeStore, desc: Any, value: Any, path: str, owner: str) -> Any:
    """Return ``value`` checked and converted for a field with rosbags descriptor ``desc``."""
    node = desc[0]
    if node == Nodetype.BASE:
        return base_value(value, desc[1][0], desc[1][1], path, owner)
    if node == Nodetype.NAME:
        if getattr(value, "__msgtype__", None) == desc[1]:
            return value
        return _fill(store, desc[1], value, path)
    (inner_node, inner), size = desc[1]
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, bytes | bytearray) and inner_node == Nodetype.BASE:
        value = list(value)
    if not isinstance(value, list | tuple):
        raise FieldError(path, owner, f"expected a list, got {describe(value)}")
    if node == Nodetype.ARRAY and len(value) != size:
        raise FieldError(path, owner, f"expected exactly {size} items, got {len(value)}")
    if node == Nodetype.SEQUENCE and size and len(value) > size:
        raise FieldError(path, owner, f"expected at most {size} items, got {len(value)}")
    items = [
        _field_value(store, (inner_node, inner), item, f"{path}[{i}]", owner)
        for i, item in enumerate(value)
    ]
    if inner_node == Nodetype.BASE and inner[0] in NUMPY_DTYPES:
        return np.array(items, dtype=NUMPY_DTYPES[inner[0]])
    return items


def _fill(store: TypeStore, name: str, values: Any, path: str) -> Any:
    """Return a new message of type ``name`` with ``values`` (a mapping) set on it."""
    if values is None:
        values = {}
    if not isinstance(values, Mapping):
        raise FieldError(
            path, name, f"expected a mapping of field names to values, got {describe(values)}"
        )
    fields = dict(store.fields(name))
    converted: dict[str, Any] = {}
    for key, value in values.items():
        where = f"{path}.{key}" if path else str(key)
        if key not in fields:
            valid = ", ".join(fields) or "none (the type has no fields)"
            raise FieldError(where, name, f"no such field; valid fields: {valid}")
        converted[normalize_fieldname(key)] = _field_value(store, fields[key], value, where, name)
    return store.new(name, **converted)


def fill_message(store: TypeStore, name: str, values: Mapping[str, Any] | str | None) -> Any:
    """Return a message of type ``name`` built from a dict or YAML text like ``"{data: hi}"``.

    Fields not given keep their defaults; ints are accepted for floats. Raises FieldError
    naming the field path for an unknown field or a value of the wrong type or range.
    """
    full = store.resolve_name(name)
    if isinstance(values, str):
        try:
            values = yaml.safe_load(values) if values.strip() else {}
        except yaml.YAMLError as exc:
            raise FieldError(
                "", full, f"values are not valid YAML ({exc}); write them like '{{data: hi}}'"
            ) from exc
    return _fill(store, full, values, "")
