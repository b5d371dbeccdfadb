"""Sends the left arm a six-joint trajectory goal and prints the result's error_code.

The action is the joint trajectory controller's FollowJointTrajectory of the dual-arm system
(`/left/joint_trajectory_controller/follow_joint_trajectory`); error_code 0 is SUCCESSFUL.
`send_trajectory.py [P1 ... P6]` sets the goal's joint positions (rad).
"""

import sys

import rclpy
from builtin_interfaces.msg import Duration
from control_msgs.action import FollowJointTrajectory
from rclpy.action import ActionClient
from rclpy.node import Node
from trajectory_msgs.msg import JointTrajectoryPoint

ACTION = "/left/joint_trajectory_controller/follow_joint_trajectory"
JOINTS = [f"joint_{i}" for i in range(1, 7)]
DEFAULT_POSITIONS = [0.3, -0.2, 0.2, 0.0, 0.4, 0.0]


def main(args=None):
    """Send one goal, wait for its result, print its error code."""
    rclpy.init(args=args)
    positions = [float(v) for v in sys.argv[1:7]] or DEFAULT_POSITIONS
    node = Node("send_trajectory")
    client = ActionClient(node, FollowJointTrajectory, ACTION)
    if not client.wait_for_server(timeout_sec=20.0):
        node.get_logger().error(f"no action server on {ACTION}")
        sys.exit(1)

    goal = FollowJointTrajectory.Goal()
    goal.trajectory.joint_names = JOINTS
    goal.trajectory.points = [
        JointTrajectoryPoint(positions=positions, time_from_start=Duration(sec=1, nanosec=0))
    ]
    sent = client.send_goal_async(goal)
    rclpy.spin_until_future_complete(node, sent)
    goal_handle = sent.result()
    if not goal_handle.accepted:
        node.get_logger().error("the goal was rejected")
        sys.exit(1)
    node.get_logger().info("goal accepted, waiting for the result")

    finished = goal_handle.get_result_async()
    rclpy.spin_until_future_complete(node, finished)
    result = finished.result().result
    print(f"error_code: {result.error_code}", flush=True)

    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
