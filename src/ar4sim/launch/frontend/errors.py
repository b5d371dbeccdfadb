"""The errors of the markup front-ends, each also the built-in exception ROS 2 raises there.

ROS 2's front-end raises plain ValueError, AttributeError, TypeError or RuntimeError; code that
catches those must keep working, and ar4sim's own callers catch InvalidFrontendLaunchFileError.
So each error here is both, and its message names the file and line it came from.
"""

from __future__ import annotations

from ar4sim.launch.errors import InvalidFrontendLaunchFileError


class UnparsedContentError(InvalidFrontendLaunchFileError, ValueError):
    """An element has an attribute or a nested element that no parse read."""


class MissingAttributeError(InvalidFrontendLaunchFileError, AttributeError):
    """A required attribute (or list of nested elements) is absent."""


class AttributeTypeError(InvalidFrontendLaunchFileError, TypeError):
    """An attribute's value is not of (and cannot be read as) the type asked for."""


class UnknownEntityError(InvalidFrontendLaunchFileError, RuntimeError):
    """A tag or a `$(name)` that nothing is exposed under, or a root that is not <launch>."""


class SubstitutionSyntaxError(InvalidFrontendLaunchFileError, ValueError):
    """Text that does not follow the `$(name arg …)` grammar, or a substitution's bad arguments."""


class EntityParseError(InvalidFrontendLaunchFileError):
    """A tag's parse failed on a value it did not check (a bug there, or an odd value).

    Raised in place of the built-in error, with the element's file and line in front; each
    instance is also of that built-in type (see `entity_parse_error`), so `except TypeError`
    still catches what a parse raised as TypeError.
    """

    def __str__(self) -> str:
        # KeyError would quote its argument; the message is a sentence.
        return str(self.args[0]) if self.args else ""


# The built-in errors of a parse that met a value it did not expect, most specific first.
_BUILTIN_KINDS: tuple[type[Exception], ...] = (
    KeyError, IndexError, LookupError, ZeroDivisionError, OverflowError, ArithmeticError,
    TypeError, ValueError, AttributeError,
)  # fmt: skip
# EntityKeyError, EntityTypeError, …: one per kind, module attributes so that they pickle.
_DUAL_KINDS: dict[type[Exception], type[EntityParseError]] = {
    kind: type(f"Entity{kind.__name__}", (EntityParseError, kind), {"__module__": __name__})
    for kind in _BUILTIN_KINDS
}
globals().update({dual.__name__: dual for dual in _DUAL_KINDS.values()})


def entity_parse_error(exc: Exception, where: str) -> EntityParseError | None:
    """Return `exc` as an EntityParseError at `where` ("file:line: <tag>"), or None.

    None when `exc` is none of the built-in kinds above (a launch error, or a launch file's own
    exception class, which its callers may catch by name).
    """
    kind = next((k for k in _BUILTIN_KINDS if isinstance(exc, k)), None)
    if kind is None:
        return None
    return _DUAL_KINDS[kind](f"{where}: {type(exc).__name__}: {exc}")


def list_errors(errors: list[Exception]) -> str:
    """Return one ` - Type: message` item per error, a nested message's lines indented."""
    items = []
    for error in errors:
        text = str(error).replace("\n", "\n   ")
        items.append(f" - {type(error).__name__}: {text}")
    return "\n".join(items)
