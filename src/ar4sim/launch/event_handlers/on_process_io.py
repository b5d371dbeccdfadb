"""Answer output of a process (or embedded node) with a function per stream."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from ar4sim.launch.event_handlers.on_action_event_base import OnActionEventBase, TargetAction
from ar4sim.launch.event_handlers.responses import Entities, respond
from ar4sim.launch.events.process_events import ProcessIO

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

IOCallback = Callable[[ProcessIO], "Entities | None"]


class OnProcessIO(OnActionEventBase):
    """On `ProcessIO` of `target_action`, call `on_stdout` or `on_stderr` with the event."""

    def __init__(
        self,
        *,
        target_action: TargetAction = None,
        on_stdin: IOCallback | None = None,
        on_stdout: IOCallback | None = None,
        on_stderr: IOCallback | None = None,
        handle_once: bool = False,
    ) -> None:
        super().__init__(event_type=ProcessIO, target_action=target_action, handle_once=handle_once)
        self.on_stdin = on_stdin
        self.on_stdout = on_stdout
        self.on_stderr = on_stderr

    def describe(self) -> str:
        """Return `OnProcessIO(target)`."""
        return f"OnProcessIO({self._target_text()})"

    def handle(self, event: Event, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Call the stream's function; return the entities it gives."""
        super().handle(event, context)
        assert isinstance(event, ProcessIO)
        callback = self.on_stdout if event.from_stdout else self.on_stderr
        if callback is None:
            return None
        return respond(callback(event), event, context)
