"""XML elements that remember the line they start on, so that errors can point at it."""

from __future__ import annotations

import xml.parsers.expat
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from ar4sim.description.errors import (
    DescriptionFileError,
    MalformedDescriptionError,
    expected_found,
)


@dataclass
class XmlElement:
    """One element: its tag, attributes, text (stripped), children and 1-based start line."""

    tag: str
    attrib: dict[str, str]
    line: int
    source: str
    children: list[XmlElement] = field(default_factory=list)
    text: str = ""

    def find(self, tag: str) -> XmlElement | None:
        """Return the first child named `tag`, or None."""
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag: str) -> list[XmlElement]:
        """Return every child named `tag`, in document order."""
        return [c for c in self.children if c.tag == tag]

    def iter(self) -> Iterator[XmlElement]:
        """Yield this element and all its descendants, depth first."""
        yield self
        for child in self.children:
            yield from child.iter()

    def get(self, name: str, default: str | None = None) -> str | None:
        """Return attribute `name`, or `default` when absent."""
        return self.attrib.get(name, default)

    def require(self, name: str) -> str:
        """Return attribute `name`; raise MalformedDescriptionError naming the element if absent."""
        value = self.attrib.get(name)
        if value is None:
            raise MalformedDescriptionError(
                expected_found(f"<{self.tag}>", f"attribute '{name}'", "none"),
                self.source,
                self.line,
            )
        return value

    def floats(self, name: str, count: int, default: str | None = None) -> tuple[float, ...]:
        """Return attribute `name` read as `count` numbers separated by spaces."""
        text = self.get(name, default)
        if text is None:
            text = self.require(name)
        parts = text.split()
        try:
            values = tuple(float(p) for p in parts)
        except ValueError:
            values = ()
        if len(values) != count:
            raise MalformedDescriptionError(
                expected_found(f"<{self.tag} {name}>", f"{count} numbers", repr(text)),
                self.source,
                self.line,
            )
        return values

    def number(self, name: str, default: float | None = None) -> float:
        """Return attribute `name` read as one number; `default` when absent (if given)."""
        if name not in self.attrib and default is not None:
            return default
        return self.floats(name, 1)[0]


def read_xml_tree(text: str, source: str = "<string>") -> XmlElement | None:
    """Return the root XmlElement of `text` (None if it has none); ExpatError if not well-formed.

    Each layer that reads XML wraps the ExpatError, which carries the line, in its own exception.
    """
    parser = xml.parsers.expat.ParserCreate()
    stack: list[XmlElement] = []
    roots: list[XmlElement] = []
    texts: list[list[str]] = []

    def start(tag: str, attrib: dict[str, str]) -> None:
        element = XmlElement(tag, dict(attrib), parser.CurrentLineNumber, source)
        if stack:
            stack[-1].children.append(element)
        else:
            roots.append(element)
        stack.append(element)
        texts.append([])

    def end(tag: str) -> None:
        element = stack.pop()
        element.text = "".join(texts.pop()).strip()

    def data(chunk: str) -> None:
        if texts:
            texts[-1].append(chunk)

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = data
    parser.Parse(text, True)
    return roots[0] if roots else None


def parse_xml(text: str, source: str = "<string>") -> XmlElement:
    """Parse XML text into XmlElements; raise MalformedDescriptionError with the line if bad."""
    try:
        root = read_xml_tree(text, source)
    except xml.parsers.expat.ExpatError as exc:
        raise MalformedDescriptionError(
            f"not well-formed XML ({xml.parsers.expat.ErrorString(exc.code)}, column "
            f"{exc.offset + 1})",
            source,
            exc.lineno,
        ) from exc
    if root is None:
        raise MalformedDescriptionError("no root element", source)
    return root


def parse_root(text: str, source: str, tag: str) -> XmlElement:
    """Parse XML text whose root element must be `<tag>`; return that root."""
    root = parse_xml(text, source)
    if root.tag != tag:
        raise MalformedDescriptionError(
            expected_found("root element", f"<{tag}>", f"<{root.tag}>"), source, root.line
        )
    return root


def read_document(path: str | Path, kind: str) -> tuple[str, str]:
    """Return the text of the `kind` file ("URDF", "SRDF") at `path`, and its name for errors."""
    file = Path(path)
    try:
        return file.read_text(encoding="utf-8"), str(file)
    except OSError as exc:
        raise DescriptionFileError(
            f"cannot read the {kind} file ({exc.strerror or exc})", str(file)
        ) from exc
