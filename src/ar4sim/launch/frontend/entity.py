"""The front-end's view of one markup element: a tag, attributes, children and a location.

XML and YAML files both become trees of `Entity`; a `parse(entity, parser)` classmethod reads
what it needs, and every read is recorded so that whatever nobody read can be reported as an
unknown attribute or tag, with the file and line it came from.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.utilities.truth import parse_truth


class Entity:
    """One element of a markup launch file: a tag, attributes, children, text and location."""

    def __init__(
        self,
        type_name: str,
        *,
        attributes: dict[str, Any],
        location: str,
        child_lists: dict[str, list[Entity]] | None = None,
        children: list[Entity] | None = None,
        text: str | None = None,
        attribute_locations: dict[str, str] | None = None,
    ) -> None:
        self.type_name = type_name
        self.location = location
        self.text = text
        self._attributes = attributes
        self._attribute_locations = attribute_locations or {}
        self._child_lists = child_lists or {}
        self._children = children or []
        self._asked: set[str] = set()
        self._read_attributes: set[str] = set()
        self._read_ids: set[int] = set()

    # -- attributes --------------------------------------------------------------------------
    def get_attr(
        self,
        name: str,
        *,
        data_type: type | None = str,
        optional: bool = False,
    ) -> Any:
        """Return attribute `name` converted to `data_type` (None: kept as written).

        A missing attribute returns None when `optional`, else raises naming the file and line.
        """
        self._asked.add(name)
        if name not in self._attributes:
            if optional:
                return None
            raise self.error(f"<{self.type_name}> needs the attribute '{name}'")
        self._read_attributes.add(name)
        value = self._attributes[name]
        if data_type is None:
            return value
        return self._convert(name, value, data_type)

    def has_attr(self, name: str) -> bool:
        """Return whether attribute `name` is present (counts as asked, not as read)."""
        self._asked.add(name)
        return name in self._attributes

    def _convert(self, name: str, value: Any, data_type: type) -> Any:
        converters: dict[type, Callable[[Any], Any]] = {
            str: lambda v: _as_text(v),
            bool: lambda v: v if isinstance(v, bool) else parse_truth(str(v), name),
            int: lambda v: int(v),
            float: lambda v: float(v),
        }
        if data_type not in converters:
            raise TypeError(f"unsupported attribute type {data_type!r}")
        try:
            return converters[data_type](value)
        except (TypeError, ValueError) as exc:
            raise self.error(
                f"attribute '{name}' of <{self.type_name}> must be a {data_type.__name__}, "
                f"got {value!r}"
            ) from exc

    # -- children ----------------------------------------------------------------------------
    def get_children(self, tag: str) -> list[Entity]:
        """Return the child elements named `tag` (XML child elements, YAML list under `tag`)."""
        self._asked.add(tag)
        found = list(self._child_lists.get(tag, []))
        self._read_ids.update(id(e) for e in found)
        return found

    @property
    def children(self) -> list[Entity]:
        """Return the nested actions of this element (XML children, YAML `children:` list)."""
        self._read_ids.update(id(e) for e in self._children)
        return list(self._children)

    def error(self, message: str) -> InvalidFrontendLaunchFileError:
        """Return an error for this element that names its file and line."""
        return InvalidFrontendLaunchFileError(f"{self.location}: {message}")

    def assert_entity_completely_parsed(self) -> None:
        """Raise naming the first attribute or child element that no parse read."""
        valid = ", ".join(sorted(self._asked)) or "(none)"
        for name in self._attributes:
            if name not in self._read_attributes:
                where = self._attribute_locations.get(name, self.location)
                raise InvalidFrontendLaunchFileError(
                    f"{where}: <{self.type_name}> has no attribute '{name}'; valid here: {valid}"
                )
        every = [*self._children, *(e for lst in self._child_lists.values() for e in lst)]
        for child in every:
            if id(child) not in self._read_ids:
                raise InvalidFrontendLaunchFileError(
                    f"{child.location}: <{child.type_name}> is not valid inside "
                    f"<{self.type_name}>; valid here: {valid}"
                )


def _as_text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):
        return ",".join(_as_text(v) for v in value)
    return str(value)
