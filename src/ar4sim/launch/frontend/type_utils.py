"""Front-end type helpers: `List[Entity]` as a data type, and the names markup uses for types."""

from __future__ import annotations

from typing import Any, List  # noqa: UP035 - the typing forms are what ROS 2 compares with

from ar4sim.launch.frontend.entity import Entity
from ar4sim.launch.utilities.type_utils import is_typing_list


def check_is_list_entity(data_type: Any) -> bool:
    """Return True when `data_type` is `List[Entity]` (or of an Entity subclass)."""
    if not is_typing_list(data_type):
        return False
    args: tuple[Any, ...] = getattr(data_type, "__args__", None) or ()
    return bool(args) and isinstance(args[0], type) and issubclass(args[0], Entity)


_IDENTIFIERS: dict[str, Any] = {
    "str": str,
    "bool": bool,
    "float": float,
    "int": int,
    "list_of_str": List[str],  # noqa: UP006
    "list_of_bool": List[bool],  # noqa: UP006
    "list_of_float": List[float],  # noqa: UP006
    "list_of_int": List[int],  # noqa: UP006
    "yaml": None,
}


def get_data_type_from_identifier(type_identifier: str) -> Any:
    """Return the data type a markup `type="…"` names (`yaml`: None, read with YAML rules)."""
    if type_identifier not in _IDENTIFIERS:
        raise ValueError(
            f"Got invalid type identifier '{type_identifier}'; valid: {', '.join(_IDENTIFIERS)}"
        )
    return _IDENTIFIERS[type_identifier]
