"""Talker: publishes "Hello World: N" on /chatter twice a second (std_msgs/msg/String)."""

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from std_msgs.msg import String


class Talker(Node):
    """Counts up and says so on /chatter."""

    def __init__(self):
        super().__init__("talker")
        self.count = 0
        self.publisher = self.create_publisher(String, "chatter", 10)
        self.timer = self.create_timer(0.5, self.on_timer)

    def on_timer(self):
        """Publish the next greeting."""
        msg = String()
        msg.data = f"Hello World: {self.count}"
        self.get_logger().info(f'Publishing: "{msg.data}"')
        self.publisher.publish(msg)
        self.count += 1


def main(args=None):
    """Spin the talker until Ctrl-C."""
    rclpy.init(args=args)
    node = Talker()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
