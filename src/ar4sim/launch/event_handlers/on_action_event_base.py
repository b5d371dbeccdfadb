"""The shared part of handlers that answer one kind of event about an action.

The handler matches events of `target_event_cls` whose `action` is the target: every action when
the target is None, the very object when it is an action, or those the target accepts when it
is a callable. The response is either fixed entities (returned as they are, so that a launch
file sees the same objects back) or a function `(event, context) -> entities | None`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any, TypeAlias

from ar4sim.launch.event import Event
from ar4sim.launch.event_handler import BaseEventHandler
from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

if TYPE_CHECKING:
    from ar4sim.launch.action import Action
    from ar4sim.launch.launch_context import LaunchContext

TargetAction: TypeAlias = "Action | Callable[[Action], bool] | None"
"""An action, a predicate on the event's action, or None for any action."""


class OnActionEventBase(BaseEventHandler):
    """Matches `target_event_cls` events of one action (see the module docstring)."""

    def __init__(
        self,
        *,
        action_matcher: Any,
        on_event: Any,
        target_event_cls: type[Event],
        target_action_cls: type[Action],
        **kwargs: Any,
    ) -> None:
        if not (isinstance(target_event_cls, type) and issubclass(target_event_cls, Event)):
            raise TypeError(
                f"target_event_cls must be a subclass of Event, got {target_event_cls!r}"
            )
        # A Mock spec'd as an action is callable as well as an instance: the callable test comes
        # first when matching, as in ROS 2, so such a target acts as a predicate.
        if not (
            action_matcher is None
            or isinstance(action_matcher, target_action_cls)
            or callable(action_matcher)
        ):
            raise TypeError(
                f"target_action must be a '{target_action_cls.__name__}' instance or a callable "
                f"taking the action, got {type(action_matcher).__name__}"
            )
        self.target_action = action_matcher
        self.__event_cls = target_event_cls
        self.__action_cls = target_action_cls

        def matcher(event: Event) -> bool:
            if not isinstance(event, target_event_cls):
                return False
            if action_matcher is None:
                return True
            if callable(action_matcher):
                return bool(action_matcher(getattr(event, "action", None)))
            return getattr(event, "action", None) is action_matcher

        super().__init__(matcher=matcher, **kwargs)
        self.__entities: list[LaunchDescriptionEntity] = []
        self.__function: Callable[[Event, LaunchContext], Any] | None = None
        if callable(on_event):
            self.__function = on_event
        elif isinstance(on_event, Iterable) and not isinstance(on_event, LaunchDescriptionEntity):
            entities = list(on_event)
            for entity in entities:
                if not isinstance(entity, LaunchDescriptionEntity):
                    raise TypeError(
                        "every item of the handler's response must be a LaunchDescriptionEntity "
                        f"(an action), got {type(entity).__name__}; or pass a function "
                        "(event, context) -> entities"
                    )
            self.__entities = entities
        elif isinstance(on_event, LaunchDescriptionEntity):
            self.__entities = [on_event]
        else:
            raise TypeError(
                "the handler's response must be an action, an iterable of actions or a function "
                f"(event, context) -> entities, got {type(on_event).__name__}"
            )

    def handle(self, event: Event, context: LaunchContext) -> Any:
        """Note the event in the context; return the fixed entities or what the function gives."""
        super().handle(event, context)
        if self.__function is not None:
            return self.__function(event, context)
        return list(self.__entities)

    def describe_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the fixed entities of the response, for introspection (a function shows none)."""
        return list(self.__entities)

    @property
    def handler_description(self) -> str:
        """Return `<actions>` for fixed entities, else the function's repr."""
        return "<actions>" if self.__function is None else repr(self.__function)

    @property
    def matcher_description(self) -> str:
        """Return which events match, in words."""
        text = f"event == {self.__event_cls.__name__}"
        if self.target_action is None:
            return text
        return f"{text} and {self.__action_cls.__name__}(event.action)"

    def describe(self) -> str:
        """Return `<Handler>(<target>)`."""
        return f"{type(self).__name__}({self._target_text()})"

    def _target_text(self) -> str:
        target = self.target_action
        if target is None:
            return "any action"
        describe = getattr(target, "describe", None)
        if isinstance(target, self.__action_cls) and callable(describe):
            return str(describe())
        return "a matching action"
