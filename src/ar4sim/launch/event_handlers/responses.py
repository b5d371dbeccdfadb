"""How an event handler's response (entities or a callable) becomes the entities to visit."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext

Entities = LaunchDescriptionEntity | Iterable[LaunchDescriptionEntity]
Response = Entities | Callable[[Any, Any], Any] | None
"""Entities, or a function (event, context) -> entities | None."""


def respond(
    response: Response, event: Event, context: LaunchContext
) -> list[LaunchDescriptionEntity]:
    """Return the entities `response` yields for `event`, calling it if it is a function."""
    if response is None:
        return []
    if isinstance(response, LaunchDescriptionEntity):
        return [response]
    if callable(response):
        return respond(response(event, context), event, context)
    return list(response)


def describe_response(response: Response) -> list[LaunchDescriptionEntity]:
    """Return the entities of a fixed response, for introspection (a callable shows none)."""
    if response is None or callable(response):
        return []
    if isinstance(response, LaunchDescriptionEntity):
        return [response]
    return list(response)
