"""StaticTransformBroadcaster: latches transforms on `/tf_static`, as tf2_ros's does.

Every call publishes all the frames sent so far (the newest transform of each child frame) in
one message, so that a late subscriber, which gets only the last message, still gets them all.
"""

from __future__ import annotations

from typing import Any

from ..qos import DurabilityPolicy, HistoryPolicy, QoSProfile
from ..rosidl import interface_class
from .transform_broadcaster import TF_MESSAGE, as_transform_list


class StaticTransformBroadcaster:
    """Publishes static transforms on `/tf_static` (depth 1, transient local by default)."""

    def __init__(self, node: Any, qos: QoSProfile | int | None = None) -> None:
        if qos is None:
            qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             history=HistoryPolicy.KEEP_LAST)
        tf_message = interface_class(TF_MESSAGE)
        self.pub_tf = node.create_publisher(tf_message, "/tf_static", qos)
        self.net_message = tf_message()
        self._child_frame_ids: set[str] = set()

    def sendTransform(self, transform: Any) -> None:  # tf2_ros's name
        """Add or replace the given transforms, then publish every one held."""
        held = list(self.net_message.transforms)
        for t_in in as_transform_list(transform):
            if t_in.child_frame_id in self._child_frame_ids:
                held = [t_in if t.child_frame_id == t_in.child_frame_id else t for t in held]
            else:
                self._child_frame_ids.add(t_in.child_frame_id)
                held.append(t_in)
        self.net_message.transforms = held
        self.pub_tf.publish(self.net_message)
