"""`<ros_timer period=>`: visit actions once `period` seconds of ROS time have passed.

ROS time is the launch's own ROS node's clock: the host's time, or /clock once SetUseSimTime
(before or after the timer starts) turned `use_sim_time` on.
"""

from __future__ import annotations

import asyncio
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any, cast

from ar4sim.launch.actions.timer_action import TimerAction, TimerEvent
from ar4sim.launch.errors import LaunchError
from ar4sim.launch.event_handler import EventHandler
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.type_utils import (
    normalize_typed_substitution,
    perform_typed_substitution,
)

if TYPE_CHECKING:
    from ar4sim.graph.timer import Timer
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_action("ros_timer")
class ROSTimer(TimerAction):
    """A one-shot TimerAction on ROS time; a shutdown first cancels it."""

    def __init__(
        self,
        *,
        period: float | SomeSubstitutionsType,
        actions: Iterable[LaunchDescriptionEntity],
        **kwargs: Any,
    ) -> None:
        if isinstance(period, int | float) and not isinstance(period, bool):
            period = float(period)
        elif isinstance(period, Substitution):
            period = [period]  # TimerAction takes one substitution as a list of one
        super().__init__(period=period, actions=actions, **kwargs)
        self.__period = normalize_typed_substitution(period, float)
        self.__fired: asyncio.Future[None] | None = None
        self.__timer: Timer | None = None
        self.__done: asyncio.Future[None] | None = None
        self.__task: asyncio.Task[None] | None = None

    # `<ros_timer period=>` parses as `<timer>` does: TimerAction.parse builds `cls`.

    def describe(self) -> str:
        """Return `ROSTimer(period=…)`."""
        return f"ROSTimer(period={self.__period!r})"

    def get_asyncio_future(self) -> asyncio.Future[None] | None:
        """Return a future that completes when the timer has fired or been cancelled."""
        return self.__done

    def cancel(self) -> None:
        """Stop the timer before it fires; its actions are not visited."""
        if self.__timer is not None:
            self.__timer.cancel()
        if self.__fired is not None and not self.__fired.done():
            self.__fired.cancel()

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Start a timer on the launch's ROS node; its event later visits the actions."""
        from ar4sim.launch.launch_ros.ros_adapters import get_ros_node

        period_s = cast("float", perform_typed_substitution(context, self.__period, float))
        if not period_s > 0:
            raise LaunchError(f"ROSTimer period must be > 0 s, got {period_s}")
        loop = asyncio.get_running_loop()
        fired: asyncio.Future[None] = loop.create_future()
        self.__fired = fired
        done: asyncio.Future[None] = loop.create_future()
        self.__done = done
        context.register_event_handler(
            EventHandler(
                matcher=lambda e: isinstance(e, TimerEvent) and e.timer_action is self,
                entities=self.actions,
                handle_once=True,
            )
        )
        if context.runtime is not None:
            context.runtime.on_shutdown(self.cancel)

        def on_timer() -> None:
            # One shot: the graph's timers repeat, so this one stops at its first call.
            if self.__timer is not None:
                self.__timer.cancel()
            if not loop.is_closed():
                loop.call_soon_threadsafe(_finish, fired)

        self.__timer = get_ros_node(context).create_timer(period_s, on_timer)

        async def wait() -> None:
            try:
                await fired
                if not context.is_shutdown:
                    context.emit_event_sync(TimerEvent(self))
            except asyncio.CancelledError:
                pass
            finally:
                _finish(done)

        self.__task = loop.create_task(wait())  # kept: a bare task may be collected
        return None


def _finish(future: asyncio.Future[None]) -> None:
    if not future.done():
        future.set_result(None)


RosTimer = ROSTimer
