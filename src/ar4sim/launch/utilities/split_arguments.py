"""Split markup text such as `cmd="a $(var b) c"` into arguments at its spaces."""

from __future__ import annotations

from ar4sim.launch.substitution import Substitution


def split_arguments(subs: list[Substitution]) -> list[list[Substitution]]:
    """Return one list of substitutions per argument, split at spaces of the plain text parts.

    A substitution's own result is never split: `$(var x)` is part of one argument.
    """
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    args: list[list[Substitution]] = [[]]
    for sub in subs:
        if isinstance(sub, TextSubstitution):
            pieces = sub.text.split()
            if sub.text[:1].isspace():
                args.append([])
            for i, piece in enumerate(pieces):
                if i > 0:
                    args.append([])
                args[-1].append(TextSubstitution(text=piece))
            if sub.text[-1:].isspace():
                args.append([])
        else:
            args[-1].append(sub)
    return [arg for arg in args if arg]
