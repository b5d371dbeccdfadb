"""The XML front-end (`launch_xml`): its Entity, its Parser, and reading a file with lines.

XML attributes are text, so `get_attr` coerces them to the type asked for (`launch_xml` does
the same): `"true"` is a bool, `"1.5"` a float, and `name-sep=","` next to `name` splits it
into a list. Each entity knows the file and line of its element, for errors.
"""

from __future__ import annotations

import xml.parsers.expat
from typing import Any

from ar4sim.description.xml_document import XmlElement, read_xml_tree
from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend.entity import Entity, ReadTracker
from ar4sim.launch.frontend.errors import AttributeTypeError
from ar4sim.launch.frontend.parser import Parser, read_source
from ar4sim.launch.frontend.type_utils import check_is_list_entity


class XmlEntity(Entity):
    """One XML element: attributes are text, nested elements are children."""

    def __init__(self, xml_element: XmlElement, *, parent: XmlEntity | None = None) -> None:
        self.__element = xml_element
        self.__parent = parent
        self.location = f"{xml_element.source}:{xml_element.line}"
        self.text = xml_element.text or None
        self.__read = ReadTracker(xml_element.tag, self.location)
        self.__children = [XmlEntity(child, parent=self) for child in xml_element.children]

    @property
    def type_name(self) -> str:
        """Return the element's tag."""
        return self.__element.tag

    @property
    def parent(self) -> XmlEntity | None:
        """Return the enclosing element, or None for the root."""
        return self.__parent

    @property
    def children(self) -> list[Entity]:
        """Return every nested element (which counts them all as read)."""
        self.__read.read_children.update(id(child) for child in self.__children)
        return list(self.__children)

    def get_attr(
        self,
        name: str,
        *,
        data_type: Any = str,
        optional: bool = False,
        can_be_str: bool = True,
    ) -> Any:
        """Return attribute `name` coerced to `data_type`; see `Entity.get_attr`."""
        from ar4sim.launch.utilities.type_utils import get_typed_value

        self.__read.asked.add(name)
        if check_is_list_entity(data_type):
            found = [child for child in self.__children if child.type_name == name]
            if not found:
                if optional:
                    return None
                raise self.__read.missing(name, data_type)
            self.__read.read_children.update(id(child) for child in found)
            return found
        value = self.__raw(name)
        if value is None:
            if optional:
                return None
            raise self.__read.missing(name, data_type)
        try:
            return get_typed_value(value, data_type, can_be_str=can_be_str)
        except (ValueError, TypeError) as exc:
            raise AttributeTypeError(
                f"{self.location}: attribute '{name}' of <{self.type_name}> is not a "
                f"{_type_name(data_type)}: {value!r} ({exc}) (Attribute '{name}' of Entity "
                f"'{self.type_name}' expected to be of type '{data_type}')"
            ) from exc

    def raw_attr(self, name: str, *, optional: bool = False) -> Any:
        """Return attribute `name` as written (split into a list by `name-sep`)."""
        self.__read.asked.add(name)
        value = self.__raw(name)
        if value is None and not optional:
            raise self.__read.missing(name, str)
        return value

    def __raw(self, name: str) -> str | list[str] | None:
        attributes = self.__element.attrib
        if name not in attributes:
            return None
        self.__read.read_names.add(name)
        separator = attributes.get(f"{name}-sep")
        if separator is None:
            return attributes[name]
        self.__read.read_names.add(f"{name}-sep")
        return attributes[name].split(separator)

    def assert_entity_completely_parsed(self) -> None:
        """Raise (a ValueError) naming the first nested element or attribute nobody read."""
        for child in self.__children:
            if id(child) not in self.__read.read_children:
                raise self.__read.unread_child(child.type_name, child.location)
        for name in self.__element.attrib:
            if name not in self.__read.read_names:
                raise self.__read.unread_attribute(name, self.location)


def _type_name(data_type: Any) -> str:
    if data_type is None:
        return "value YAML can read"
    return str(getattr(data_type, "__name__", data_type))


class XmlParser(Parser):
    """The XML front-end: `*.launch.xml`, `*.xml` and `*.launch` files."""

    @classmethod
    def load(cls, file: Any) -> tuple[Entity, Parser]:
        """Return (root entity, parser) for an XML file given as a path or an open file."""
        text, source = read_source(file)
        return load_xml(text, source), cls()

    @classmethod
    def get_file_extensions(cls) -> set[str]:
        """Return the file extensions of XML launch files."""
        return {"launch.xml", "xml", "launch"}


def load_xml(text: str, source: str) -> XmlEntity:
    """Return the root entity of XML `text`; `source` names it in errors ("file.xml")."""
    try:
        root = read_xml_tree(text, source)
    except xml.parsers.expat.ExpatError as exc:
        raise InvalidFrontendLaunchFileError(
            f"{source}:{exc.lineno}: not well-formed XML: {xml.parsers.expat.ErrorString(exc.code)}"
        ) from exc
    if root is None:
        raise InvalidFrontendLaunchFileError(f"{source}: no root element")
    return XmlEntity(root)
