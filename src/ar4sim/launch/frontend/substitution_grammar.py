"""Parse text with `$(name arg …)` substitutions into a list of Substitution objects.

An argument is a run of bare characters, a quoted string ('…' or "…", which may itself hold
substitutions) or a nested `$(…)`, or any concatenation of those; arguments are separated by
whitespace. Literal text outside `$(…)` is kept as it is.
"""

from __future__ import annotations

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend.registry import FrontendRegistry
from ar4sim.launch.substitution import Substitution


class _Reader:
    """A cursor over the text being parsed, which knows where it came from for errors."""

    def __init__(self, text: str, registry: FrontendRegistry, location: str) -> None:
        self.text = text
        self.pos = 0
        self.registry = registry
        self.location = location

    def error(self, message: str) -> InvalidFrontendLaunchFileError:
        return InvalidFrontendLaunchFileError(
            f"{self.location}: {message} in {self.text!r} (at character {self.pos})"
        )

    def at(self, token: str) -> bool:
        return self.text.startswith(token, self.pos)


def parse_substitution_text(
    text: str, registry: FrontendRegistry, location: str = "<text>"
) -> list[Substitution]:
    """Return the substitutions `text` spells; raise naming `location` on a syntax error."""
    reader = _Reader(text, registry, location)
    parts = _parse_sequence(reader, stop="")
    if reader.pos != len(text):
        raise reader.error("unexpected ')'")
    return _merge_text(parts)


def _parse_sequence(reader: _Reader, stop: str) -> list[Substitution]:
    """Parse literal text and `$(…)` until a character in `stop` (not consumed) or the end."""
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    parts: list[Substitution] = []
    literal: list[str] = []
    while reader.pos < len(reader.text):
        if reader.at("$("):
            if literal:
                parts.append(TextSubstitution(text="".join(literal)))
                literal = []
            parts.append(_parse_call(reader))
            continue
        char = reader.text[reader.pos]
        if char in stop:
            break
        literal.append(char)
        reader.pos += 1
    if literal:
        parts.append(TextSubstitution(text="".join(literal)))
    return parts


def _parse_call(reader: _Reader) -> Substitution:
    start = reader.pos
    reader.pos += 2
    name_start = reader.pos
    while reader.pos < len(reader.text) and (
        reader.text[reader.pos].isalnum() or reader.text[reader.pos] in "-_"
    ):
        reader.pos += 1
    name = reader.text[name_start : reader.pos]
    if not name:
        raise reader.error("'$(' must be followed by a substitution name")
    args: list[list[Substitution]] = []
    while True:
        while reader.pos < len(reader.text) and reader.text[reader.pos].isspace():
            reader.pos += 1
        if reader.pos >= len(reader.text):
            reader.pos = start
            raise reader.error(f"'$({name}' is never closed with ')'")
        if reader.at(")"):
            reader.pos += 1
            break
        args.append(_merge_text(_parse_argument(reader)))
    cls = reader.registry.substitution_class(name)
    if cls is None:
        known = ", ".join(sorted(reader.registry.substitutions))
        raise InvalidFrontendLaunchFileError(
            f"{reader.location}: unknown substitution '$({name})'; known: {known}"
        )
    try:
        result: Substitution = cls.parse(args)  # type: ignore[attr-defined]
    except ValueError as exc:
        raise InvalidFrontendLaunchFileError(f"{reader.location}: {exc}") from exc
    return result


def _parse_argument(reader: _Reader) -> list[Substitution]:
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    parts: list[Substitution] = []
    while reader.pos < len(reader.text):
        char = reader.text[reader.pos]
        if char.isspace() or char == ")":
            break
        if char in "'\"":
            reader.pos += 1
            parts.extend(_parse_sequence(reader, stop=char))
            if reader.pos >= len(reader.text):
                raise reader.error(f"quote {char} is never closed")
            reader.pos += 1
            continue
        if reader.at("$("):
            parts.append(_parse_call(reader))
            continue
        start = reader.pos
        while reader.pos < len(reader.text):
            c = reader.text[reader.pos]
            if c.isspace() or c in ")'\"" or reader.at("$("):
                break
            reader.pos += 1
        parts.append(TextSubstitution(text=reader.text[start : reader.pos]))
    return parts


def _merge_text(parts: list[Substitution]) -> list[Substitution]:
    """Join neighbouring text pieces, so that 'a' 'b' reads as one 'ab'."""
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    merged: list[Substitution] = []
    for part in parts:
        if (
            merged
            and isinstance(part, TextSubstitution)
            and isinstance(merged[-1], TextSubstitution)
        ):
            merged[-1] = TextSubstitution(text=merged[-1].text + part.text)
        else:
            merged.append(part)
    return merged
