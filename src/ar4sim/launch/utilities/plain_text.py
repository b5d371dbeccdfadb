"""Tell whether substitutions are plain text, known without evaluating anything."""

from __future__ import annotations

from collections.abc import Iterable

from ar4sim.launch.substitution import Substitution


def plain_text(subs: Iterable[Substitution] | None) -> str | None:
    """Return the text of `subs` when every one is a TextSubstitution, else None."""
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    if subs is None:
        return None
    texts = []
    for sub in subs:
        if not isinstance(sub, TextSubstitution):
            return None
        texts.append(sub.text)
    return "".join(texts)
