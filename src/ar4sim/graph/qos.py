"""Quality of service: profiles, the ROS presets, and the rmw_zenoh liveliness-token encoding."""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import IntEnum

from ar4sim.graph.errors import InvalidQoSError


class ReliabilityPolicy(IntEnum):
    """Whether samples may be lost (values as in rmw `types.h`)."""

    SYSTEM_DEFAULT = 0
    RELIABLE = 1
    BEST_EFFORT = 2


class DurabilityPolicy(IntEnum):
    """Whether a late subscriber gets samples published before it joined."""

    SYSTEM_DEFAULT = 0
    TRANSIENT_LOCAL = 1
    VOLATILE = 2


class HistoryPolicy(IntEnum):
    """How many samples a queue keeps."""

    SYSTEM_DEFAULT = 0
    KEEP_LAST = 1
    KEEP_ALL = 2


class LivelinessPolicy(IntEnum):
    """How an entity asserts it is alive (only AUTOMATIC is acted on)."""

    SYSTEM_DEFAULT = 0
    AUTOMATIC = 1
    MANUAL_BY_NODE = 2
    MANUAL_BY_TOPIC = 3


# rmw_zenoh's defaults: a token field equal to one of these is written empty.
RMW_DEFAULT_DEPTH = 42
KEEP_ALL_QUEUE_LIMIT = 10_000
"""Queue bound for KEEP_ALL, so that a stalled callback cannot exhaust memory."""


@dataclass(frozen=True)
class QoSProfile:
    """Reliability, history depth and durability of one endpoint (rclpy's QoSProfile)."""

    depth: int = 10
    reliability: ReliabilityPolicy = ReliabilityPolicy.RELIABLE
    durability: DurabilityPolicy = DurabilityPolicy.VOLATILE
    history: HistoryPolicy = HistoryPolicy.KEEP_LAST
    liveliness: LivelinessPolicy = LivelinessPolicy.AUTOMATIC

    def __post_init__(self) -> None:
        if not isinstance(self.depth, int) or self.depth < 0:
            raise InvalidQoSError(
                f"QoS depth must be an integer >= 0 (0 means rmw's default of "
                f"{RMW_DEFAULT_DEPTH}), got {self.depth!r}"
            )
        for field_name, enum in (
            ("reliability", ReliabilityPolicy),
            ("durability", DurabilityPolicy),
            ("history", HistoryPolicy),
            ("liveliness", LivelinessPolicy),
        ):
            value = getattr(self, field_name)
            try:
                object.__setattr__(self, field_name, enum(value))
            except ValueError:
                valid = ", ".join(m.name for m in enum)
                raise InvalidQoSError(
                    f"QoS {field_name} {value!r} is not one of: {valid}"
                ) from None

    def resolved(self) -> QoSProfile:
        """Return the profile with SYSTEM_DEFAULT and depth 0 replaced by rmw_zenoh's defaults."""
        return replace(
            self,
            depth=self.depth or RMW_DEFAULT_DEPTH,
            reliability=(
                ReliabilityPolicy.RELIABLE
                if self.reliability == ReliabilityPolicy.SYSTEM_DEFAULT
                else self.reliability
            ),
            durability=(
                DurabilityPolicy.VOLATILE
                if self.durability == DurabilityPolicy.SYSTEM_DEFAULT
                else self.durability
            ),
            history=(
                HistoryPolicy.KEEP_LAST
                if self.history == HistoryPolicy.SYSTEM_DEFAULT
                else self.history
            ),
            liveliness=(
                LivelinessPolicy.AUTOMATIC
                if self.liveliness == LivelinessPolicy.SYSTEM_DEFAULT
                else self.liveliness
            ),
        )

    @property
    def queue_limit(self) -> int:
        """Return how many samples a receive queue keeps under this profile."""
        q = self.resolved()
        return KEEP_ALL_QUEUE_LIMIT if q.history == HistoryPolicy.KEEP_ALL else q.depth

    @property
    def transient_local(self) -> bool:
        """Return whether late joiners get the last `depth` samples."""
        return self.durability == DurabilityPolicy.TRANSIENT_LOCAL

    def to_token(self) -> str:
        """Return the QoS chunk of an rmw_zenoh liveliness token (empty where rmw's default)."""
        q = self.resolved()

        def enum_field(value: int, default: int) -> str:
            return "" if value == default else str(int(value))

        reliability = enum_field(q.reliability, ReliabilityPolicy.RELIABLE)
        durability = enum_field(q.durability, DurabilityPolicy.VOLATILE)
        history = enum_field(q.history, HistoryPolicy.KEEP_LAST)
        depth = "" if q.depth == RMW_DEFAULT_DEPTH else str(q.depth)
        liveliness = enum_field(q.liveliness, LivelinessPolicy.AUTOMATIC)
        return f"{reliability}:{durability}:{history},{depth}:,:,:{liveliness},,"

    @classmethod
    def from_token(cls, text: str) -> QoSProfile:
        """Parse the QoS chunk of a liveliness token; raise InvalidQoSError if malformed."""
        groups = text.split(":")
        if len(groups) != 6:
            raise InvalidQoSError(
                f"QoS token {text!r} has {len(groups)} ':'-separated groups, expected 6 "
                "(R:D:H,depth:deadline:lifespan:liveliness)"
            )
        try:
            history_text, _, depth_text = groups[2].partition(",")
            liveliness_text = groups[5].split(",")[0]
            return cls(
                depth=int(depth_text) if depth_text else RMW_DEFAULT_DEPTH,
                reliability=ReliabilityPolicy(int(groups[0]) if groups[0] else 1),
                durability=DurabilityPolicy(int(groups[1]) if groups[1] else 2),
                history=HistoryPolicy(int(history_text) if history_text else 1),
                liveliness=LivelinessPolicy(int(liveliness_text) if liveliness_text else 1),
            )
        except ValueError as exc:
            raise InvalidQoSError(f"QoS token {text!r} is malformed: {exc}") from exc


def as_profile(qos: QoSProfile | int) -> QoSProfile:
    """Return `qos` as a profile; an int is a KEEP_LAST depth, as rclpy accepts."""
    if isinstance(qos, QoSProfile):
        return qos
    if isinstance(qos, bool) or not isinstance(qos, int):
        raise InvalidQoSError(f"QoS must be a QoSProfile or a history depth (int), got {qos!r}")
    return QoSProfile(depth=qos)


qos_profile_default = QoSProfile(depth=10)
"""RELIABLE, VOLATILE, KEEP_LAST 10 (rmw_qos_profile_default)."""

qos_profile_sensor_data = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
"""BEST_EFFORT, VOLATILE, KEEP_LAST 5 (rmw_qos_profile_sensor_data)."""

qos_profile_services_default = QoSProfile(depth=10)
"""RELIABLE, VOLATILE, KEEP_LAST 10 (rmw_qos_profile_services_default)."""

qos_profile_system_default = QoSProfile(
    depth=0,
    reliability=ReliabilityPolicy.SYSTEM_DEFAULT,
    durability=DurabilityPolicy.SYSTEM_DEFAULT,
    history=HistoryPolicy.SYSTEM_DEFAULT,
)
"""Whatever the middleware prefers (rmw_zenoh: RELIABLE, VOLATILE, KEEP_LAST 42)."""

qos_profile_latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: robot_description, tf_static, action status."""

qos_profile_action_status_default = qos_profile_latched
"""rcl_action's status profile (RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1)."""

qos_profile_parameter_events = QoSProfile(depth=1000)
"""RELIABLE, VOLATILE, KEEP_LAST 1000 (rmw_qos_profile_parameter_events)."""


class QoSPresetProfiles:
    """The named presets, looked up as `QoSPresetProfiles.get_from_short_key("sensor_data")`."""

    SYSTEM_DEFAULT = qos_profile_system_default
    SENSOR_DATA = qos_profile_sensor_data
    SERVICES_DEFAULT = qos_profile_services_default
    PARAMETER_EVENTS = qos_profile_parameter_events
    ACTION_STATUS_DEFAULT = qos_profile_action_status_default
    DEFAULT = qos_profile_default

    @classmethod
    def short_keys(cls) -> list[str]:
        """Return the preset names in lower case, as `ros2 topic --qos-profile` takes them."""
        return [
            "system_default",
            "sensor_data",
            "services_default",
            "parameter_events",
            "action_status_default",
            "default",
        ]

    @classmethod
    def get_from_short_key(cls, name: str) -> QoSProfile:
        """Return the preset called `name`; raise InvalidQoSError listing the valid names."""
        key = name.strip().upper()
        if name.strip().lower() not in cls.short_keys():
            raise InvalidQoSError(
                f"unknown QoS preset {name!r}; valid: {', '.join(cls.short_keys())}"
            )
        profile: QoSProfile = getattr(cls, key)
        return profile
