"""A timer that runs on the node's clock, shown with `use_sim_time`.

Run it with `--ros-args -p use_sim_time:=true` and the timer ticks once per simulated second, as
the /clock topic counts them, however fast or slow the simulation runs against the wall;
without it, once per wall-clock second.
"""

import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

PERIOD_S = 1.0


class SimTimeTimer(Node):
    """Logs the node's time and the wall's at every tick."""

    def __init__(self):
        super().__init__("sim_time_timer")
        use_sim_time = self.get_parameter("use_sim_time").value
        self.get_logger().info(f"use_sim_time: {use_sim_time}")
        self.wall_start = time.monotonic()
        self.timer = self.create_timer(PERIOD_S, self.on_tick)

    def on_tick(self):
        """Log how far the node's clock and the wall have come."""
        now = self.get_clock().now()
        wall = time.monotonic() - self.wall_start
        self.get_logger().info(f"tick at {now.nanoseconds / 1e9:.3f} s, wall {wall:.3f} s")


def main(args=None):
    """Spin until Ctrl-C."""
    rclpy.init(args=args)
    node = SimTimeTimer()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
