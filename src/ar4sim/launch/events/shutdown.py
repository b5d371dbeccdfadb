"""The event that ends a launch."""

from __future__ import annotations

from ar4sim.launch.event import Event


class Shutdown(Event):
    """Asks the launch to stop every process and node, then end.

    `due_to_sigint` marks a shutdown the user asked for (Ctrl-C, SIGTERM), `idle` one of a
    launch with nothing left running. Any other reason is logged as an error (a process's exit
    answered with Shutdown, a `<shutdown>`), but, as in ROS 2, the launch still ends with exit
    code 0: only an error raised while launching makes it 1.
    """

    name = "launch.events.Shutdown"

    def __init__(
        self, *, reason: str = "reason not given", due_to_sigint: bool = False, idle: bool = False
    ) -> None:
        self.reason = reason
        self.due_to_sigint = due_to_sigint
        self.idle = idle

    @property
    def is_failure(self) -> bool:
        """Return whether this shutdown's reason is logged as an error (not user, not idle)."""
        return not (self.due_to_sigint or self.idle)

    def describe(self) -> str:
        """Return `Shutdown(reason=...)`."""
        return f"Shutdown(reason={self.reason!r})"
