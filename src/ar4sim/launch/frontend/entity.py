"""The front-end's view of one markup element: a tag, attributes, children and a location.

XML and YAML files both become trees of `Entity` (`XmlEntity`, `YamlEntity`); a
`parse(entity, parser)` classmethod reads what it needs, and every read is recorded so that
whatever nobody read can be reported as an unknown attribute or tag, with its file and line.
The API is ROS 2's (`type_name`, `parent`, `children`, `get_attr`,
`assert_entity_completely_parsed`); `location`, `text`, `get_children` and `error` are
ar4sim's additions for parse methods that report where a mistake is.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

from ar4sim.launch.frontend.errors import MissingAttributeError, UnparsedContentError

if TYPE_CHECKING:
    from ar4sim.launch.errors import InvalidFrontendLaunchFileError


class Entity:
    """One element of a markup launch file; the front-ends subclass it."""

    #: Where the element starts: "file:line".
    location: str = "<entity>"
    #: The element's own text (XML), or None.
    text: str | None = None

    @property
    def type_name(self) -> str:
        """Return the element's tag."""
        raise NotImplementedError()

    @property
    def parent(self) -> Entity | None:
        """Return the enclosing element, or None for the root."""
        raise NotImplementedError()

    @property
    def children(self) -> list[Entity]:
        """Return the nested elements (XML children, YAML `children:` list)."""
        raise NotImplementedError()

    def get_attr(
        self,
        name: str,
        *,
        data_type: Any = str,
        optional: bool = False,
        can_be_str: bool = True,
    ) -> Any:
        """Return attribute `name` as `data_type` (`List[Entity]`: the nested elements `name`).

        `data_type=None` keeps the value as the markup gives it, read with YAML rules in XML.
        A missing attribute is None when `optional`, else an AttributeError.
        """
        raise NotImplementedError()

    def assert_entity_completely_parsed(self) -> None:
        """Raise (a ValueError) naming the first attribute or nested element nobody read."""
        raise NotImplementedError()

    # -- ar4sim's helpers ----------------------------------------------------------------------
    def get_children(self, tag: str) -> list[Entity]:
        """Return the nested elements named `tag` (empty when there are none)."""
        found = self.get_attr(tag, data_type=list[Entity], optional=True)
        return cast("list[Entity]", found or [])

    def raw_attr(self, name: str, *, optional: bool = False) -> Any:
        """Return attribute `name` as the markup gives it: text in XML, the value in YAML."""
        raise NotImplementedError()

    def error(self, message: str) -> InvalidFrontendLaunchFileError:
        """Return an error for this element that names its file and line."""
        from ar4sim.launch.errors import InvalidFrontendLaunchFileError

        return InvalidFrontendLaunchFileError(f"{self.location}: {message}")


class ReadTracker:
    """Records which attributes and nested elements of one element a parse has read."""

    def __init__(self, type_name: str, location: str) -> None:
        self.type_name = type_name
        self.location = location
        self.asked: set[str] = set()
        self.read_names: set[str] = set()
        self.read_children: set[int] = set()

    def missing(self, name: str, data_type: Any) -> MissingAttributeError:
        """Return the error for a required attribute `name` that is absent."""
        return MissingAttributeError(
            f"{self.location}: <{self.type_name}> needs the attribute '{name}' "
            f"(Attribute '{name}' of type '{data_type}' not found in Entity '{self.type_name}')"
        )

    def unread_attribute(self, name: str, where: str) -> UnparsedContentError:
        """Return the error for attribute `name` that no parse read."""
        return UnparsedContentError(
            f"{where}: <{self.type_name}> has no attribute '{name}' (Unexpected attribute(s) "
            f"found in `{self.type_name}`: {{'{name}'}}); valid here: {self.valid()}"
        )

    def unread_child(self, tag: str, where: str) -> UnparsedContentError:
        """Return the error for a nested element `tag` that no parse read."""
        return UnparsedContentError(
            f"{where}: <{tag}> is not valid inside <{self.type_name}> (Unexpected nested "
            f"tag(s) found in `{self.type_name}`: {{'{tag}'}}); valid here: {self.valid()}"
        )

    def valid(self) -> str:
        """Return the names a parse asked for, which are the ones valid here."""
        return ", ".join(sorted(self.asked)) or "(none)"
