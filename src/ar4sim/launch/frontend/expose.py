"""Decorators that give a class a tag in the markup front-ends (XML, YAML).

A decorator only marks the class; `frontend.registry` collects the marked classes of the known
modules into an immutable table, so no module-level table is ever mutated.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T", bound=type)

ACTION_TAG = "_frontend_action_tag"
SUBSTITUTION_TAG = "_frontend_substitution_tag"


def normalize_tag(tag: str) -> str:
    """Return `tag` with dashes as underscores: `push-ros-namespace` is `push_ros_namespace`."""
    return tag.replace("-", "_")


def _mark(attr: str, name: str) -> Callable[[T], T]:
    def decorator(cls: T) -> T:
        if "parse" not in vars(cls):
            raise TypeError(f"{cls.__name__} is exposed as '{name}' but defines no parse()")
        setattr(cls, attr, normalize_tag(name))
        return cls

    return decorator


def expose_action(name: str) -> Callable[[T], T]:
    """Mark an Action class as the one the front-end tag `name` builds (via its `parse`)."""
    return _mark(ACTION_TAG, name)


def expose_substitution(name: str) -> Callable[[T], T]:
    """Mark a Substitution class as the one `$(name …)` builds (via its `parse`)."""
    return _mark(SUBSTITUTION_TAG, name)
