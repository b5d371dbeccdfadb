"""Actions: goals with feedback, cancellation and results, on three services and two topics."""

from ar4sim.graph.action.client import ActionClient, ClientGoalHandle
from ar4sim.graph.action.goal_status import (
    CancelResponse,
    CancelReturnCode,
    GoalResponse,
    GoalStatus,
)
from ar4sim.graph.action.server import ActionServer, ServerGoalHandle

__all__ = [
    "ActionClient",
    "ActionServer",
    "CancelResponse",
    "CancelReturnCode",
    "ClientGoalHandle",
    "GoalResponse",
    "GoalStatus",
    "ServerGoalHandle",
]
