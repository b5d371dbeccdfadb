"""LifecyclePublisher: a publisher that sends only while its lifecycle node is active."""

from __future__ import annotations

from typing import Any

from ar4sim.rclpy.lifecycle.managed_entity import SimpleManagedEntity
from ar4sim.rclpy.publisher import Publisher


class LifecyclePublisher(SimpleManagedEntity, Publisher):
    """A Publisher whose `publish` does nothing until the node is activated."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        SimpleManagedEntity.__init__(self)
        Publisher.__init__(self, *args, **kwargs)

    @SimpleManagedEntity.when_enabled
    def publish(self, msg: Any) -> None:
        """Send `msg` while the node is active; drop it otherwise."""
        Publisher.publish(self, msg)
