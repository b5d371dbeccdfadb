"""Actions (rclpy's `rclpy.action`): servers and clients over `ar4sim.graph.action`."""

from ar4sim.rclpy.action.client import ActionClient, ClientGoalHandle
from ar4sim.rclpy.action.server import ActionServer, CancelResponse, GoalResponse, ServerGoalHandle

__all__ = [
    "ActionClient",
    "ActionServer",
    "CancelResponse",
    "ClientGoalHandle",
    "GoalResponse",
    "ServerGoalHandle",
]
