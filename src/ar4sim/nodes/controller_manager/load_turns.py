"""Spawners of one process load their controllers in the order they started.

A launch starts its spawners one after another, but they all find the controller manager at
the same moment, so without turns the manager's load order (the order `list_controllers`
answers in) would differ from run to run. ROS 2's spawners take a file lock for the same reason
(they run one at a time); here only the load itself takes turns, so the spawners still configure
and activate side by side and start-up stays as fast.
"""

from __future__ import annotations

import threading
import weakref
from typing import Any


class LoadTurns:
    """Turns, in order of asking, for the spawners of one controller manager."""

    def __init__(self) -> None:
        self._changed = threading.Condition()
        self._issued = 0
        self._pending: set[int] = set()

    def take_ticket(self) -> int:
        """Return the next ticket; every ticket must be given back with `release`."""
        with self._changed:
            ticket = self._issued
            self._issued += 1
            self._pending.add(ticket)
            return ticket

    def wait_turn(self, ticket: int, stop: threading.Event) -> bool:
        """Wait until every earlier ticket is released; return False if `stop` is set first."""
        with self._changed:
            while any(t < ticket for t in self._pending):
                if stop.is_set():
                    return False
                self._changed.wait(0.1)
            return True

    def release(self, ticket: int) -> None:
        """Give `ticket` back (again is harmless), letting the next spawner load."""
        with self._changed:
            self._pending.discard(ticket)
            self._changed.notify_all()


# Turns belong to a graph Context (one per process, or the launch's shared one) and a manager
# name; they go with the Context, so no run sees another's.
_BY_CONTEXT: weakref.WeakKeyDictionary[Any, dict[str, LoadTurns]] = weakref.WeakKeyDictionary()
_GUARD = threading.Lock()


def turns_for(context: Any, manager: str) -> LoadTurns:
    """Return the turns of the spawners on `context` that load into manager `manager`."""
    with _GUARD:
        per_manager = _BY_CONTEXT.setdefault(context, {})
        return per_manager.setdefault(manager, LoadTurns())
