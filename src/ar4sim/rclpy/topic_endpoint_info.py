"""TopicEndpointInfo (rclpy's): one publisher or subscription of a topic, as the graph sees it."""

from __future__ import annotations

from enum import IntEnum
from typing import Any


class TopicEndpointTypeEnum(IntEnum):
    """Whether an endpoint publishes or subscribes."""

    INVALID = 0
    PUBLISHER = 1
    SUBSCRIPTION = 2


class TopicEndpointInfo:
    """Node, type, kind and QoS of one endpoint of a topic."""

    def __init__(
        self, *, node_name: str = "", node_namespace: str = "", topic_type: str = "",
        topic_type_hash: str = "", endpoint_type: TopicEndpointTypeEnum = (
            TopicEndpointTypeEnum.INVALID
        ), endpoint_gid: list[int] | None = None, qos_profile: Any = None,
    ) -> None:  # fmt: skip
        self.node_name = node_name
        self.node_namespace = node_namespace
        self.topic_type = topic_type
        self.topic_type_hash = topic_type_hash
        self.endpoint_type = endpoint_type
        self.endpoint_gid = list(endpoint_gid or [])
        self.qos_profile = qos_profile

    def __str__(self) -> str:
        return "\n".join([
            f"Node name: {self.node_name}",
            f"Node namespace: {self.node_namespace}",
            f"Topic type: {self.topic_type}",
            f"Topic type hash: {self.topic_type_hash}",
            f"Endpoint type: {self.endpoint_type.name}",
            f"QoS profile: {self.qos_profile}",
        ])  # fmt: skip
