"""Message builders for tests: hypothesis strategies and deterministic filled samples."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
from hypothesis import strategies as st
from rosbags.interfaces import Nodetype
from rosbags.typesys.base import normalize_fieldname

from ar4sim.msgs import TypeStore
from ar4sim.msgs.store import NUMPY_DTYPES
from ar4sim.msgs.values import INT_RANGES

MAX_ITEMS = 3
# Below this nesting depth, sequences of messages stay empty so that examples stay small.
MAX_NESTED_DEPTH = 2

# YAML readers fold some control characters (NEL, for one) into spaces, as ros2 does too.
PRINTABLE = st.characters(blacklist_categories=("Cc", "Cs"))


def base_values(base: str, bound: int, printable: bool = False) -> st.SearchStrategy[Any]:
    if base in ("string", "wstring"):
        alphabet = PRINTABLE if printable else st.characters(blacklist_categories=("Cs",))
        return st.text(alphabet, max_size=bound or 12)
    if base == "bool":
        return st.booleans()
    if base == "float32":
        return st.floats(allow_nan=False, width=32)
    if base == "float64":
        return st.floats(allow_nan=False)
    low, high = INT_RANGES[base]
    return st.integers(low, high)


def field_values(
    store: TypeStore, desc: Any, printable: bool = False, depth: int = 0
) -> st.SearchStrategy[Any]:
    node = desc[0]
    if node == Nodetype.BASE:
        return base_values(*desc[1], printable=printable)
    if node == Nodetype.NAME:
        return messages(store, desc[1], printable, depth + 1)
    (inner_node, inner), size = desc[1]
    if inner_node == Nodetype.NAME and node == Nodetype.SEQUENCE and depth >= MAX_NESTED_DEPTH:
        return st.just([])
    item = field_values(store, (inner_node, inner), printable, depth)
    if node == Nodetype.ARRAY:
        items = st.lists(item, min_size=size, max_size=size)
    else:
        items = st.lists(item, max_size=min(size, MAX_ITEMS) if size else MAX_ITEMS)
    if inner_node == Nodetype.BASE and inner[0] in NUMPY_DTYPES:
        dtype = NUMPY_DTYPES[inner[0]]
        return items.map(lambda values: np.array(values, dtype=dtype))
    return items


def messages(
    store: TypeStore, name: str, printable: bool = False, depth: int = 0
) -> st.SearchStrategy[Any]:
    fields = store.fields(name)
    if not fields:
        return st.just(store.new(name))
    return st.fixed_dictionaries(
        {normalize_fieldname(f): field_values(store, d, printable, depth) for f, d in fields}
    ).map(lambda values: store.new(name, **values))


def filled(store: TypeStore, name: str) -> Any:
    """Return a message with every field set to a distinct non-default value, one item per list."""
    counter = itertools.count(1)

    def value(desc: Any) -> Any:
        node = desc[0]
        if node == Nodetype.BASE:
            base = desc[1][0]
            n = next(counter)
            if base in ("string", "wstring"):
                return f"s{n}"
            if base == "bool":
                return True
            if base.startswith("float"):
                return n + 0.5
            return n % (INT_RANGES[base][1] + 1)
        if node == Nodetype.NAME:
            return build(desc[1])
        (inner_node, inner), size = desc[1]
        items = [value((inner_node, inner)) for _ in range(size if node == Nodetype.ARRAY else 1)]
        if inner_node == Nodetype.BASE and inner[0] in NUMPY_DTYPES:
            return np.array(items, dtype=NUMPY_DTYPES[inner[0]])
        return items

    def build(type_name: str) -> Any:
        fields = store.fields(type_name)
        return store.new(type_name, **{normalize_fieldname(f): value(d) for f, d in fields})

    return build(name)
