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


def list_errors(errors: list[Exception]) -> str:
    """Return one ` - Type: message` item per error, a nested message's lines indented."""
    items = []
    for error in errors:
        text = str(error).replace("\n", "\n   ")
        items.append(f" - {type(error).__name__}: {text}")
    return "\n".join(items)
