"""foxglove_bridge's parameters, by upstream's names, declared once and checked at start.

Names and meanings follow ros-foxglove-bridge's ROS 2 node (the Jazzy release). Two defaults
differ on purpose: `address` is 127.0.0.1 (ar4sim listens on loopback unless told otherwise) and
`capabilities` lists what this bridge offers; upstream capabilities it does not offer are
accepted and reported once at start.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.graph import Node


class BridgeParameterError(ValueError):
    """A parameter of foxglove_bridge has a value the bridge cannot use."""


ALL_TOPICS = (".*",)
OFFERED_CAPABILITIES = ("clientPublish", "connectionGraph", "assets", "time")
"""Capabilities this bridge implements (`time` only takes effect with use_sim_time)."""
NOT_OFFERED_CAPABILITIES = ("parameters", "parametersSubscribe", "services")
"""Upstream capabilities that are accepted and left out (`capabilities` defaults name them)."""
DEFAULT_ASSET_URI_ALLOWLIST = (
    r"^package://(?:[-\w%]+/)*[-\w%.]+\.(?:dae|fbx|glb|gltf|jpeg|jpg|mtl|obj|png|stl|tif|tiff|"
    r"urdf|webp|xacro)$",
)


@dataclass(frozen=True)
class BridgeParameters:
    """What the bridge runs with; `__post_init__` refuses values it cannot use."""

    port: int = 8765
    address: str = "127.0.0.1"
    tls: bool = False
    certfile: str = ""
    keyfile: str = ""
    topic_whitelist: tuple[str, ...] = ALL_TOPICS
    param_whitelist: tuple[str, ...] = ALL_TOPICS
    service_whitelist: tuple[str, ...] = ALL_TOPICS
    client_topic_whitelist: tuple[str, ...] = ALL_TOPICS
    min_qos_depth: int = 1
    max_qos_depth: int = 10
    num_threads: int = 0
    send_buffer_limit: int = 10_000_000
    capabilities: tuple[str, ...] = OFFERED_CAPABILITIES
    include_hidden: bool = False
    asset_uri_allowlist: tuple[str, ...] = DEFAULT_ASSET_URI_ALLOWLIST
    ignore_unresponsive_param_nodes: bool = True
    message_backlog_size: int = 1024

    def __post_init__(self) -> None:
        if not 0 <= self.port <= 65535:
            raise BridgeParameterError(
                f"port must be within 0..65535 (0: any free port), got {self.port}")
        if not self.address:
            raise BridgeParameterError("address must name an interface to listen on, e.g. "
                                       "127.0.0.1 (loopback) or 0.0.0.0 (every interface)")
        if self.min_qos_depth < 0 or self.max_qos_depth < self.min_qos_depth:
            raise BridgeParameterError(
                f"need 0 <= min_qos_depth <= max_qos_depth, got {self.min_qos_depth} and "
                f"{self.max_qos_depth}")
        if self.message_backlog_size < 1:
            raise BridgeParameterError(
                f"message_backlog_size must be >= 1 message, got {self.message_backlog_size}")
        if self.tls and not (self.certfile and self.keyfile):
            raise BridgeParameterError("tls:=true needs certfile and keyfile (PEM files)")
        known = OFFERED_CAPABILITIES + NOT_OFFERED_CAPABILITIES
        for name in self.capabilities:
            if name not in known:
                raise BridgeParameterError(
                    f"capabilities: unknown capability '{name}'; valid: {', '.join(known)}")
        for what in ("topic_whitelist", "param_whitelist", "service_whitelist",
                     "client_topic_whitelist", "asset_uri_allowlist"):
            for pattern in getattr(self, what):
                try:
                    re.compile(pattern)
                except re.error as exc:
                    raise BridgeParameterError(
                        f"{what}: '{pattern}' is not a regular expression ({exc})") from None

    def has(self, capability: str) -> bool:
        """Tell whether `capability` is asked for."""
        return capability in self.capabilities

    def left_out(self) -> list[str]:
        """Return the capabilities asked for that this bridge does not offer."""
        return [c for c in self.capabilities if c in NOT_OFFERED_CAPABILITIES]


DESCRIPTIONS = {
    "port": "TCP port of the WebSocket server (0: any free port)",
    "address": "interface to listen on: 127.0.0.1 (loopback, default) or 0.0.0.0 (all)",
    "tls": "serve wss:// with certfile and keyfile",
    "certfile": "PEM certificate for tls",
    "keyfile": "PEM private key (PKCS#8) for tls",
    "topic_whitelist": "regexes; a topic is offered when one matches its whole name",
    "param_whitelist": "regexes of parameters offered (parameters capability: not offered here)",
    "service_whitelist": "regexes of services offered (services capability: not offered here)",
    "client_topic_whitelist": "regexes of topics a client may publish on",
    "min_qos_depth": "least history depth of the bridge's subscriptions",
    "max_qos_depth": "greatest history depth of the bridge's subscriptions",
    "num_threads": "worker threads (the SDK's own; accepted for compatibility)",
    "send_buffer_limit": "bytes queued per client (accepted; message_backlog_size bounds queues)",
    "capabilities": "what clients may do: " + ", ".join(OFFERED_CAPABILITIES),
    "include_hidden": "offer hidden topics too (a name token starting with '_')",
    "asset_uri_allowlist": "regexes of asset URIs (package://…) a client may fetch",
    "ignore_unresponsive_param_nodes": "accepted for compatibility",
    "message_backlog_size": "messages queued per client before the oldest is dropped",
}


def read_parameters(node: Node) -> BridgeParameters:
    """Declare the bridge's parameters on `node`; return them checked (BridgeParameterError).

    The string lists accept one string as well (`topic_whitelist:=/left/.*`), as a launch file
    argument often gives one.
    """
    from ar4sim.graph import ParameterDescriptor

    defaults = BridgeParameters()
    values: dict[str, Any] = {}
    for name, description in DESCRIPTIONS.items():
        default = getattr(defaults, name)
        listed = isinstance(default, tuple)
        descriptor = ParameterDescriptor(name=name, description=description, read_only=True,
                                         dynamic_typing=listed)
        value = node.declare_parameter(name, list(default) if listed else default,
                                       descriptor).value
        if listed:
            value = _strings(name, value)
        elif type(value) is not type(default):
            raise BridgeParameterError(
                f"{name} must be of type {type(default).__name__}, got {value!r}")
        values[name] = value
    return BridgeParameters(**values)


def _strings(name: str, value: Any) -> tuple[str, ...]:
    if isinstance(value, str):
        return (value,)
    if isinstance(value, (list, tuple)) and all(isinstance(v, str) for v in value):
        return tuple(value)
    raise BridgeParameterError(f"{name} must be a list of strings, got {value!r}")
