"""Split markup text such as `cmd="a $(var b) 'c d'"` into arguments, the way a shell would."""

from __future__ import annotations

from ar4sim.launch.substitution import Substitution


def split_arguments(subs: list[Substitution]) -> list[list[Substitution]]:
    """Return one list of substitutions per argument.

    Plain text splits at whitespace outside quotes ('…' or "…"), and the quotes are dropped;
    a substitution's own result is never split: `$(var x)` is part of one argument.
    """
    from ar4sim.launch.substitutions.text_substitution import TextSubstitution

    args: list[list[Substitution]] = []
    current: list[Substitution] = []
    text: list[str] = []
    started = False  # an argument is open (even an empty quoted one)
    quote = ""

    def flush_text() -> None:
        if text:
            current.append(TextSubstitution(text="".join(text)))
            text.clear()

    for sub in subs:
        if not isinstance(sub, TextSubstitution):
            flush_text()
            current.append(sub)
            started = True
            continue
        for char in sub.text:
            if quote:
                if char == quote:
                    quote = ""
                else:
                    text.append(char)
            elif char in "'\"":
                quote = char
                started = True
            elif char.isspace():
                if started:
                    flush_text()
                    args.append(current)
                    current = []
                    started = False
            else:
                text.append(char)
                started = True
    if started:
        flush_text()
        args.append(current)
    return args
