"""Read a ROS 2 launch XML file into an Entity tree, keeping each element's line number."""

from __future__ import annotations

import xml.parsers.expat

from ar4sim.description.xml_document import XmlElement, read_xml_tree
from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend.entity import Entity


def load_xml(text: str, source: str) -> Entity:
    """Return the root Entity of XML `text`; `source` names it in errors ("file.xml")."""
    try:
        root = read_xml_tree(text, source)
    except xml.parsers.expat.ExpatError as exc:
        raise InvalidFrontendLaunchFileError(
            f"{source}:{exc.lineno}: not well-formed XML: {xml.parsers.expat.ErrorString(exc.code)}"
        ) from exc
    if root is None:
        raise InvalidFrontendLaunchFileError(f"{source}: no root element")
    return _to_entity(root, source)


def _to_entity(element: XmlElement, source: str) -> Entity:
    children = [_to_entity(child, source) for child in element.children]
    by_tag: dict[str, list[Entity]] = {}
    for child in children:
        by_tag.setdefault(child.type_name, []).append(child)
    return Entity(
        element.tag,
        attributes=element.attrib,
        location=f"{source}:{element.line}",
        child_lists=by_tag,
        children=children,
        text=element.text or None,
    )
