"""Run a Python coroutine function in the launch's event loop; the launch waits for it."""

from __future__ import annotations

import asyncio
import inspect
from collections.abc import Awaitable, Callable, Iterable
from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class OpaqueCoroutine(Action):
    """Start `coroutine(context, *args, **kwargs)` as a task of the launch's loop.

    With `ignore_context` the coroutine is called without `context`. A shutdown cancels it, and
    until it ends the launch is not idle.
    """

    def __init__(
        self,
        *,
        coroutine: Callable[..., Awaitable[None]],
        args: Iterable[Any] | None = None,
        kwargs: dict[str, Any] | None = None,
        ignore_context: bool = False,
        **left_over_kwargs: Any,
    ) -> None:
        super().__init__(**left_over_kwargs)
        if not inspect.iscoroutinefunction(coroutine):
            raise TypeError(
                "OpaqueCoroutine expected a coroutine function (async def) for 'coroutine', "
                f"got {type(coroutine).__name__}: {coroutine!r}"
            )
        if args is not None and not isinstance(args, Iterable):
            raise TypeError(f"OpaqueCoroutine 'args' must be iterable, got {args!r}")
        if kwargs is not None and not isinstance(kwargs, dict):
            raise TypeError(f"OpaqueCoroutine 'kwargs' must be a dict, got {kwargs!r}")
        if not isinstance(ignore_context, bool):
            raise TypeError(
                f"OpaqueCoroutine 'ignore_context' must be a bool, got {ignore_context!r}"
            )
        self.__coroutine = coroutine
        self.__args = list(args or [])
        self.__kwargs = dict(kwargs or {})
        self.__ignore_context = ignore_context
        self.__future: asyncio.Future[None] | None = None

    def describe(self) -> str:
        """Return `OpaqueCoroutine(name)`."""
        name = getattr(self.__coroutine, "__qualname__", self.__coroutine)
        return f"OpaqueCoroutine({name!s})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Start the coroutine in the running loop; a shutdown cancels it."""
        from ar4sim.launch.event_handlers.on_shutdown import OnShutdown

        loop = context.asyncio_loop
        if loop is None:
            raise RuntimeError(
                f"{self.describe()} can only run inside a running LaunchService "
                "(the context has no event loop)"
            )
        args = self.__args if self.__ignore_context else [context, *self.__args]
        self.__future = loop.create_task(self.__coroutine(*args, **self.__kwargs))
        context.register_event_handler(OnShutdown(on_shutdown=self.__cancel))
        return None

    def __cancel(self, event: Event, context: LaunchContext) -> None:
        if self.__future is not None:
            self.__future.cancel()

    def get_asyncio_future(self) -> asyncio.Future[None] | None:
        """Return the coroutine's task, done once it returned, raised or was cancelled."""
        return self.__future
