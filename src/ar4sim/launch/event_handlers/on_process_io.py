"""Answer output of a process (or embedded node) with a function per stream."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.launch.event_handlers.on_action_event_base import OnActionEventBase, TargetAction
from ar4sim.launch.events.process_events import ProcessIO

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext

IOCallback = Callable[[ProcessIO], Any]
"""Called with the ProcessIO event; returns entities to visit, or None."""


class OnProcessIO(OnActionEventBase):
    """On `ProcessIO` of `target_action`, call `on_stdin`, `on_stdout` or `on_stderr`."""

    def __init__(
        self,
        *,
        target_action: TargetAction = None,
        on_stdin: IOCallback | None = None,
        on_stdout: IOCallback | None = None,
        on_stderr: IOCallback | None = None,
        **kwargs: Any,
    ) -> None:
        from ar4sim.launch.actions.execute_local import ExecuteLocal

        for label, callback in (
            ("on_stdin", on_stdin),
            ("on_stdout", on_stdout),
            ("on_stderr", on_stderr),
        ):
            if callback is not None and not callable(callback):
                raise TypeError(
                    f"OnProcessIO's {label} must be a function taking the ProcessIO event, "
                    f"got {type(callback).__name__}"
                )
        self.on_stdin = on_stdin
        self.on_stdout = on_stdout
        self.on_stderr = on_stderr

        def dispatch(event: Event, context: LaunchContext) -> Any:
            assert isinstance(event, ProcessIO)
            if event.from_stdout and on_stdout is not None:
                return on_stdout(event)
            if event.from_stderr and on_stderr is not None:
                return on_stderr(event)
            if event.from_stdin and on_stdin is not None:
                return on_stdin(event)
            return None

        super().__init__(
            action_matcher=target_action,
            on_event=dispatch,
            target_event_cls=ProcessIO,
            target_action_cls=ExecuteLocal,
            **kwargs,
        )
