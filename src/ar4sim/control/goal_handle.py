"""An action goal as a controller sees it: request, status, latest feedback, final result.

Controllers set the outcome from their update (a few attribute writes under a lock, never
blocking); the action server on the graph side waits on `done` and forwards feedback at the
controller's action_monitor_rate.
"""

from __future__ import annotations

import threading
from enum import Enum
from typing import Generic, TypeVar

RequestT = TypeVar("RequestT")
ResultT = TypeVar("ResultT")
FeedbackT = TypeVar("FeedbackT")


class GoalStatus(Enum):
    """The action_msgs/GoalStatus states a controller goal goes through."""

    EXECUTING = 2
    SUCCEEDED = 4
    CANCELED = 5
    ABORTED = 6


class GoalHandle(Generic[RequestT, ResultT, FeedbackT]):
    """One accepted goal."""

    def __init__(self, request: RequestT, goal_id: str = "") -> None:
        self.request = request
        self.goal_id = goal_id
        self._lock = threading.Lock()
        self._status = GoalStatus.EXECUTING
        self._result: ResultT | None = None
        self._feedback: FeedbackT | None = None
        self.done = threading.Event()

    @property
    def status(self) -> GoalStatus:
        """Return the current status."""
        return self._status

    @property
    def is_active(self) -> bool:
        """Return True until the goal succeeded, aborted or was canceled."""
        return self._status is GoalStatus.EXECUTING

    @property
    def result(self) -> ResultT | None:
        """Return the final result (None while active, or for an empty result)."""
        return self._result

    def set_feedback(self, feedback: FeedbackT) -> None:
        """Store the latest feedback."""
        self._feedback = feedback

    def take_feedback(self) -> FeedbackT | None:
        """Return the latest feedback once (None when nothing new)."""
        with self._lock:
            feedback, self._feedback = self._feedback, None
        return feedback

    def _finish(self, status: GoalStatus, result: ResultT | None) -> bool:
        with self._lock:
            if self._status is not GoalStatus.EXECUTING:
                return False
            self._status = status
            self._result = result
        self.done.set()
        return True

    def succeed(self, result: ResultT) -> bool:
        """End the goal successfully; return False when it had ended already."""
        return self._finish(GoalStatus.SUCCEEDED, result)

    def abort(self, result: ResultT) -> bool:
        """End the goal as aborted; return False when it had ended already."""
        return self._finish(GoalStatus.ABORTED, result)

    def cancel(self, result: ResultT | None = None) -> bool:
        """End the goal as canceled; return False when it had ended already."""
        return self._finish(GoalStatus.CANCELED, result)
