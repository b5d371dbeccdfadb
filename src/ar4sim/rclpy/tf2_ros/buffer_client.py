"""BufferClient: tf2_ros's client of a remote buffer server, which this layer does not provide."""

from __future__ import annotations

from typing import Any


class BufferClient:
    """Not provided: there is no tf2 buffer server (`tf2_msgs/action/LookupTransform`) to ask."""

    def __init__(self, node: Any, ns: str, check_frequency: float = 10.0,
                 timeout_padding: Any = None) -> None:
        raise NotImplementedError(
            "tf2_ros.BufferClient: no tf2 buffer server exists on this graph; use a Buffer "
            "with a TransformListener"
        )
