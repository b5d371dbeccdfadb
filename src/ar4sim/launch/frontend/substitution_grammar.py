r"""Read text with `$(name arg …)` substitutions into a list of Substitution objects.

The grammar is ROS 2's (launch/frontend/grammar.lark), read by hand:
- outside `$(…)` everything is literal text, quotes included;
- inside, arguments are separated by spaces; an argument is a run of bare characters and
  nested `$(…)`, or a quoted string ('…' or "…") that may itself hold substitutions;
- inside a quoted string, a nested substitution's arguments cannot be quoted again, and the
  other quote character is an ordinary one there: "$(x 'a')" passes `'a'` with its quotes;
- a backslash makes the next character literal everywhere (`\$(` is text, `\)` in an argument).
"""

from __future__ import annotations

from collections.abc import Callable

from ar4sim.launch.frontend.errors import SubstitutionSyntaxError, UnknownEntityError
from ar4sim.launch.substitution import Substitution

QUOTES = "'\""

#: Builds the substitution `$(name args…)`: (name, [argument, …]) → Substitution.
Instantiate = Callable[[str, list[list[Substitution]]], Substitution]


class _Reader:
    """A cursor over the text being parsed."""

    def __init__(self, text: str, instantiate: Instantiate) -> None:
        self.text = text
        self.pos = 0
        self.instantiate = instantiate

    def error(self, message: str, at: int | None = None) -> SubstitutionSyntaxError:
        where = self.pos if at is None else at
        return SubstitutionSyntaxError(f"{message} in {self.text!r} (at character {where})")

    def at_call(self) -> bool:
        return self.text.startswith("$(", self.pos)

    def peek(self) -> str:
        return self.text[self.pos] if self.pos < len(self.text) else ""


def parse_text(text: str, instantiate: Instantiate) -> list[Substitution]:
    """Return the substitutions `text` spells (one empty text for empty `text`)."""
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    if not text:
        return [TextSubstitution(text="")]
    reader = _Reader(text, instantiate)
    parts = _read_run(reader, closing="", quote=None)
    return parts


def _read_run(reader: _Reader, closing: str, quote: str | None) -> list[Substitution]:
    """Read literal text and `$(…)` until the character `closing` (not consumed) or the end."""
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    parts: list[Substitution] = []
    literal: list[str] = []
    while reader.pos < len(reader.text):
        char = reader.peek()
        if reader.at_call():
            if literal:
                parts.append(TextSubstitution(text="".join(literal)))
                literal = []
            parts.append(_read_call(reader, quote))
            continue
        if closing and char == closing:
            break
        if char == "\\" and reader.pos + 1 < len(reader.text):
            literal.append(reader.text[reader.pos + 1])
            reader.pos += 2
            continue
        literal.append(char)
        reader.pos += 1
    if literal:
        parts.append(TextSubstitution(text="".join(literal)))
    return parts


def _skip_spaces(reader: _Reader) -> bool:
    start = reader.pos
    while reader.peek() and reader.peek().isspace():
        reader.pos += 1
    return reader.pos > start


def _read_call(reader: _Reader, quote: str | None) -> Substitution:
    """Read `$(name args…)` at the cursor; `quote` is the quoted string it sits in, if any."""
    start = reader.pos
    reader.pos += 2
    name_start = reader.pos
    if reader.peek().isalpha():
        while reader.peek() and (reader.peek().isalnum() or reader.peek() in "-_"):
            reader.pos += 1
    name = reader.text[name_start : reader.pos]
    if not name:
        raise reader.error("'$(' must be followed by a substitution name (a letter first)")
    args: list[list[Substitution]] = []
    while True:
        spaced = _skip_spaces(reader)
        char = reader.peek()
        if not char:
            raise reader.error(f"'$({name}' is never closed with ')'", at=start)
        if char == ")":
            reader.pos += 1
            break
        if not spaced:
            raise reader.error(f"'$({name}' needs a space before its arguments")
        args.append(_read_argument(reader, quote))
    try:
        return reader.instantiate(name, args)
    except UnknownEntityError:
        raise
    except (ValueError, TypeError) as exc:
        raise SubstitutionSyntaxError(f"$({name} …): {exc}") from exc


def _read_argument(reader: _Reader, quote: str | None) -> list[Substitution]:
    """Read one argument: bare characters, nested calls and (outside quotes) quoted strings."""
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    parts: list[Substitution] = []
    literal: list[str] = []

    def flush() -> None:
        if literal:
            parts.append(TextSubstitution(text="".join(literal)))
            literal.clear()

    while reader.pos < len(reader.text):
        char = reader.peek()
        if char.isspace() or char == ")":
            break
        if reader.at_call():
            flush()
            parts.append(_read_call(reader, quote))
            continue
        if char == "\\" and reader.pos + 1 < len(reader.text):
            literal.append(reader.text[reader.pos + 1])
            reader.pos += 2
            continue
        if char in QUOTES and quote is None:
            flush()
            opened = reader.pos
            reader.pos += 1
            quoted = _read_run(reader, closing=char, quote=char)
            if reader.peek() != char:
                raise reader.error(f"the quote {char} is never closed", at=opened)
            reader.pos += 1
            parts.extend(quoted or [TextSubstitution(text="")])
            continue
        if char == quote:
            raise reader.error(f"a {char} inside a {char}-quoted string must be escaped (\\{char})")
        if char == "(":
            raise reader.error("a '(' in an argument must be quoted or escaped (\\()")
        literal.append(char)
        reader.pos += 1
    flush()
    return _merge_text(parts) or [TextSubstitution(text="")]


def _merge_text(parts: list[Substitution]) -> list[Substitution]:
    """Join neighbouring text pieces, so that `a'b'` reads as one `ab`."""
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
