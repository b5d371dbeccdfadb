"""Callback groups: which callbacks a multi-threaded executor may run at the same time."""

from __future__ import annotations

import threading


class CallbackGroup:
    """Base of the groups; `can_execute`/`beginning_execution`/`ending_execution` gate a run."""

    def beginning_execution(self) -> bool:
        """Try to enter the group; return False when a callback of it must not start now."""
        raise NotImplementedError

    def ending_execution(self) -> None:
        """Leave the group after a callback of it finished."""
        raise NotImplementedError


class MutuallyExclusiveCallbackGroup(CallbackGroup):
    """At most one callback of the group runs at a time (the default group of a node)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()

    def beginning_execution(self) -> bool:
        """Take the group's lock without waiting; return whether it was free."""
        return self._lock.acquire(blocking=False)

    def ending_execution(self) -> None:
        """Release the group's lock."""
        self._lock.release()


class ReentrantCallbackGroup(CallbackGroup):
    """Callbacks of the group may run in parallel, the same callback included."""

    def beginning_execution(self) -> bool:
        """Return True: nothing to wait for."""
        return True

    def ending_execution(self) -> None:
        """Do nothing."""
