"""A service client: asks /add_two_ints for A + B (`add_two_ints_client.py A B`) and prints it."""

import sys

import rclpy
from example_interfaces.srv import AddTwoInts
from rclpy.node import Node


class AddTwoIntsClient(Node):
    """Sends one request and waits for its answer."""

    def __init__(self):
        super().__init__("add_two_ints_client")
        self.client = self.create_client(AddTwoInts, "add_two_ints")
        while not self.client.wait_for_service(timeout_sec=1.0):
            self.get_logger().info("service not available, waiting again...")

    def add(self, a, b):
        """Return the server's sum of a and b."""
        request = AddTwoInts.Request()
        request.a = a
        request.b = b
        future = self.client.call_async(request)
        rclpy.spin_until_future_complete(self, future)
        return future.result().sum


def main(args=None):
    """Add the two integers given on the command line."""
    rclpy.init(args=args)
    a, b = int(sys.argv[1]), int(sys.argv[2])
    node = AddTwoIntsClient()
    total = node.add(a, b)
    node.get_logger().info(f"Result of add_two_ints: for {a} + {b} = {total}")
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
