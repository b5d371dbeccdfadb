"""Liveliness tokens: how rmw_zenoh announces nodes and endpoints, and how they are parsed back."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from ar4sim.graph.qos import QoSProfile

PREFIX = "@ros2_lv"
DEFAULT_ENCLAVE = "/"


class EntityKind(StrEnum):
    """The token kinds: node, publisher, subscription, service server, service client."""

    NODE = "NN"
    PUBLISHER = "MP"
    SUBSCRIPTION = "MS"
    SERVICE = "SS"
    CLIENT = "SC"


def mangle(name: str) -> str:
    """Return `name` with every '/' turned into '%' (rmw's mangling, no escaping)."""
    return name.replace("/", "%")


def demangle(chunk: str) -> str:
    """Return the name a mangled chunk stands for."""
    return chunk.replace("%", "/")


def ros_type_name(dds_type: str) -> str:
    """Return `pkg/msg/T` for `pkg::msg::dds_::T_`; other names unchanged."""
    parts = dds_type.split("::")
    if len(parts) == 4 and parts[2] == "dds_" and parts[3].endswith("_"):
        return f"{parts[0]}/{parts[1]}/{parts[3][:-1]}"
    return dds_type


def _decimal(chunk: str) -> int:
    """Return the number a token chunk spells as rmw_zenoh writes it; raise ValueError if not.

    rmw_zenoh writes plain decimals (std::to_string); int() would also take ' 1', '+1', '1_0'
    and other scripts' digits, keys no peer writes, which would then name another key's entity.
    """
    if not (chunk.isascii() and chunk.isdigit()) or (len(chunk) > 1 and chunk[0] == "0"):
        raise ValueError(f"{chunk!r} is not a plain decimal")
    return int(chunk)


@dataclass(frozen=True)
class EntityToken:
    """One parsed liveliness token: a node (NN) or one of its endpoints."""

    domain_id: int
    zid: str
    node_id: int
    entity_id: int
    kind: EntityKind
    enclave: str
    namespace: str
    node_name: str
    topic: str = ""
    dds_type: str = ""
    type_hash: str = ""
    qos: QoSProfile | None = None

    @property
    def node_fqn(self) -> str:
        """Return the node's fully qualified name, e.g. `/left/robot_state_publisher`."""
        ns = self.namespace.rstrip("/")
        return f"{ns}/{self.node_name}"

    @property
    def type_name(self) -> str:
        """Return the ROS type name, e.g. `std_msgs/msg/String`."""
        return ros_type_name(self.dds_type)

    def key(self) -> str:
        """Return the token's key expression."""
        head = (
            f"{PREFIX}/{self.domain_id}/{self.zid}/{self.node_id}/{self.entity_id}/"
            f"{self.kind.value}/{mangle(self.enclave)}/{mangle(self.namespace)}/"
            f"{mangle(self.node_name)}"
        )
        if self.kind == EntityKind.NODE:
            return head
        qos = (self.qos or QoSProfile()).to_token()
        return f"{head}/{mangle(self.topic)}/{mangle(self.dds_type)}/{mangle(self.type_hash)}/{qos}"

    @classmethod
    def parse(cls, key: str) -> EntityToken | None:
        """Return the token a key stands for, or None when it is not a valid rmw_zenoh token."""
        chunks = key.split("/")
        if len(chunks) < 9 or chunks[0] != PREFIX or any(not c for c in chunks):
            return None
        try:
            kind = EntityKind(chunks[5])
            domain_id, node_id, entity_id = (_decimal(chunks[i]) for i in (1, 3, 4))
        except ValueError:
            return None
        common = dict(
            domain_id=domain_id,
            zid=chunks[2],
            node_id=node_id,
            entity_id=entity_id,
            kind=kind,
            enclave=demangle(chunks[6]),
            namespace=demangle(chunks[7]),
            node_name=demangle(chunks[8]),
        )
        if kind == EntityKind.NODE:
            return cls(**common)  # type: ignore[arg-type]
        if len(chunks) < 13:
            return None
        try:
            qos = QoSProfile.from_token(chunks[12])
        except ValueError:
            qos = None
        return cls(
            **common,  # type: ignore[arg-type]
            topic=demangle(chunks[9]),
            dds_type=demangle(chunks[10]),
            type_hash=demangle(chunks[11]),
            qos=qos,
        )


class Announcement:
    """A declared liveliness token: the entity is in the graph until `undeclare`."""

    def __init__(self, token: EntityToken, zenoh_token: object) -> None:
        self.token = token
        self.key_expr = token.key()
        self._zenoh_token = zenoh_token

    def undeclare(self) -> None:
        """Remove the entity from the graph (idempotent)."""
        if self._zenoh_token is not None:
            self._zenoh_token.undeclare()  # type: ignore[attr-defined]
            self._zenoh_token = None
