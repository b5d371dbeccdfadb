"""Interface definitions as ``ros2 interface show`` prints them: nested types expanded below.

The top-level text keeps its comments and blank lines; each nested type follows its field,
indented one tab per level, without comments or blank lines.
"""

from __future__ import annotations

import re
from collections.abc import Callable

_PRIMITIVES = frozenset(
    {
        "bool",
        "byte",
        "char",
        "float32",
        "float64",
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "string",
        "wstring",
    }
)
_FIELD = re.compile(
    r"^\s*(?P<type>[A-Za-z]\w*(?:/[A-Za-z]\w*){0,2})(?:<=\d+)?(?:\[[^\]]*\])?"
    r"\s+[A-Za-z]\w*(?P<rest>.*)$"
)
_SCHEMA_SEPARATOR = "=" * 80
_SEPARATOR = "---"


def nested_type(line: str, package: str) -> str | None:
    """Return the full message type a definition line's field has, or None for other lines."""
    match = _FIELD.match(line.split("#", 1)[0])
    if match is None or match["rest"].lstrip().startswith("="):
        return None
    spelt = match["type"]
    if spelt in _PRIMITIVES:
        return None
    parts = spelt.split("/")
    if len(parts) == 3:
        return spelt
    if len(parts) == 2:
        return f"{parts[0]}/msg/{parts[1]}"
    return f"{package}/msg/{spelt}"


def render_definition(
    name: str,
    text_of: Callable[[str], str],
    known: Callable[[str], bool],
) -> str:
    """Return the expanded definition of ``name``, reading each type's text with ``text_of``."""
    out: list[str] = []
    _render(text_of(name), name.split("/")[0], True, 0, text_of, known, out)
    return "\n".join(out) + "\n"


def _render(
    text: str,
    package: str,
    comments: bool,
    depth: int,
    text_of: Callable[[str], str],
    known: Callable[[str], bool],
    out: list[str],
) -> None:
    """Append the lines of one definition and, after each nested field, the nested type."""
    indent = "\t" * depth
    lines = text.splitlines()
    # A file's final newline is not a blank line of the definition.
    while lines and not lines[-1].strip() and not comments:
        lines.pop()
    for raw in lines:
        line = raw.rstrip()
        stripped = line.strip()
        if not comments:
            if not stripped or stripped.startswith("#"):
                continue
            if "#" in line and stripped != _SEPARATOR:
                line = line.split("#", 1)[0].strip()
        out.append(indent + line if line else "")
        nested = nested_type(line, package)
        if nested is not None and known(nested):
            _render(text_of(nested), nested.split("/")[0], False, depth + 1, text_of, known, out)


def render_schema(
    name: str,
    text_of: Callable[[str], str],
    known: Callable[[str], bool],
) -> str:
    """Return the ``ros2msg`` text of ``name``: its definition, then every type it uses once."""
    order: list[str] = []
    pending = [name]
    while pending:
        current = pending.pop(0)
        if current in order:
            continue
        order.append(current)
        package = current.split("/")[0]
        for line in text_of(current).splitlines():
            nested = nested_type(line, package)
            if nested is not None and known(nested) and nested not in order:
                pending.append(nested)
    parts = [text_of(order[0]).rstrip("\n")]
    for dependency in order[1:]:
        parts.append(
            f"{_SCHEMA_SEPARATOR}\nMSG: {dependency}\n{text_of(dependency).rstrip(chr(10))}"
        )
    return "\n".join(parts) + "\n"
