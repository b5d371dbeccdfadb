"""Check an argument's type up front, with an error that names the argument and its caller."""

from __future__ import annotations

import inspect
from collections.abc import Iterable
from typing import Any


def _type_error(what: str, name: str, expected: str, got: Any) -> TypeError:
    return TypeError(
        f"{what}xpected '{name}' to be one of [{expected}], but got '{got!r}' of type '{type(got)}'"
    )


def ensure_argument_type(
    argument: Any,
    types: type | Iterable[type],
    argument_name: str,
    caller: str | None = None,
) -> None:
    """Raise TypeError unless `argument` is an instance of (a subclass of) one of `types`.

    The message names `argument_name`, the types that were valid, and `caller` when given.
    """
    own = "'ensure_argument_type()' e"
    if not isinstance(types, (type, Iterable)):
        raise _type_error(own, "types", "type, collections.abc.Iterable of type", types)
    if not isinstance(argument_name, str):
        raise _type_error(own, "argument_name", "str", argument_name)
    if caller is not None and not isinstance(caller, str):
        raise _type_error(own, "caller", "str, None", caller)
    candidates = [types] if isinstance(types, type) else list(types)

    def matches(candidate: Any) -> bool:
        # typing generics (List[int]) are not classes; isinstance alone decides for them
        if inspect.isclass(candidate) and issubclass(type(argument), candidate):
            return True
        try:
            return isinstance(argument, candidate)
        except TypeError:
            return False

    if not any(matches(candidate) for candidate in candidates):
        raise _type_error(
            "E" if caller is None else f"'{caller}' e",
            argument_name,
            ", ".join(str(candidate) for candidate in candidates),
            argument,
        )
