"""An action server: /fibonacci (example_interfaces/action/Fibonacci) counts out a sequence.

Each new number goes out as feedback; the whole sequence is the result.
"""

import time

import rclpy
from example_interfaces.action import Fibonacci
from rclpy.action import ActionServer
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

STEP_S = 0.1  # the pause between numbers, so that feedback can be seen arriving


class FibonacciActionServer(Node):
    """Runs one Fibonacci goal at a time."""

    def __init__(self):
        super().__init__("fibonacci_action_server")
        self.server = ActionServer(self, Fibonacci, "fibonacci", self.execute)

    def execute(self, goal_handle):
        """Compute `order` numbers after 0, 1, sending each as feedback."""
        self.get_logger().info("Executing goal...")
        feedback = Fibonacci.Feedback()
        feedback.sequence = [0, 1]
        for _ in range(1, goal_handle.request.order):
            feedback.sequence.append(feedback.sequence[-1] + feedback.sequence[-2])
            self.get_logger().info(f"Feedback: {list(feedback.sequence)}")
            goal_handle.publish_feedback(feedback)
            time.sleep(STEP_S)
        goal_handle.succeed()
        result = Fibonacci.Result()
        result.sequence = feedback.sequence
        return result


def main(args=None):
    """Serve goals until Ctrl-C."""
    rclpy.init(args=args)
    node = FibonacciActionServer()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
