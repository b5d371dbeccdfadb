"""A controller's node: named after the controller, in the manager's namespace.

A `ControllerNode` is created when its controller is loaded and destroyed when it is unloaded.
Its callbacks run on the manager node's executor; they talk to the controller only through the
controller's thread-safe methods, never by touching its interfaces.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ar4sim.control.controllers.base import ControllerInterface


class ControllerNode:
    """The node of one loaded controller; subclasses add the type's ROS interface."""

    def __init__(self, node: Any, controller: ControllerInterface, store: Any) -> None:
        self.node = node
        self.controller = controller
        self.store = store
        node.add_on_set_parameters_callback(self._on_set_parameters)

    def _on_set_parameters(self, parameters: list[Any]) -> Any:
        """Pass `ros2 param set` changes to the controller, which checks them first."""
        from ar4sim.graph import SetResult

        values = {p.name: p.value for p in parameters if p.name != "use_sim_time"}
        if not values:
            return SetResult(True)
        why = self.controller.set_parameters(values)
        return SetResult(why is None, why or "")


    def publish_sample(
        self, publisher: Any, sample: Callable[[], Any], to_msg: Callable[[Any, Any], Any]
    ) -> None:
        """Publish the controller's last `sample()` as `to_msg(store, sample)`, if anyone listens.

        The sample and its message are built only where the topic has a subscriber: most runs
        have none on a controller's state topics.
        """
        if publisher.has_subscribers:
            taken = sample()
            if taken is not None:
                publisher.publish(to_msg(self.store, taken))

    def wait_idle(self, timeout_s: float) -> bool:
        """Wait until none of this node's action goals is executing (True when none)."""
        bridge = getattr(self, "actions", None)
        return bridge is None or bool(bridge.wait_idle(timeout_s))

    def close(self) -> None:
        """Detach from the controller and destroy the node."""
        self.node.destroy_node()
