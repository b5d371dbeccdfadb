"""rclpy.lifecycle: managed nodes, managed entities and the publisher that obeys activation."""

from ar4sim.rclpy.lifecycle.managed_entity import ManagedEntity, SimpleManagedEntity
from ar4sim.rclpy.lifecycle.node import (
    LifecycleNode,
    LifecycleNodeMixin,
    LifecycleState,
    TransitionCallbackReturn,
)
from ar4sim.rclpy.lifecycle.publisher import LifecyclePublisher

# rclpy offers the short names as well.
Node = LifecycleNode
Publisher = LifecyclePublisher
State = LifecycleState

__all__ = [
    "LifecycleNode",
    "LifecycleNodeMixin",
    "LifecyclePublisher",
    "LifecycleState",
    "ManagedEntity",
    "Node",
    "Publisher",
    "SimpleManagedEntity",
    "State",
    "TransitionCallbackReturn",
]
