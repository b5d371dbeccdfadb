"""The state a launch carries while it runs: configurations, environment, locals, events."""

from __future__ import annotations

import asyncio
import collections
import os
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.event_handler import BaseEventHandler
    from ar4sim.launch.execution.runtime import LaunchRuntime
    from ar4sim.launch.substitution import Substitution


class _ReadOnlyLocals:
    """`context.locals`: attribute access to the locals visible now; setting one is refused.

    Locals change only through `extend_locals` and `extend_globals`, so that a pop can restore
    them: an attribute set by hand would escape the stack.
    """

    def __init__(self, values: Mapping[str, Any]) -> None:
        object.__setattr__(self, "_values", values)

    def __getattr__(self, name: str) -> Any:
        values = object.__getattribute__(self, "_values")
        if name not in values:
            raise AttributeError(
                f"context.locals does not contain attribute '{name}', it contains: "
                f"[{', '.join(values)}]"
            )
        return values[name]

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(
            f"can't set attribute '{name}', locals are read-only; use context.extend_locals()"
        )


class LaunchContext:
    """What every action and substitution sees: one per launch, passed, never imported.

    `launch_configurations` maps argument and `SetLaunchConfiguration` names to text. It is
    copied on push (a scoped `GroupAction`, an include) and restored on pop. `environment` is the
    environment processes get; `SetEnvironmentVariable` edits it, never `os.environ`, so that
    embedded nodes in this process see no change to their own environment. It starts as a copy
    of `os.environ` (or of `environment`), and `ResetEnvironment` returns to that copy.

    Events can be emitted before a service runs: they wait in `_event_queue`, which the service
    moves onto its own loop when it starts.
    """

    def __init__(
        self,
        *,
        argv: Iterable[str] | None = None,
        noninteractive: bool = False,
        environment: Mapping[str, str] | None = None,
    ) -> None:
        self.__argv = list(argv) if argv is not None else []
        self.__noninteractive = noninteractive
        self.__launch_configurations: dict[str, Any] = {}
        self.__config_stack: list[dict[str, Any]] = []
        self.__environment_reset = dict(os.environ if environment is None else environment)
        self.__environment: dict[str, str] = dict(self.__environment_reset)
        self.__env_stack: list[dict[str, str]] = []
        self.__globals: dict[str, Any] = {}
        self.__locals: dict[str, Any] = {}
        self.__locals_stack: list[dict[str, Any]] = []
        self._event_queue: asyncio.Queue[Event] = asyncio.Queue()
        self._event_handlers: collections.deque[BaseEventHandler] = collections.deque()
        self._completion_futures: list[asyncio.Future[Any]] = []
        self.__is_shutdown = False
        self.__asyncio_loop: asyncio.AbstractEventLoop | None = None
        self.runtime: LaunchRuntime | None = None
        """Set by LaunchService: output, logs, process numbering and the node graph."""

    @property
    def argv(self) -> list[str]:
        """Return the arguments the launch was given (those that are not `name:=value`)."""
        return self.__argv

    @property
    def noninteractive(self) -> bool:
        """Return whether the launch runs without a terminal."""
        return self.__noninteractive

    @property
    def is_shutdown(self) -> bool:
        """Return whether a shutdown has begun."""
        return self.__is_shutdown

    def _set_is_shutdown(self, state: bool) -> None:
        self.__is_shutdown = state

    @property
    def asyncio_loop(self) -> asyncio.AbstractEventLoop | None:
        """Return the event loop of the running launch service, or None when none runs."""
        return self.__asyncio_loop

    def _set_asyncio_loop(self, loop: asyncio.AbstractEventLoop | None) -> None:
        self.__asyncio_loop = loop

    def add_completion_future(self, completion_future: asyncio.Future[Any]) -> None:
        """Make the service wait for `completion_future` before it may call itself idle."""
        self._completion_futures.append(completion_future)

    # -- substitution ------------------------------------------------------------------------
    def perform_substitution(self, substitution: Substitution) -> str:
        """Return `substitution.perform(self)`: the one way a substitution is evaluated."""
        return substitution.perform(self)

    # -- launch configurations ---------------------------------------------------------------
    @property
    def launch_configurations(self) -> dict[str, Any]:
        """Return the configurations of the current scope (edit it in place)."""
        return self.__launch_configurations

    def _push_launch_configurations(self) -> None:
        self.__config_stack.append(dict(self.__launch_configurations))

    def _pop_launch_configurations(self) -> None:
        if not self.__config_stack:
            raise RuntimeError(
                "launch configurations popped more often than pushed: each "
                "PopLaunchConfigurations needs an earlier PushLaunchConfigurations"
            )
        self.__launch_configurations = self.__config_stack.pop()

    # -- environment -------------------------------------------------------------------------
    @property
    def environment(self) -> dict[str, str]:
        """Return the environment processes are started with (edit it in place)."""
        return self.__environment

    def _push_environment(self) -> None:
        self.__env_stack.append(dict(self.__environment))

    def _pop_environment(self) -> None:
        if not self.__env_stack:
            raise RuntimeError(
                "environment popped more often than pushed: each PopEnvironment needs an "
                "earlier PushEnvironment"
            )
        self.__environment = self.__env_stack.pop()

    def _reset_environment(self) -> None:
        self.__environment = dict(self.__environment_reset)

    # -- locals ------------------------------------------------------------------------------
    def extend_globals(self, extensions: Mapping[str, Any]) -> None:
        """Add `extensions` to the locals for good: no pop removes them; locals hide them."""
        self.__globals.update(extensions)

    def extend_locals(self, extensions: Mapping[str, Any]) -> None:
        """Add `extensions` to the locals until the next pop."""
        self.__locals.update(extensions)

    def _push_locals(self) -> None:
        self.__locals_stack.append(dict(self.__locals))

    def _pop_locals(self) -> None:
        if not self.__locals_stack:
            raise RuntimeError("launch context locals popped more often than pushed")
        self.__locals = self.__locals_stack.pop()

    def get_locals_as_dict(self) -> dict[str, Any]:
        """Return every local visible now, locals winning over globals."""
        return {**self.__globals, **self.__locals}

    @property
    def locals(self) -> _ReadOnlyLocals:
        """Return the locals visible now as attributes (`context.locals.event`), read-only."""
        return _ReadOnlyLocals(self.get_locals_as_dict())

    # -- events ------------------------------------------------------------------------------
    @property
    def event_handlers(self) -> list[BaseEventHandler]:
        """Return the registered event handlers, in the order they are asked."""
        return list(self._event_handlers)

    def would_handle_event(self, event: Event) -> bool:
        """Return whether any registered handler matches `event`."""
        return any(handler.matches(event) for handler in self._event_handlers)

    def register_event_handler(self, event_handler: BaseEventHandler, append: bool = False) -> None:
        """Register `event_handler`; new handlers go first unless `append`, as in ROS 2."""
        if append:
            self._event_handlers.append(event_handler)
        else:
            self._event_handlers.appendleft(event_handler)

    def unregister_event_handler(self, event_handler: BaseEventHandler) -> None:
        """Remove `event_handler`; raise ValueError if it is not registered."""
        try:
            self._event_handlers.remove(event_handler)
        except ValueError:
            raise ValueError(
                f"cannot unregister event handler {event_handler!r}: it is not registered"
            ) from None

    def emit_event_sync(self, event: Event) -> None:
        """Queue `event` for the launch service (from the service's own thread)."""
        self._event_queue.put_nowait(event)

    async def emit_event(self, event: Event) -> None:
        """Queue `event` for the launch service."""
        await self._event_queue.put(event)

    def _replace_event_queue(self) -> asyncio.Queue[Event]:
        """Move the queued events onto a fresh queue, to be used by the loop now starting.

        A queue serves only the loop it first waited in; a service run again, or run in another
        loop, must not find the old one.
        """
        fresh: asyncio.Queue[Event] = asyncio.Queue()
        while not self._event_queue.empty():
            fresh.put_nowait(self._event_queue.get_nowait())
        self._event_queue = fresh
        return fresh
