"""A matcher on the event's `name` (`launch.events.process.ProcessExited`, …)."""

from __future__ import annotations

from collections.abc import Callable

from ar4sim.launch.event import Event


def event_named(name: str) -> Callable[[Event], bool]:
    """Return a matcher accepting events whose `name` is exactly `name`."""
    return lambda event: getattr(event, "name", None) == name
