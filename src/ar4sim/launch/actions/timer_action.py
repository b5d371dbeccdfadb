"""`<timer period=>`: visit actions once `period` seconds have passed."""

from __future__ import annotations

import asyncio
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any, cast

from ar4sim.launch.action import Action
from ar4sim.launch.errors import LaunchError
from ar4sim.launch.event import Event
from ar4sim.launch.event_handler import EventHandler
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import describe_substitutions
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.type_utils import normalize_typed_substitution

if TYPE_CHECKING:
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType
    from ar4sim.launch.substitution import Substitution
    from ar4sim.launch.utilities.type_utils import NormalizedValueType


class TimerEvent(Event):
    """A TimerAction's period has passed."""

    name = "launch.events.TimerEvent"

    def __init__(self, timer_action: TimerAction) -> None:
        self.timer_action = timer_action


@expose_action("timer")
class TimerAction(Action):
    """After `period` seconds (wall clock), visit `actions`; a shutdown first cancels it."""

    def __init__(
        self,
        *,
        period: float | SomeSubstitutionsType,
        actions: Iterable[LaunchDescriptionEntity],
        cancel_on_shutdown: bool = True,
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        if isinstance(period, bool) or not isinstance(period, int | float | str | Iterable):
            raise TypeError(
                f"TimerAction period must be seconds (a number) or substitutions, got {period!r}"
            )
        if isinstance(period, str):
            period = _seconds(period)
        # A number stays a float; substitutions are evaluated (to a float) when executed.
        self.__period = normalize_typed_substitution(
            float(period) if isinstance(period, int | float) else period, float
        )
        self.__actions = list(actions)
        self.__cancel_on_shutdown = cancel_on_shutdown
        self.__future: asyncio.Future[None] | None = None
        self.__task: asyncio.Task[None] | None = None

    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> TimerAction:
        """Build from `<timer period=>` with nested actions."""
        period = entity.get_attr("period", data_type=float, can_be_str=True)
        return cls(
            period=parser.parse_if_substitutions(period),
            actions=[parser.parse_action(child) for child in entity.children],
            condition=parser.parse_condition(entity),
        )

    @property
    def period(self) -> NormalizedValueType:
        """Return the period: seconds as a float, or substitutions that evaluate to them."""
        return self.__period

    @property
    def actions(self) -> list[LaunchDescriptionEntity]:
        """Return the delayed actions."""
        return self.__actions

    def describe(self) -> str:
        """Return `TimerAction(period=…)`."""
        return f"TimerAction(period={self.__describe_period()})"

    def __describe_period(self) -> str:
        if isinstance(self.__period, float):
            return f"'{self.__period}'"  # shown as the text it would be in markup
        return describe_substitutions(self.__period)  # type: ignore[arg-type]

    def describe_conditional_sub_entities(
        self,
    ) -> list[tuple[str, Sequence[LaunchDescriptionEntity]]]:
        """Return the delayed actions."""
        return [(f"after {self.__describe_period()} s", self.__actions)]

    def cancel(self) -> None:
        """Stop the timer before it fires; its actions are not visited."""
        if self.__task is not None:
            self.__task.cancel()
        if self.__future is not None and not self.__future.done():
            self.__future.set_result(None)

    def get_asyncio_future(self) -> asyncio.Future[None] | None:
        """Return a future that completes when the timer has fired or been cancelled."""
        return self.__future

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Start the timer; its event later visits the actions."""
        if isinstance(self.__period, float):
            period_s = self.__period
        else:
            # Not a number, so substitutions (normalize_typed_substitution made them a list).
            subs = cast("list[Substitution]", self.__period)
            period_s = _seconds(perform_substitutions(context, subs))
        if period_s < 0:
            raise LaunchError(f"TimerAction period must be >= 0 s, got {period_s}")
        loop = asyncio.get_running_loop()
        self.__future = loop.create_future()
        context.register_event_handler(
            EventHandler(
                matcher=lambda e: isinstance(e, TimerEvent) and e.timer_action is self,
                entities=self.__actions,
                handle_once=True,
            )
        )
        if self.__cancel_on_shutdown and context.runtime is not None:
            context.runtime.on_shutdown(self.cancel)

        async def fire() -> None:
            await asyncio.sleep(period_s)
            # A timer that a shutdown does not cancel still fires after it (as in ROS 2).
            if not (self.__cancel_on_shutdown and context.is_shutdown):
                context.emit_event_sync(TimerEvent(self))
            if self.__future is not None and not self.__future.done():
                self.__future.set_result(None)

        self.__task = loop.create_task(fire())
        return None


def _seconds(text: str) -> float:
    """Return `text` as seconds; raise naming it when it is no number."""
    try:
        return float(text)
    except ValueError:
        raise LaunchError(f"TimerAction period must be seconds, got '{text}'") from None
