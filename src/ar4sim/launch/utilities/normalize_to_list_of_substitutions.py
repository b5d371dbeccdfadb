"""Turn text, a substitution, or a sequence of both into a list of substitutions."""

from __future__ import annotations

from collections.abc import Iterable

from ar4sim.launch.substitution import Substitution


def normalize_to_list_of_substitutions(
    subs: str | Substitution | Iterable[str | Substitution],
) -> list[Substitution]:
    """Return `subs` as a list of substitutions; plain strings become TextSubstitution.

    A sequence holds text and substitutions only, as in ROS 2: a nested list is refused, since
    it would be ambiguous whether its parts join into one value or stay apart.
    """
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    if isinstance(subs, str):
        return [TextSubstitution(text=subs)]
    if isinstance(subs, Substitution):
        return [subs]
    if not isinstance(subs, Iterable):
        raise TypeError(
            f"expected text, a Substitution or a sequence of them, "
            f"got {type(subs).__name__}: {subs!r}"
        )
    result: list[Substitution] = []
    for item in subs:
        if isinstance(item, str):
            result.append(TextSubstitution(text=item))
        elif isinstance(item, Substitution):
            result.append(item)
        else:
            raise TypeError(
                f"expected each item to be text or a Substitution, "
                f"got {type(item).__name__}: {item!r}"
            )
    return result


def describe_substitutions(subs: Iterable[Substitution]) -> str:
    """Return the descriptions of `subs` joined with ' + ', the way ros2 launch shows them."""
    return " + ".join(sub.describe() for sub in subs)
