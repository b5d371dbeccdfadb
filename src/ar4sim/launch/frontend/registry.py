"""The table from markup tags to the classes that parse them, built from the decorated classes."""

from __future__ import annotations

import functools
import importlib
from collections.abc import Iterable, Mapping
from types import MappingProxyType

from ar4sim.launch.frontend.expose import ACTION_TAG, SUBSTITUTION_TAG, normalize_tag

# The packages whose exported classes may carry a front-end tag.
_EXPOSING_PACKAGES = (
    "ar4sim.launch.actions",
    "ar4sim.launch.substitutions",
    "ar4sim.launch.launch_ros.actions",
    "ar4sim.launch.launch_ros.substitutions",
)


class FrontendRegistry:
    """Immutable maps from tag to action class and from `$(name)` to substitution class."""

    def __init__(self, classes: Iterable[type]) -> None:
        actions: dict[str, type] = {}
        substitutions: dict[str, type] = {}
        for cls in classes:
            for attr, table in ((ACTION_TAG, actions), (SUBSTITUTION_TAG, substitutions)):
                tag = vars(cls).get(attr)
                if tag is None:
                    continue
                if tag in table and table[tag] is not cls:
                    raise ValueError(
                        f"front-end tag '{tag}' claimed by {table[tag].__name__} and {cls.__name__}"
                    )
                table[tag] = cls
        self.actions: Mapping[str, type] = MappingProxyType(actions)
        self.substitutions: Mapping[str, type] = MappingProxyType(substitutions)

    def action_class(self, tag: str) -> type | None:
        """Return the class for tag `tag` (dashes or underscores alike), or None."""
        return self.actions.get(normalize_tag(tag))

    def substitution_class(self, name: str) -> type | None:
        """Return the class for `$(name …)`, or None."""
        return self.substitutions.get(normalize_tag(name))

    def with_classes(self, classes: Iterable[type]) -> FrontendRegistry:
        """Return a new registry that also holds `classes` (a user's own actions)."""
        return FrontendRegistry([*self.actions.values(), *self.substitutions.values(), *classes])


@functools.cache
def default_registry() -> FrontendRegistry:
    """Return the registry of every tag ar4sim ships (built once, immutable)."""
    classes: list[type] = []
    for package in _EXPOSING_PACKAGES:
        module = importlib.import_module(package)
        classes.extend(v for v in vars(module).values() if isinstance(v, type))
    return FrontendRegistry(classes)
