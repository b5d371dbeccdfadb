"""Message makers: one generated function per message type that builds an instance in one call.

`TypeStore.new` is on every hot path (each joint state, transform and clock message). Walking a
type's field plan and matching keyword arguments each time costs several times the dataclass's
own construction, so the first `new` of a type compiles a function from its plan instead:

    def make(*, header=_MISSING, name=_MISSING, position=_MISSING, ...):
        return cls(header=d0() if header is _MISSING else header,
                   position=d2() if position is _MISSING else a2(position), ...)

where `dN` makes a field's default and `aN` checks a numeric array (the common case — a flat
numpy array of the right dtype and size — in line, anything else through the store's own
conversion). A maker raises `SlowPath` for whatever it does not handle (an unknown field, a
value that does not convert), and `new` then takes the planned path, which says what is wrong.
"""

from __future__ import annotations

import keyword
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from rosbags.interfaces import Nodetype

Maker = Callable[..., Any]
"""Called with a message's fields as keywords; returns the message."""


class SlowPath(Exception):
    """The maker cannot build this message; the store's checked path must."""


class _Missing:
    """The default of every maker keyword: the field was not given."""

    def __repr__(self) -> str:
        return "<missing>"


MISSING = _Missing()


def array_check(
    desc: Any, numpy_dtypes: Mapping[str, Any], convert: Callable[[Any, Any], Any]
) -> Callable[[Any], Any] | None:
    """Return the value check of a numeric array or sequence field, None for other fields."""
    if desc[0] not in (Nodetype.ARRAY, Nodetype.SEQUENCE):
        return None
    (inner_node, inner), size = desc[1]
    if inner_node != Nodetype.BASE or inner[0] not in numpy_dtypes:
        return None
    dtype = np.dtype(numpy_dtypes[inner[0]])
    fixed = size if desc[0] == Nodetype.ARRAY else -1
    bound = size if desc[0] == Nodetype.SEQUENCE and size else -1
    ndarray = np.ndarray

    def check(value: Any) -> Any:
        # A flat array of the right dtype and length passes as it is; anything else converts.
        if type(value) is ndarray and value.dtype == dtype and value.ndim == 1:
            n = value.shape[0]
            if (fixed < 0 or n == fixed) and (bound < 0 or n <= bound):
                return value
        try:
            return convert(desc, value)
        except (TypeError, ValueError) as exc:
            raise SlowPath from exc

    return check


def compile_maker(
    cls: type, fields: Sequence[tuple[str, bool, Any, Callable[[Any], Any] | None]],
    hidden: str,
) -> Maker | None:
    """Return a maker for `cls` from (key, fresh, default, check) per field, or None.

    `hidden` names the placeholder field of an empty message, which is set but never taken.
    None where a field name cannot be a keyword argument (the planned path handles those).
    """
    scope: dict[str, Any] = {"cls": cls, "MISSING": MISSING}
    params: list[str] = []
    values: list[str] = []
    for index, (key, fresh, default, check) in enumerate(fields):
        if not key.isidentifier() or keyword.iskeyword(key) or key in scope:
            return None
        scope[f"d{index}"] = default
        made = f"d{index}()" if fresh else f"d{index}"
        if key == hidden:
            values.append(f"{key}={made}")
            continue
        given = key
        if check is not None:
            scope[f"a{index}"] = check
            given = f"a{index}({key})"
        params.append(f"{key}=MISSING")
        values.append(f"{key}={made} if {key} is MISSING else {given}")
    signature = f"*, {', '.join(params)}" if params else ""
    body = ", ".join(values)
    source = f"def make({signature}):\n    return cls({body})\n"
    exec(compile(source, f"<maker of {getattr(cls, '__msgtype__', cls.__name__)}>", "exec"),
         scope)
    maker: Maker = scope["make"]
    return maker
