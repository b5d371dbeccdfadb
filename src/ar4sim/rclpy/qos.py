"""Quality of service as rclpy names it, mapped onto the graph's profiles (`ar4sim.graph.qos`).

An rclpy `QoSProfile` holds every rmw policy; the graph acts on history, depth, reliability,
durability and liveliness, so `_to_graph()` is the one mapping, and the presets take those
values from the graph's presets.
"""

from __future__ import annotations

import warnings
from enum import Enum, IntEnum
from typing import Any

from ar4sim.graph import qos as graph_qos
from ar4sim.rclpy.duration import Duration


class InvalidQoSProfileException(Exception):
    """A QoS profile was built with settings that contradict each other."""

    def __init__(self, *args: Any) -> None:
        Exception.__init__(self, "Invalid QoSProfile", *args)


class QoSPolicyEnum(IntEnum):
    """Base of the policy enums: short, lower-case names as the command line takes them."""

    @classmethod
    def short_keys(cls) -> list[str]:
        """Return the members' names in lower case."""
        return [k.lower() for k in cls.__members__ if not k.startswith("RMW")]

    @classmethod
    def get_from_short_key(cls, name: str) -> int:
        """Return the value of the member called `name` (any case)."""
        return cls[name.upper()].value

    @property
    def short_key(self) -> str:
        """Return this member's short name."""
        return self.name.lower()


class HistoryPolicy(QoSPolicyEnum):
    """How many samples a queue keeps (values as rmw's)."""

    SYSTEM_DEFAULT = 0
    KEEP_LAST = 1
    KEEP_ALL = 2
    UNKNOWN = 3


class ReliabilityPolicy(QoSPolicyEnum):
    """Whether samples may be lost (values as rmw's)."""

    SYSTEM_DEFAULT = 0
    RELIABLE = 1
    BEST_EFFORT = 2
    UNKNOWN = 3
    BEST_AVAILABLE = 4


class DurabilityPolicy(QoSPolicyEnum):
    """Whether late subscribers get earlier samples (values as rmw's)."""

    SYSTEM_DEFAULT = 0
    TRANSIENT_LOCAL = 1
    VOLATILE = 2
    UNKNOWN = 3
    BEST_AVAILABLE = 4


class LivelinessPolicy(QoSPolicyEnum):
    """How an entity asserts it is alive (values as rmw's)."""

    SYSTEM_DEFAULT = 0
    AUTOMATIC = 1
    MANUAL_BY_TOPIC = 3
    UNKNOWN = 4
    BEST_AVAILABLE = 5


# rclpy's older names.
QoSHistoryPolicy = HistoryPolicy
QoSReliabilityPolicy = ReliabilityPolicy
QoSDurabilityPolicy = DurabilityPolicy
QoSLivelinessPolicy = LivelinessPolicy

_SLOTS = (
    "history",
    "depth",
    "reliability",
    "durability",
    "lifespan",
    "deadline",
    "liveliness",
    "liveliness_lease_duration",
    "avoid_ros_namespace_conventions",
)
_DEFAULTS: dict[str, Any] = {
    "depth": graph_qos.qos_profile_default.depth,
    "reliability": ReliabilityPolicy.RELIABLE,
    "durability": DurabilityPolicy.VOLATILE,
    "lifespan": Duration(),
    "deadline": Duration(),
    "liveliness": LivelinessPolicy.SYSTEM_DEFAULT,
    "liveliness_lease_duration": Duration(),
    "avoid_ros_namespace_conventions": False,
}


class QoSProfile:
    """A QoS profile, built by keyword; `history` or `depth` is required, as in rclpy."""

    __slots__ = tuple(f"_{name}" for name in _SLOTS)

    def __init__(self, **kwargs: Any) -> None:
        unknown = sorted(set(kwargs) - set(_SLOTS))
        if unknown:
            raise TypeError(
                f"QoSProfile got unknown settings {unknown}; valid: {', '.join(_SLOTS)}"
            )
        if "history" not in kwargs:
            if "depth" not in kwargs:
                raise InvalidQoSProfileException("History and/or depth settings are required.")
            kwargs["history"] = HistoryPolicy.KEEP_LAST
        self.history = kwargs["history"]
        if self.history == HistoryPolicy.KEEP_LAST and "depth" not in kwargs:
            raise InvalidQoSProfileException("History set to KEEP_LAST without a depth setting.")
        for name in _SLOTS[1:]:
            setattr(self, name, kwargs.get(name, _DEFAULTS[name]))

    @staticmethod
    def _policy(enum: type[QoSPolicyEnum], value: Any, name: str) -> Any:
        if isinstance(value, bool) or not isinstance(value, int):
            raise TypeError(f"QoS {name} must be a {enum.__name__} or an int, got {value!r}")
        return enum(value)

    @staticmethod
    def _duration(value: Any, name: str) -> Duration:
        if not isinstance(value, Duration):
            raise TypeError(f"QoS {name} must be an rclpy.duration.Duration, got {value!r}")
        return value

    @property
    def history(self) -> HistoryPolicy:
        """Return the history policy."""
        return self._history

    @history.setter
    def history(self, value: Any) -> None:
        self._history = self._policy(HistoryPolicy, value, "history")

    @property
    def depth(self) -> int:
        """Return the queue depth (used with KEEP_LAST)."""
        return self._depth

    @depth.setter
    def depth(self, value: Any) -> None:
        if isinstance(value, bool) or not isinstance(value, int):
            raise TypeError(f"QoS depth must be an int, got {value!r}")
        if value < 0:
            raise ValueError(f"QoS depth must be >= 0, got {value}")
        if self._history == HistoryPolicy.KEEP_LAST and value == 0:
            warnings.warn(
                "A zero depth with KEEP_LAST doesn't make sense; no data could be stored. "
                "This will be interpreted as SYSTEM_DEFAULT",
                stacklevel=2,
            )
        self._depth = value

    @property
    def reliability(self) -> ReliabilityPolicy:
        """Return the reliability policy."""
        return self._reliability

    @reliability.setter
    def reliability(self, value: Any) -> None:
        self._reliability = self._policy(ReliabilityPolicy, value, "reliability")

    @property
    def durability(self) -> DurabilityPolicy:
        """Return the durability policy."""
        return self._durability

    @durability.setter
    def durability(self, value: Any) -> None:
        self._durability = self._policy(DurabilityPolicy, value, "durability")

    @property
    def lifespan(self) -> Duration:
        """Return the lifespan (kept, not acted on)."""
        return self._lifespan

    @lifespan.setter
    def lifespan(self, value: Any) -> None:
        self._lifespan = self._duration(value, "lifespan")

    @property
    def deadline(self) -> Duration:
        """Return the deadline (kept, not acted on)."""
        return self._deadline

    @deadline.setter
    def deadline(self, value: Any) -> None:
        self._deadline = self._duration(value, "deadline")

    @property
    def liveliness(self) -> LivelinessPolicy:
        """Return the liveliness policy."""
        return self._liveliness

    @liveliness.setter
    def liveliness(self, value: Any) -> None:
        self._liveliness = self._policy(LivelinessPolicy, value, "liveliness")

    @property
    def liveliness_lease_duration(self) -> Duration:
        """Return the liveliness lease duration (kept, not acted on)."""
        return self._liveliness_lease_duration

    @liveliness_lease_duration.setter
    def liveliness_lease_duration(self, value: Any) -> None:
        self._liveliness_lease_duration = self._duration(value, "liveliness_lease_duration")

    @property
    def avoid_ros_namespace_conventions(self) -> bool:
        """Return whether names skip the ROS conventions (kept, not acted on)."""
        return self._avoid_ros_namespace_conventions

    @avoid_ros_namespace_conventions.setter
    def avoid_ros_namespace_conventions(self, value: Any) -> None:
        self._avoid_ros_namespace_conventions = bool(value)

    def get_c_qos_profile(self) -> Any:
        """Raise NotImplementedError: there is no rmw profile under this layer."""
        raise NotImplementedError("QoSProfile.get_c_qos_profile: there is no rmw profile here")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, QoSProfile):
            return False
        return all(getattr(self, slot) == getattr(other, slot) for slot in self.__slots__)

    __hash__ = None  # type: ignore[assignment]  # mutable, as rclpy's

    def __str__(self) -> str:
        fields = ", ".join(f"{name}={getattr(self, name)}" for name in _SLOTS)
        return f"{type(self).__name__}({fields})"

    __repr__ = __str__

    # -- the one mapping onto the graph ----------------------------------------------------------

    def _to_graph(self) -> graph_qos.QoSProfile:
        """Return the graph's profile (UNKNOWN and BEST_AVAILABLE fall back to the default)."""

        def policy(enum: Any, value: int) -> Any:
            try:
                return enum(int(value))
            except ValueError:
                return enum.SYSTEM_DEFAULT

        return graph_qos.QoSProfile(
            depth=self._depth,
            history=policy(graph_qos.HistoryPolicy, self._history),
            reliability=policy(graph_qos.ReliabilityPolicy, self._reliability),
            durability=policy(graph_qos.DurabilityPolicy, self._durability),
            liveliness=policy(graph_qos.LivelinessPolicy, self._liveliness),
        )

    @classmethod
    def _from_graph(cls, profile: graph_qos.QoSProfile, **extra: Any) -> QoSProfile:
        """Return the rclpy profile of a graph profile (`extra` overrides settings)."""
        settings: dict[str, Any] = {
            "history": int(profile.history),
            "depth": profile.depth,
            "reliability": int(profile.reliability),
            "durability": int(profile.durability),
        }
        settings.update(extra)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return cls(**settings)


def as_graph_profile(qos_profile: QoSProfile | int, what: str = "qos_profile") -> Any:
    """Return the graph's profile for an rclpy profile or a KEEP_LAST depth (an int)."""
    if isinstance(qos_profile, QoSProfile):
        return qos_profile._to_graph()
    if isinstance(qos_profile, int) and not isinstance(qos_profile, bool):
        return QoSProfile(depth=qos_profile)._to_graph()
    raise TypeError(f"Expected QoSProfile or int for {what}, but received {type(qos_profile)!r}")


DeadlineBestAvailable = Duration(nanoseconds=-1)
LivelinessLeaseDurationeBestAvailable = Duration(nanoseconds=-1)

qos_profile_unknown = QoSProfile(
    history=HistoryPolicy.UNKNOWN, depth=0, reliability=ReliabilityPolicy.UNKNOWN,
    durability=DurabilityPolicy.UNKNOWN, liveliness=LivelinessPolicy.UNKNOWN,
)  # fmt: skip
qos_profile_default = QoSProfile._from_graph(graph_qos.qos_profile_default)
qos_profile_system_default = QoSProfile._from_graph(graph_qos.qos_profile_system_default)
qos_profile_sensor_data = QoSProfile._from_graph(graph_qos.qos_profile_sensor_data)
qos_profile_services_default = QoSProfile._from_graph(graph_qos.qos_profile_services_default)
qos_profile_parameters = QoSProfile._from_graph(graph_qos.qos_profile_parameter_events)
qos_profile_parameter_events = QoSProfile._from_graph(graph_qos.qos_profile_parameter_events)
qos_profile_action_status_default = QoSProfile._from_graph(
    graph_qos.qos_profile_action_status_default
)
qos_profile_best_available = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.BEST_AVAILABLE,
    durability=DurabilityPolicy.BEST_AVAILABLE, liveliness=LivelinessPolicy.BEST_AVAILABLE,
    deadline=DeadlineBestAvailable, liveliness_lease_duration=LivelinessLeaseDurationeBestAvailable,
)  # fmt: skip


class QoSPresetProfiles(Enum):
    """The named presets (`QoSPresetProfiles.get_from_short_key("sensor_data")`)."""

    UNKNOWN = qos_profile_unknown
    DEFAULT = qos_profile_default
    SYSTEM_DEFAULT = qos_profile_system_default
    SENSOR_DATA = qos_profile_sensor_data
    SERVICES_DEFAULT = qos_profile_services_default
    PARAMETERS = qos_profile_parameters
    PARAMETER_EVENTS = qos_profile_parameter_events
    ACTION_STATUS_DEFAULT = qos_profile_action_status_default
    BEST_AVAILABLE = qos_profile_best_available

    @classmethod
    def short_keys(cls) -> list[str]:
        """Return the preset names in lower case."""
        return [k.lower() for k in cls.__members__]

    @classmethod
    def get_from_short_key(cls, name: str) -> QoSProfile:
        """Return the preset called `name` (any case)."""
        profile: QoSProfile = cls[name.upper()].value
        return profile
