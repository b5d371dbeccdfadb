"""StateTransition: a lifecycle node of the launch published a lifecycle_msgs/TransitionEvent."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.event import Event

if TYPE_CHECKING:
    from ar4sim.launch.launch_ros.actions.lifecycle_node import LifecycleNode


class StateTransition(Event):
    """One move of a LifecycleNode's state machine, with the labels of its message."""

    name = "launch_ros.events.lifecycle.StateTransition"

    def __init__(self, *, action: LifecycleNode, msg: Any) -> None:
        super().__init__()
        self.__action = action
        self.__msg = msg

    @property
    def action(self) -> LifecycleNode:
        """Return the LifecycleNode action whose node moved."""
        return self.__action

    @property
    def msg(self) -> Any:
        """Return the lifecycle_msgs/TransitionEvent."""
        return self.__msg

    @property
    def timestamp(self) -> int:
        """Return the message's timestamp (ns)."""
        return int(self.__msg.timestamp)

    @property
    def transition(self) -> str:
        """Return the transition's label (`configure`, `transition_success` …)."""
        return str(self.__msg.transition.label)

    @property
    def start_state(self) -> str:
        """Return the label of the state the node left."""
        return str(self.__msg.start_state.label)

    @property
    def goal_state(self) -> str:
        """Return the label of the state the node reached."""
        return str(self.__msg.goal_state.label)

    def describe(self) -> str:
        """Return `StateTransition(start -> goal)`."""
        return f"StateTransition({self.start_state} -> {self.goal_state})"
