"""How an event handler's response (entities or a callable) becomes the entities to visit."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

Entities = LaunchDescriptionEntity | Iterable[LaunchDescriptionEntity]
Response = Entities | Callable[[Any, Any], Any] | None
"""Entities, or a function (event, context) -> entities | None."""


def as_entities(value: Any) -> list[LaunchDescriptionEntity]:
    """Return what an event handler gave back (None, one entity, or several) as a list.

    Raise TypeError naming the offending item when something else came back, so that a launch
    file's mistake is reported where it happened rather than deep in the launch service.
    """
    if value is None:
        return []
    if isinstance(value, LaunchDescriptionEntity):
        return [value]
    if isinstance(value, Iterable) and not isinstance(value, str | bytes):
        items = list(value)
        for item in items:
            if not isinstance(item, LaunchDescriptionEntity):
                raise TypeError(
                    "an event handler must return None, a LaunchDescriptionEntity or an iterable "
                    f"of them; one item was {type(item).__name__}"
                )
        return items
    raise TypeError(
        "an event handler must return None, a LaunchDescriptionEntity or an iterable of them, "
        f"got {type(value).__name__}"
    )


def describe_response(response: Response) -> list[LaunchDescriptionEntity]:
    """Return the entities of a fixed response, for introspection (a callable shows none)."""
    if response is None or callable(response):
        return []
    if isinstance(response, LaunchDescriptionEntity):
        return [response]
    return list(response)
