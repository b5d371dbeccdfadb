"""TransformBroadcaster: publishes TransformStamped messages on `/tf`, as tf2_ros's does."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from ..qos import QoSProfile
from ..rosidl import interface_class

TF_MESSAGE = "tf2_msgs/msg/TFMessage"


def as_transform_list(transform: Any) -> list[Any]:
    """Return one TransformStamped, or an iterable of them, as a list."""
    if isinstance(transform, list):
        return transform
    if isinstance(transform, Iterable):
        return list(transform)
    return [transform]


class TransformBroadcaster:
    """Publishes dynamic transforms on `/tf` (QoS depth 100 unless `qos` says otherwise)."""

    def __init__(self, node: Any, qos: QoSProfile | int = 100) -> None:
        self._tf_message = interface_class(TF_MESSAGE)
        self.pub_tf = node.create_publisher(self._tf_message, "/tf", qos)

    def sendTransform(self, transform: Any) -> None:  # tf2_ros's name
        """Publish one TransformStamped or a list of them in one TFMessage."""
        self.pub_tf.publish(self._tf_message(transforms=as_transform_list(transform)))
