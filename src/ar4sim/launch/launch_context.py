"""The state a launch carries while it runs: configurations, environment, locals, events."""

from __future__ import annotations

import asyncio
import collections
import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from ar4sim.launch.errors import LaunchError

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.event_handler import BaseEventHandler
    from ar4sim.launch.execution.runtime import LaunchRuntime
    from ar4sim.launch.substitution import Substitution


class _Locals:
    """Attribute access to the innermost frame of context locals (ThisLaunchFile reads these)."""

    def __init__(self, frames: list[dict[str, Any]]) -> None:
        object.__setattr__(self, "_frames", frames)

    def __getattr__(self, name: str) -> Any:
        for frame in reversed(self._frames):
            if name in frame:
                return frame[name]
        raise AttributeError(f"no launch context local named '{name}'")

    def __setattr__(self, name: str, value: Any) -> None:
        self._frames[-1][name] = value


class LaunchContext:
    """What every action and substitution sees: one per launch, passed, never imported.

    `launch_configurations` maps argument and `SetLaunchConfiguration` names to text. It is
    copied on push (a scoped `GroupAction`, an include) and restored on pop. `environment` is the
    environment processes get; `SetEnvironmentVariable` edits it, never `os.environ`, so that
    embedded nodes in this process see no change to their own environment.
    """

    def __init__(
        self,
        *,
        argv: list[str] | None = None,
        noninteractive: bool = False,
        environment: Mapping[str, str] | None = None,
    ) -> None:
        self.argv = list(argv or [])
        self.noninteractive = noninteractive
        self.launch_configurations: dict[str, Any] = {}
        """Configuration name → text; launch_ros keeps its scoped lists here too, as ROS 2 does."""
        self.environment: dict[str, str] = dict(os.environ if environment is None else environment)
        self._config_stack: list[dict[str, Any]] = []
        self._env_stack: list[dict[str, str]] = []
        self._locals_frames: list[dict[str, Any]] = [{}]
        self.locals = _Locals(self._locals_frames)
        self._event_handlers: collections.deque[BaseEventHandler] = collections.deque()
        self._event_queue: asyncio.Queue[Event] | None = None
        self._pending_events: list[Event] = []
        self.is_shutdown = False
        self.runtime: LaunchRuntime | None = None
        """Set by LaunchService: output, logs, process numbering and the node graph."""

    # -- substitution ------------------------------------------------------------------------
    def perform_substitution(self, substitution: Substitution) -> str:
        """Return `substitution.perform(self)`: the one way a substitution is evaluated."""
        return substitution.perform(self)

    # -- launch configurations ---------------------------------------------------------------
    def _push_launch_configurations(self) -> None:
        self._config_stack.append(dict(self.launch_configurations))

    def _pop_launch_configurations(self) -> None:
        if not self._config_stack:
            raise LaunchError("launch configurations popped more often than pushed")
        self.launch_configurations = self._config_stack.pop()

    def _push_environment(self) -> None:
        self._env_stack.append(dict(self.environment))

    def _pop_environment(self) -> None:
        if not self._env_stack:
            raise LaunchError("environment popped more often than pushed")
        self.environment = self._env_stack.pop()

    # -- locals ------------------------------------------------------------------------------
    def extend_locals(self, values: Mapping[str, Any]) -> None:
        """Add `values` to the innermost frame of locals."""
        self._locals_frames[-1].update(values)

    def _push_locals(self) -> None:
        self._locals_frames.append({})

    def _pop_locals(self) -> None:
        if len(self._locals_frames) == 1:
            raise LaunchError("launch context locals popped more often than pushed")
        self._locals_frames.pop()

    def get_locals_as_dict(self) -> dict[str, Any]:
        """Return every local visible now, inner frames winning."""
        merged: dict[str, Any] = {}
        for frame in self._locals_frames:
            merged.update(frame)
        return merged

    # -- events ------------------------------------------------------------------------------
    @property
    def event_handlers(self) -> list[BaseEventHandler]:
        """Return the registered event handlers, in the order they are asked."""
        return list(self._event_handlers)

    def register_event_handler(self, handler: BaseEventHandler, append: bool = False) -> None:
        """Register `handler`; new handlers go first unless `append`, as in ROS 2."""
        if append:
            self._event_handlers.append(handler)
        else:
            self._event_handlers.appendleft(handler)

    def unregister_event_handler(self, handler: BaseEventHandler) -> None:
        """Remove `handler`; raise LaunchError if it is not registered."""
        try:
            self._event_handlers.remove(handler)
        except ValueError:
            raise LaunchError(f"event handler {handler.describe()} is not registered") from None

    def emit_event_sync(self, event: Event) -> None:
        """Queue `event` for the launch service to handle."""
        if self._event_queue is None:
            self._pending_events.append(event)
        else:
            self._event_queue.put_nowait(event)

    async def emit_event(self, event: Event) -> None:
        """Queue `event` for the launch service to handle."""
        self.emit_event_sync(event)

    def _attach_queue(self, queue: asyncio.Queue[Event]) -> None:
        self._event_queue = queue
        for event in self._pending_events:
            queue.put_nowait(event)
        self._pending_events.clear()

    @property
    def asyncio_loop(self) -> asyncio.AbstractEventLoop:
        """Return the running event loop of the launch service."""
        return asyncio.get_running_loop()
