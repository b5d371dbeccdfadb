"""LifecycleTransition: take lifecycle nodes through a sequence of transitions, one at a time.

For each node it emits the first ChangeState, and on the StateTransition that ends a step the
next one; a node that reaches `errorprocessing` gets no further requests.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

from ar4sim.graph import lifecycle as machine
from ar4sim.launch.action import Action
from ar4sim.launch.launch_ros.events.lifecycle.change_state import ChangeState
from ar4sim.launch.launch_ros.events.lifecycle.state_transition import StateTransition
from ar4sim.launch.launch_ros.events.matchers import matches_node_name
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.event_handler import BaseEventHandler
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


def _targets() -> dict[int, dict[str, str]]:
    """Return, for each transition a client may ask for, the labels of the step that ends it."""
    targets = {}
    for transition in machine.TRANSITIONS[:7]:
        settled = next(
            t for t in machine.TRANSITIONS if t.start == transition.goal and t.id % 10 == 0
        )
        targets[transition.id] = {
            "start_state": transition.goal.label,
            "goal_state": settled.goal.label,
        }
    return targets


class LifecycleTransition(Action):
    """Ask the nodes `lifecycle_node_names` for `transition_ids`, each after the last ended."""

    transition_targets: dict[int, dict[str, str]] = _targets()
    """Transition id → the (start, goal) state labels of the StateTransition that completes it."""

    def __init__(
        self,
        *,
        lifecycle_node_names: Iterable[SomeSubstitutionsType],
        transition_ids: Iterable[int | SomeSubstitutionsType],
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        names = list(lifecycle_node_names)
        ids = list(transition_ids)
        if not ids:
            raise ValueError("No transition_ids provided.")
        if not names:
            raise ValueError("No lifecycle_node_names provided.")
        self.__names = [normalize_to_list_of_substitutions(name) for name in names]
        self.__ids = [
            normalize_to_list_of_substitutions(str(i) if isinstance(i, int) else i) for i in ids
        ]
        self.__handlers: dict[str, list[BaseEventHandler]] = {}

    def _transition_ids(self, context: LaunchContext) -> list[int]:
        ids = []
        for text in (perform_substitutions(context, i) for i in self.__ids):
            try:
                ids.append(int(text))
            except ValueError:
                raise ValueError(f"expected integer for lifecycle transition, got {text}") from None
            if ids[-1] not in self.transition_targets:
                valid = ", ".join(
                    f"{ChangeState.valid_transitions[i]}: {i}" for i in self.transition_targets
                )
                raise ValueError(f"lifecycle transition {text} cannot be asked for; valid: {valid}")
        return ids

    def _remove_event_handlers(
        self, context: LaunchContext, node_name: str, reason: str | None = None
    ) -> None:
        """Unregister the node's remaining step handlers (the last step ran, or an error)."""
        if reason is not None and context.runtime is not None:
            context.runtime.log(
                "INFO", "launch_ros.lifecycle", f"Stopping transitions for {node_name} because "
                f"'{reason}'"
            )  # fmt: skip
        for handler in self.__handlers.get(node_name, []):
            try:
                context.unregister_event_handler(handler)
            except ValueError:
                pass  # already handled once, or removed by the other path

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Return the step handlers to register and the first ChangeState of each node."""
        from ar4sim.launch.actions.emit_event import EmitEvent
        from ar4sim.launch.actions.opaque_function import OpaqueFunction
        from ar4sim.launch.actions.register_event_handler import RegisterEventHandler
        from ar4sim.launch.event_handler import EventHandler
        from ar4sim.launch.launch_ros.event_handlers.on_state_transition import OnStateTransition

        names = [perform_substitutions(context, name) for name in self.__names]
        ids = self._transition_ids(context)
        emits = {
            name: [
                EmitEvent(
                    event=ChangeState(
                        lifecycle_node_matcher=matches_node_name(name), transition_id=tid
                    )
                )
                for tid in ids
            ]
            for name in names
        }
        actions: list[LaunchDescriptionEntity] = []
        for name in names:
            self.__handlers[name] = []
        for step, tid in enumerate(ids):
            target = self.transition_targets[tid]
            for name in names:
                last = step == len(ids) - 1
                then: LaunchDescriptionEntity = (
                    OpaqueFunction(
                        function=functools.partial(self._remove_event_handlers, node_name=name)
                    )
                    if last
                    else emits[name][step + 1]
                )
                handler = OnStateTransition(
                    matcher=_ends_step(name, target["start_state"], target["goal_state"]),
                    entities=[then],
                    handle_once=True,
                )
                self.__handlers[name].append(handler)
                actions.append(RegisterEventHandler(handler))
        for name in names:
            on_error = EventHandler(
                matcher=_ends_step(name, None, machine.ERRORPROCESSING.label),
                entities=[
                    OpaqueFunction(
                        function=functools.partial(
                            self._remove_event_handlers,
                            node_name=name,
                            reason="error occured during transitions",
                        )
                    )
                ],
                handle_once=True,
            )
            self.__handlers[name].append(on_error)
            context.register_event_handler(on_error)
        actions.extend(emits[name][0] for name in names)
        return actions


def _ends_step(node_name: str, start_state: str | None, goal_state: str) -> Callable[[Event], bool]:
    """Match the StateTransition of node `node_name` from `start_state` (any: None) to goal."""
    wanted = node_name if node_name.startswith("/") else f"/{node_name}"

    def matcher(event: Event) -> bool:
        return (
            isinstance(event, StateTransition)
            and event.action.node_name == wanted
            and event.goal_state == goal_state
            and (start_state is None or event.start_state == start_state)
        )

    return matcher
