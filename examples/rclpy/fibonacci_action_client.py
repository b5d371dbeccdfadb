"""An action client: sends /fibonacci a goal (`fibonacci_action_client.py [ORDER]`, default 5).

It logs the feedback as it comes and the result at the end, then shuts down.
"""

import sys

import rclpy
from example_interfaces.action import Fibonacci
from rclpy.action import ActionClient
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node


class FibonacciActionClient(Node):
    """Sends one goal and follows it through callbacks."""

    def __init__(self):
        super().__init__("fibonacci_action_client")
        self.client = ActionClient(self, Fibonacci, "fibonacci")

    def send_goal(self, order):
        """Send the goal once the server is there."""
        goal = Fibonacci.Goal()
        goal.order = order
        self.client.wait_for_server()
        future = self.client.send_goal_async(goal, feedback_callback=self.on_feedback)
        future.add_done_callback(self.on_goal_response)

    def on_goal_response(self, future):
        """Ask for the result of an accepted goal."""
        goal_handle = future.result()
        if not goal_handle.accepted:
            self.get_logger().info("Goal rejected :(")
            rclpy.shutdown()
            return
        self.get_logger().info("Goal accepted :)")
        goal_handle.get_result_async().add_done_callback(self.on_result)

    def on_feedback(self, feedback_msg):
        """Log the sequence so far."""
        self.get_logger().info(f"Received feedback: {list(feedback_msg.feedback.sequence)}")

    def on_result(self, future):
        """Log the result and end the program."""
        result = future.result().result
        self.get_logger().info(f"Result: {list(result.sequence)}")
        rclpy.shutdown()


def main(args=None):
    """Send one goal and spin until its result came."""
    rclpy.init(args=args)
    order = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    node = FibonacciActionClient()
    node.send_goal(order)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
