"""The trajectory controller's node: its topics, action and query service.

`~/joint_trajectory`, `~/controller_state`, `~/follow_joint_trajectory`, `~/query_state`.
"""

from __future__ import annotations

import uuid
from typing import Any

from ar4sim.control.controllers.joint_trajectory import (
    JointTrajectoryController,
    TrajectoryGoalHandle,
)
from ar4sim.nodes.controller_manager.controllers.action_bridge import ActionBridge
from ar4sim.nodes.controller_manager.controllers.base import ControllerNode
from ar4sim.nodes.controller_manager.conversions import (
    controller_state_msg,
    point_msg,
    stamp_s,
    trajectory_feedback_msg,
    trajectory_from_msg,
    trajectory_goal_from_msg,
    trajectory_result_msg,
)

ACTION_TYPE = "control_msgs/action/FollowJointTrajectory"


class JointTrajectoryNode(ControllerNode):
    """Connects a `JointTrajectoryController` to the graph."""

    def __init__(self, node: Any, controller: JointTrajectoryController, store: Any) -> None:
        super().__init__(node, controller, store)
        self.jtc = controller
        node.create_subscription("trajectory_msgs/msg/JointTrajectory", "~/joint_trajectory",
                                 self._on_trajectory, 10)
        self._state_pub = node.create_publisher(
            "control_msgs/msg/JointTrajectoryControllerState", "~/controller_state", 10)
        controller.on_state = self._publish_state
        node.create_service("control_msgs/srv/QueryTrajectoryState", "~/query_state",
                            self._on_query)
        self.actions = ActionBridge(
            node, ACTION_TYPE, "~/follow_joint_trajectory",
            check=self._check, start=self._start, cancel=self._cancel,
            feedback=lambda fb: trajectory_feedback_msg(store, fb),
            result=lambda r: trajectory_result_msg(store, r),
            monitor_rate_hz=lambda: controller.params.double("action_monitor_rate"),
        )

    # Stamps are judged against the time of the controller's last cycle: the loop's time (sim
    # time in a world), whatever clock this node keeps.
    def _on_trajectory(self, msg: Any) -> None:
        why = self.jtc.submit_trajectory(trajectory_from_msg(msg))
        if why is not None:
            self.node.get_logger().error(f"trajectory on ~/joint_trajectory ignored: {why}")

    def _publish_state(self) -> None:
        self.publish_sample(self._state_pub, lambda: self.jtc.state_sample, controller_state_msg)

    def _check(self, goal_msg: Any) -> str | None:
        why = self.jtc.check_goal(trajectory_goal_from_msg(goal_msg))
        if why is not None:
            self.node.get_logger().error(f"goal rejected: {why}")
        return why

    def _start(self, goal_msg: Any) -> TrajectoryGoalHandle:
        handle = TrajectoryGoalHandle(trajectory_goal_from_msg(goal_msg), uuid.uuid4().hex)
        self.jtc.accept_goal(handle)
        return handle

    def _cancel(self, handle: Any) -> None:
        self.jtc.cancel_goal(handle)

    def _on_query(self, request: Any, response: Any) -> Any:
        answer = self.jtc.query_state(stamp_s(request.time))
        response.success = answer.success
        response.message = answer.message
        if answer.point is not None:
            response.name = list(answer.name)
            msg = point_msg(self.store, answer.point)
            response.position = msg.positions
            response.velocity = msg.velocities
            response.acceleration = msg.accelerations
        return response

    def close(self) -> None:
        """Stop publishing from the loop, then destroy the node."""
        self.jtc.on_state = None
        super().close()
