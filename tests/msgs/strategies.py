"""Hypothesis strategies that build random messages of any type from the store's field lists."""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import strategies as st
from rosbags.interfaces import Nodetype
from rosbags.typesys.base import normalize_fieldname

from ar4sim.msgs import TypeStore
from ar4sim.msgs.store import NUMPY_DTYPES
from ar4sim.msgs.values import INT_RANGES

MAX_ITEMS = 3


# YAML readers fold some control characters (NEL, for one) into spaces, as ros2 does too.
PRINTABLE = st.characters(blacklist_categories=("Cc", "Cs"))


def base_values(base: str, bound: int, printable: bool = False) -> st.SearchStrategy[Any]:
    if base in ("string", "wstring"):
        return (
            st.text(PRINTABLE, max_size=bound or 12) if printable else st.text(max_size=bound or 12)
        )
    if base == "bool":
        return st.booleans()
    if base == "float32":
        return st.floats(allow_nan=False, width=32)
    if base == "float64":
        return st.floats(allow_nan=False)
    low, high = INT_RANGES[base]
    return st.integers(low, high)


def field_values(store: TypeStore, desc: Any, printable: bool = False) -> st.SearchStrategy[Any]:
    node = desc[0]
    if node == Nodetype.BASE:
        return base_values(*desc[1], printable=printable)
    if node == Nodetype.NAME:
        return messages(store, desc[1], printable)
    (inner_node, inner), size = desc[1]
    item = field_values(store, (inner_node, inner), printable)
    if node == Nodetype.ARRAY:
        items = st.lists(item, min_size=size, max_size=size)
    else:
        items = st.lists(item, max_size=min(size, MAX_ITEMS) if size else MAX_ITEMS)
    if inner_node == Nodetype.BASE and inner[0] in NUMPY_DTYPES:
        dtype = NUMPY_DTYPES[inner[0]]
        return items.map(lambda values: np.array(values, dtype=dtype))
    return items


def messages(store: TypeStore, name: str, printable: bool = False) -> st.SearchStrategy[Any]:
    fields = store.fields(name)
    if not fields:
        return st.just(store.new(name))
    return st.fixed_dictionaries(
        {normalize_fieldname(f): field_values(store, d, printable) for f, d in fields}
    ).map(lambda values: store.new(name, **values))
