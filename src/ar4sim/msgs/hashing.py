"""RIHS01 type hashes, computed the way rosidl_generator_type_description does.

rmw_zenoh puts the hash in every data key, so a wrong hash means two peers never meet. The hash
is computed here rather than by rosbags because rosbags hashes ``.msg`` ``char`` as CHAR, has no
service or action hashing, and cannot name ``pkg/srv/...`` types.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from rosbags.interfaces import Nodetype

#: A field as rosbags describes it: ``(name, descriptor)``.
FieldSpec = tuple[str, Any]

# type_interfaces FieldType ids. A .msg `char` is IDL uint8 (rosidl_adapter maps it so) and a
# .msg `byte` is IDL octet; both keep their .msg spelling in the rosbags tables.
_BASE_TYPE_IDS = {
    "int8": 2,
    "uint8": 3,
    "char": 3,
    "int16": 4,
    "uint16": 5,
    "int32": 6,
    "uint32": 7,
    "int64": 8,
    "uint64": 9,
    "float32": 10,
    "float64": 11,
    "float128": 12,
    "wchar": 14,
    "bool": 15,
    "byte": 16,
    "octet": 16,
    "string": 17,
    "wstring": 18,
}
_NESTED = 1
_BOUNDED_STRING = 21
_BOUNDED_WSTRING = 22
_ARRAY_OFFSET = 48
_BOUNDED_SEQUENCE_OFFSET = 96
_UNBOUNDED_SEQUENCE_OFFSET = 144

#: The member rosidl adds to a struct with no fields.
EMPTY_MEMBER: FieldSpec = ("structure_needs_at_least_one_member", (Nodetype.BASE, ("uint8", 0)))


def _field_type(desc: Any) -> dict[str, Any]:
    """Return the FieldType mapping of one rosbags field descriptor."""
    offset = 0
    capacity = 0
    inner = desc
    if desc[0] == Nodetype.ARRAY:
        inner, capacity = desc[1]
        offset = _ARRAY_OFFSET
    elif desc[0] == Nodetype.SEQUENCE:
        inner, capacity = desc[1]
        offset = _BOUNDED_SEQUENCE_OFFSET if capacity else _UNBOUNDED_SEQUENCE_OFFSET
    string_capacity = 0
    nested = ""
    if inner[0] == Nodetype.NAME:
        type_id = _NESTED
        nested = inner[1]
    else:
        base, bound = inner[1]
        if base in ("string", "wstring") and bound:
            type_id = _BOUNDED_STRING if base == "string" else _BOUNDED_WSTRING
            string_capacity = bound
        else:
            type_id = _BASE_TYPE_IDS[base]
    return {
        "type_id": type_id + offset,
        "capacity": capacity,
        "string_capacity": string_capacity,
        "nested_type_name": nested,
    }


def individual_description(name: str, fields: Sequence[FieldSpec]) -> dict[str, Any]:
    """Return the IndividualTypeDescription of one struct, without default values."""
    return {
        "type_name": name,
        "fields": [
            {"name": fname, "type": _field_type(desc)} for fname, desc in (fields or [EMPTY_MEMBER])
        ],
    }


def type_description(name: str, fields_of: Callable[[str], Sequence[FieldSpec]]) -> dict[str, Any]:
    """Return the TypeDescription of ``name``: itself plus every type it refers to, sorted."""
    main = individual_description(name, fields_of(name))
    seen: dict[str, dict[str, Any]] = {}
    queue = [f["type"]["nested_type_name"] for f in main["fields"]]
    while queue:
        ref = queue.pop()
        if not ref or ref in seen:
            continue
        seen[ref] = individual_description(ref, fields_of(ref))
        queue.extend(f["type"]["nested_type_name"] for f in seen[ref]["fields"])
    return {
        "type_description": main,
        "referenced_type_descriptions": [seen[ref] for ref in sorted(seen)],
    }


def rihs01(description: Mapping[str, Any]) -> str:
    """Return ``RIHS01_<sha256>`` of a TypeDescription, serialised as rosidl does."""
    text = json.dumps(description, ensure_ascii=True, separators=(", ", ": "), sort_keys=False)
    return "RIHS01_" + hashlib.sha256(text.encode("utf-8")).hexdigest()
