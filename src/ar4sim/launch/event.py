"""The base class of events that actions emit and event handlers answer."""

from __future__ import annotations


class Event:
    """Something that happened during a launch; handlers match on its type and fields."""

    name = "launch.Event"

    def describe(self) -> str:
        """Return a readable form of the event."""
        return type(self).__name__
