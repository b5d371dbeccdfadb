"""A service server: /add_two_ints (example_interfaces/srv/AddTwoInts) answers a + b."""

import rclpy
from example_interfaces.srv import AddTwoInts
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node


class AddTwoIntsServer(Node):
    """Adds the two integers of each request."""

    def __init__(self):
        super().__init__("add_two_ints_server")
        self.service = self.create_service(AddTwoInts, "add_two_ints", self.on_request)

    def on_request(self, request, response):
        """Fill in the sum."""
        response.sum = request.a + request.b
        self.get_logger().info(f"Incoming request: a: {request.a} b: {request.b}")
        return response


def main(args=None):
    """Serve until Ctrl-C."""
    rclpy.init(args=args)
    node = AddTwoIntsServer()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
