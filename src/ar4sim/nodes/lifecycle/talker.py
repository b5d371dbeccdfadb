"""`lifecycle lifecycle_talker`: a managed node that says 'Lifecycle HelloWorld #N' when active.

As ROS 2's lifecycle demo: it starts unconfigured; configure makes its publisher and timer,
activate lets the timer publish on `lifecycle_chatter` once per `period_s`, deactivate stops it,
cleanup and shutdown release both.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.nodes.demo_nodes.spin import spin_until_shutdown

if TYPE_CHECKING:
    from ar4sim.graph.lifecycle import CallbackReturn, State
    from ar4sim.nodes.registry import RunContext


def main(run: RunContext) -> int:
    """Serve the lifecycle services until shutdown."""
    from ar4sim.graph.lifecycle import CallbackReturn, LifecycleNode

    class LifecycleTalker(LifecycleNode):
        def __init__(self) -> None:
            super().__init__(run.graph, "lc_talker", cli_args=run.argv)
            self.period_s = float(self.declare_parameter("period_s", 1.0).value)
            self.count = 0
            self.active = False
            self.publisher: Any = None
            self.timer: Any = None

        def on_configure(self, previous: State) -> CallbackReturn:
            self.publisher = self.create_publisher("std_msgs/msg/String", "lifecycle_chatter", 10)
            self.timer = self.create_timer(self.period_s, self.publish)
            self.get_logger().info(f"on_configure() is called from state {previous.label}.")
            return CallbackReturn.SUCCESS

        def on_activate(self, previous: State) -> CallbackReturn:
            self.active = True
            self.get_logger().info(f"on_activate() is called from state {previous.label}.")
            return CallbackReturn.SUCCESS

        def on_deactivate(self, previous: State) -> CallbackReturn:
            self.active = False
            self.get_logger().info(f"on_deactivate() is called from state {previous.label}.")
            return CallbackReturn.SUCCESS

        def on_cleanup(self, previous: State) -> CallbackReturn:
            self.release()
            self.get_logger().info(f"on_cleanup() is called from state {previous.label}.")
            return CallbackReturn.SUCCESS

        def on_shutdown(self, previous: State) -> CallbackReturn:
            self.release()
            self.get_logger().info(f"on_shutdown() is called from state {previous.label}.")
            return CallbackReturn.SUCCESS

        def release(self) -> None:
            self.active = False
            if self.timer is not None:
                self.timer.destroy()
            if self.publisher is not None:
                self.publisher.destroy()
            self.timer = self.publisher = None

        def publish(self) -> None:
            if not self.active or self.publisher is None:
                return
            self.count += 1
            text = f"Lifecycle HelloWorld #{self.count}"
            self.get_logger().info(f"Lifecycle publisher is active. Publishing: [{text}]")
            self.publisher.publish(run.graph.store.new("std_msgs/msg/String", data=text))

    return spin_until_shutdown(LifecycleTalker(), run)
