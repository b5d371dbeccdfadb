"""A controller's node: named after the controller, in the manager's namespace.

A `ControllerNode` is created when its controller is loaded and destroyed when it is unloaded.
Its callbacks run on the manager node's executor; they talk to the controller only through the
controller's thread-safe methods, never by touching its interfaces.
"""

from __future__ import annotations

from typing import Any

from ar4sim.control.controllers.base import ControllerInterface


class ControllerNode:
    """The node of one loaded controller; subclasses add the type's ROS interface."""

    def __init__(self, node: Any, controller: ControllerInterface, store: Any) -> None:
        self.node = node
        self.controller = controller
        self.store = store


    def close(self) -> None:
        """Detach from the controller and destroy the node."""
        self.node.destroy_node()
