"""ChangeState: asks the lifecycle nodes a matcher accepts to take one transition."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.launch.event import Event

if TYPE_CHECKING:
    from ar4sim.launch.launch_ros.actions.lifecycle_node import LifecycleNode

# lifecycle_msgs/Transition and lifecycle_msgs/State ids with their constant names.
_TRANSITIONS = (
    "CREATE", "CONFIGURE", "CLEANUP", "ACTIVATE", "DEACTIVATE", "UNCONFIGURED_SHUTDOWN",
    "INACTIVE_SHUTDOWN", "ACTIVE_SHUTDOWN", "DESTROY",
)  # fmt: skip
_STATES: tuple[tuple[int, str], ...] = (
    (0, "PRIMARY_STATE_UNKNOWN"),
    (1, "PRIMARY_STATE_UNCONFIGURED"),
    (2, "PRIMARY_STATE_INACTIVE"),
    (3, "PRIMARY_STATE_ACTIVE"),
    (4, "PRIMARY_STATE_FINALIZED"),
    (10, "TRANSITION_STATE_CONFIGURING"),
    (11, "TRANSITION_STATE_CLEANINGUP"),
    (12, "TRANSITION_STATE_SHUTTINGDOWN"),
    (13, "TRANSITION_STATE_ACTIVATING"),
    (14, "TRANSITION_STATE_DEACTIVATING"),
    (15, "TRANSITION_STATE_ERRORPROCESSING"),
)


class ChangeState(Event):
    """Ask each LifecycleNode that `lifecycle_node_matcher` accepts for `transition_id`."""

    name = "launch_ros.events.lifecycle.ChangeState"
    valid_transitions: OrderedDict[int, str] = OrderedDict(
        (number, f"TRANSITION_{label}") for number, label in enumerate(_TRANSITIONS)
    )
    """Transition ids a ChangeState may carry, with their lifecycle_msgs names."""
    valid_states: OrderedDict[int, str] = OrderedDict(_STATES)
    """lifecycle_msgs/State ids with their names."""

    def __init__(
        self, *, lifecycle_node_matcher: Callable[[LifecycleNode], bool], transition_id: Any
    ) -> None:
        super().__init__()
        if isinstance(transition_id, bool) or transition_id not in self.valid_transitions:
            valid = ", ".join(
                f"{label}: {number}" for number, label in self.valid_transitions.items()
            )
            raise ValueError(
                f"given transition_id of '{transition_id}', expected one of {{{valid}}}"
            )
        if not callable(lifecycle_node_matcher):
            raise TypeError(
                f"lifecycle_node_matcher must be a callable taking a LifecycleNode, got "
                f"{lifecycle_node_matcher!r}; e.g. launch_ros.events.matches_node_name('/talker')"
            )
        self.__matcher = lifecycle_node_matcher
        self.__transition_id = int(transition_id)

    @property
    def lifecycle_node_matcher(self) -> Callable[[LifecycleNode], bool]:
        """Return the callable that picks the nodes this event addresses."""
        return self.__matcher

    @property
    def transition_id(self) -> int:
        """Return the lifecycle_msgs/Transition id asked for."""
        return self.__transition_id

    def describe(self) -> str:
        """Return `ChangeState(TRANSITION_…)`."""
        return f"ChangeState({self.valid_transitions[self.__transition_id]})"
