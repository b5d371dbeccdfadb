"""Read a ROS 2 launch XML file into an Entity tree, keeping each element's line number."""

from __future__ import annotations

import xml.parsers.expat
from dataclasses import dataclass, field

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend.entity import Entity


@dataclass
class _Element:
    tag: str
    attributes: dict[str, str]
    line: int
    children: list[_Element] = field(default_factory=list)
    text: list[str] = field(default_factory=list)


def load_xml(text: str, source: str) -> Entity:
    """Return the root Entity of XML `text`; `source` names it in errors ("file.xml")."""
    parser = xml.parsers.expat.ParserCreate()
    stack: list[_Element] = []
    roots: list[_Element] = []

    def start(tag: str, attributes: dict[str, str]) -> None:
        element = _Element(tag, dict(attributes), parser.CurrentLineNumber)
        (stack[-1].children if stack else roots).append(element)
        stack.append(element)

    def end(_tag: str) -> None:
        stack.pop()

    def chars(data: str) -> None:
        if stack:
            stack[-1].text.append(data)

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = chars
    try:
        parser.Parse(text, True)
    except xml.parsers.expat.ExpatError as exc:
        raise InvalidFrontendLaunchFileError(
            f"{source}:{exc.lineno}: not well-formed XML: {xml.parsers.expat.ErrorString(exc.code)}"
        ) from exc
    return _to_entity(roots[0], source)


def _to_entity(element: _Element, source: str) -> Entity:
    children = [_to_entity(child, source) for child in element.children]
    by_tag: dict[str, list[Entity]] = {}
    for child in children:
        by_tag.setdefault(child.type_name, []).append(child)
    text = "".join(element.text).strip()
    return Entity(
        element.tag,
        attributes=element.attributes,
        location=f"{source}:{element.line}",
        child_lists=by_tag,
        children=children,
        text=text or None,
    )
