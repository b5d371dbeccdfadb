"""Goal states, their transitions, and the answers of goal and cancel callbacks (rcl_action)."""

from __future__ import annotations

from enum import Enum, IntEnum

from ar4sim.graph.errors import ActionError


class GoalStatus(IntEnum):
    """action_msgs/msg/GoalStatus values."""

    UNKNOWN = 0
    ACCEPTED = 1
    EXECUTING = 2
    CANCELING = 3
    SUCCEEDED = 4
    CANCELED = 5
    ABORTED = 6

    @property
    def is_terminal(self) -> bool:
        """Return whether the goal is finished (succeeded, canceled or aborted)."""
        return self in (GoalStatus.SUCCEEDED, GoalStatus.CANCELED, GoalStatus.ABORTED)

    @property
    def is_active(self) -> bool:
        """Return whether the goal is accepted, executing or canceling."""
        return self in (GoalStatus.ACCEPTED, GoalStatus.EXECUTING, GoalStatus.CANCELING)


class GoalEvent(Enum):
    """What can happen to a goal."""

    EXECUTE = "execute"
    CANCEL_GOAL = "cancel_goal"
    SUCCEED = "succeed"
    ABORT = "abort"
    CANCELED = "canceled"


# rcl_action's goal state machine, plus abort of a goal not yet executing (a preempting server
# may drop a queued goal).
_TRANSITIONS: dict[tuple[GoalStatus, GoalEvent], GoalStatus] = {
    (GoalStatus.ACCEPTED, GoalEvent.EXECUTE): GoalStatus.EXECUTING,
    (GoalStatus.ACCEPTED, GoalEvent.CANCEL_GOAL): GoalStatus.CANCELING,
    (GoalStatus.ACCEPTED, GoalEvent.ABORT): GoalStatus.ABORTED,
    (GoalStatus.EXECUTING, GoalEvent.CANCEL_GOAL): GoalStatus.CANCELING,
    (GoalStatus.EXECUTING, GoalEvent.SUCCEED): GoalStatus.SUCCEEDED,
    (GoalStatus.EXECUTING, GoalEvent.ABORT): GoalStatus.ABORTED,
    (GoalStatus.CANCELING, GoalEvent.SUCCEED): GoalStatus.SUCCEEDED,
    (GoalStatus.CANCELING, GoalEvent.ABORT): GoalStatus.ABORTED,
    (GoalStatus.CANCELING, GoalEvent.CANCELED): GoalStatus.CANCELED,
}


def transition(status: GoalStatus, event: GoalEvent) -> GoalStatus:
    """Return the state after `event`; raise ActionError naming the allowed events."""
    try:
        return _TRANSITIONS[(status, event)]
    except KeyError:
        allowed = [e.value for (s, e) in _TRANSITIONS if s == status]
        raise ActionError(
            f"a goal in state {status.name} cannot '{event.value}'; allowed: "
            f"{', '.join(allowed) or 'nothing (the goal is finished)'}"
        ) from None


class GoalResponse(IntEnum):
    """What a goal callback answers."""

    REJECT = 1
    ACCEPT = 2


class CancelResponse(IntEnum):
    """What a cancel callback answers."""

    REJECT = 1
    ACCEPT = 2


class CancelReturnCode(IntEnum):
    """action_msgs/srv/CancelGoal response codes."""

    ERROR_NONE = 0
    ERROR_REJECTED = 1
    ERROR_UNKNOWN_GOAL_ID = 2
    ERROR_GOAL_TERMINATED = 3
