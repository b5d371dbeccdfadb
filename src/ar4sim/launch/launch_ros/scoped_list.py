"""Lists kept in a launch configuration that each scope extends without touching its parent's."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


def append_scoped(context: LaunchContext, key: str, item: Any) -> None:
    """Append `item` to the list in configuration `key`, as a new list.

    A scope push copies the configurations shallowly, so appending in place would leak the item
    into the enclosing scope; a new list leaves the enclosing scope's list as it was.
    """
    context.launch_configurations[key] = [*context.launch_configurations.get(key, []), item]
