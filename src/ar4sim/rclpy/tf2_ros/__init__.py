"""tf2_ros over the rclpy layer: the transform buffer, its listener and its broadcasters.

Jazzy's names: `Buffer`, `TransformListener`, `TransformBroadcaster`,
`StaticTransformBroadcaster`, and tf2's exceptions (`TransformException` and its kinds).
"""

from .buffer import Buffer
from .buffer_client import BufferClient
from .buffer_core import BufferCore
from .exceptions import (
    ConnectivityException,
    ExtrapolationException,
    InvalidArgumentException,
    LookupException,
    NotImplementedException,
    TimeoutException,
    TransformException,
    TypeException,
)
from .static_transform_broadcaster import StaticTransformBroadcaster
from .transform_broadcaster import TransformBroadcaster
from .transform_listener import TransformListener

__all__ = [
    "Buffer",
    "BufferClient",
    "BufferCore",
    "ConnectivityException",
    "ExtrapolationException",
    "InvalidArgumentException",
    "LookupException",
    "NotImplementedException",
    "StaticTransformBroadcaster",
    "TimeoutException",
    "TransformBroadcaster",
    "TransformException",
    "TransformListener",
    "TypeException",
]
