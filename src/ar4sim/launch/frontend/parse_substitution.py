"""Parse markup text into substitutions: `parse_substitution`, `parse_if_substitutions`.

The names are those of ROS 2's `launch.frontend.parse_substitution`; the grammar itself is in
`substitution_grammar`. Substitutions are looked up among those exposed with
`expose_substitution`, ar4sim's own included (imported here on first use).
"""

from __future__ import annotations

import functools
import importlib
import re
from typing import Any

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend.expose import instantiate_substitution
from ar4sim.launch.frontend.substitution_grammar import parse_text
from ar4sim.launch.substitution import Substitution

# The packages whose classes expose themselves to the front-ends when imported. `launch` does
# not import them eagerly (to stay cheap), so the front-end imports them before it looks.
BUILTIN_PACKAGES = (
    "ar4sim.launch.actions",
    "ar4sim.launch.substitutions",
    "ar4sim.launch.launch_ros.actions",
    "ar4sim.launch.launch_ros.substitutions",
)


@functools.cache
def import_builtins() -> None:
    """Import ar4sim's actions and substitutions, so that every shipped tag is exposed."""
    for package in BUILTIN_PACKAGES:
        importlib.import_module(package)


def replace_escaped_characters(data: str) -> str:
    """Return `data` with each backslash-escaped character in place of its escape."""
    return re.sub(r"\\(.)", r"\1", data)


def _instantiate(name: str, args: list[list[Substitution]]) -> Substitution:
    import_builtins()
    return instantiate_substitution(name, args)


def parse_substitution(string_value: str, location: str | None = None) -> list[Substitution]:
    """Return the substitutions `string_value` spells; `location` prefixes a syntax error."""
    if not isinstance(string_value, str):
        raise TypeError(
            f"parse_substitution wants text, got {type(string_value).__name__}: {string_value!r}"
        )
    try:
        return parse_text(string_value, _instantiate)
    except InvalidFrontendLaunchFileError as exc:
        if location is None:
            raise
        raise type(exc)(f"{location}: {exc}") from exc.__cause__


def parse_if_substitutions(value: Any) -> Any:
    """Return `value` with substitutions parsed, if it holds any.

    Text becomes a list of substitutions, unless it is plain text, which stays a `str`; other
    scalars stay as they are; a list has each item treated so. A list whose items end up of
    more than one type is a ValueError.
    """
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    kinds: set[type] = set()

    def one(item: Any) -> Any:
        if isinstance(item, str):
            parsed = parse_substitution(item)
            if len(parsed) == 1 and isinstance(parsed[0], TextSubstitution):
                kinds.add(str)
                return parsed[0].text
            return parsed
        kinds.add(type(item))
        return item

    result = [one(item) for item in value] if isinstance(value, list) else one(value)
    if len(kinds) > 1:
        raise ValueError(
            f"{value!r} gives a non-uniform list (items of {sorted(k.__name__ for k in kinds)})"
        )
    return result
