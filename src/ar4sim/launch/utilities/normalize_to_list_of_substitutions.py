"""Turn text, a substitution, or a mix of both into a list of substitutions."""

from __future__ import annotations

from collections.abc import Iterable

from ar4sim.launch.substitution import Substitution


def normalize_to_list_of_substitutions(
    subs: str | Substitution | Iterable[str | Substitution],
) -> list[Substitution]:
    """Return `subs` as a list of substitutions; plain strings become TextSubstitution."""
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    if isinstance(subs, str):
        return [TextSubstitution(text=subs)]
    if isinstance(subs, Substitution):
        return [subs]
    result: list[Substitution] = []
    for item in subs:
        if isinstance(item, str):
            result.append(TextSubstitution(text=item))
        elif isinstance(item, Substitution):
            result.append(item)
        elif isinstance(item, Iterable):
            result.extend(normalize_to_list_of_substitutions(item))
        else:
            raise TypeError(f"expected text or a Substitution, got {type(item).__name__}: {item!r}")
    return result


def describe_substitutions(subs: Iterable[Substitution]) -> str:
    """Return the descriptions of `subs` joined with ' + ', the way ros2 launch shows them."""
    return " + ".join(sub.describe() for sub in subs)
