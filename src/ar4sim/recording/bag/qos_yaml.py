"""QoS profiles as rosbag2 stores them: the v9 YAML maps, the v4–v8 integer form, override files.

A bag keeps, per topic, the profiles its publishers offered (`offered_qos_profiles`). The
recorder turns the graph's endpoint profiles into those maps; the player turns them back into a
publisher profile with rosbag2's rule; `--qos-profile-overrides-path` files name profiles with
the same keys and lower-case policy names.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from ar4sim.graph.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)
from ar4sim.recording.bag.errors import BagFormatError

INFINITE = {"sec": 9223372036, "nsec": 854775807}
"""rmw's "no limit" duration, as Jazzy writes a deadline or lifespan that is not set."""

# The rmw enum values (rmw/types.h), which v4–v8 metadata stores as integers.
HISTORY = {0: "system_default", 1: "keep_last", 2: "keep_all", 3: "unknown"}
RELIABILITY = {
    0: "system_default", 1: "reliable", 2: "best_effort", 3: "unknown", 4: "best_available"
}
DURABILITY = {
    0: "system_default", 1: "transient_local", 2: "volatile", 3: "unknown", 4: "best_available"
}
LIVELINESS = {
    0: "system_default", 1: "automatic", 2: "manual_by_node", 3: "manual_by_topic",
    4: "unknown", 5: "best_available",
}
_POLICIES = {
    "history": HISTORY, "reliability": RELIABILITY, "durability": DURABILITY,
    "liveliness": LIVELINESS,
}
_DURATIONS = ("deadline", "lifespan", "liveliness_lease_duration")
KEYS = (
    "history", "depth", "reliability", "durability", "deadline", "lifespan", "liveliness",
    "liveliness_lease_duration", "avoid_ros_namespace_conventions",
)
"""Every key of one v9 profile, in the order Jazzy writes them."""

DEFAULT_DEPTH = 10
"""rosbag2's keep_last depth for what it publishes and subscribes (Rosbag2QoS)."""


def offer_of(profile: QoSProfile) -> dict[str, Any]:
    """Return the v9 map of a profile a publisher offers on the graph."""
    return {
        "history": HISTORY[int(profile.history)],
        "depth": int(profile.depth),
        "reliability": RELIABILITY[int(profile.reliability)],
        "durability": DURABILITY[int(profile.durability)],
        "deadline": dict(INFINITE),
        "lifespan": dict(INFINITE),
        "liveliness": LIVELINESS[int(profile.liveliness)],
        "liveliness_lease_duration": dict(INFINITE),
        "avoid_ros_namespace_conventions": False,
    }


def _policy(key: str, value: Any, where: str) -> str:
    names = _POLICIES[key]
    if isinstance(value, bool):
        value = None
    if isinstance(value, int) and value in names:
        return names[value]
    if isinstance(value, str) and value.strip().lower() in names.values():
        return value.strip().lower()
    valid = ", ".join(names.values())
    raise BagFormatError(f"{where}: {key} {value!r} is not one of: {valid} (or 0–{max(names)})")


def _duration(key: str, value: Any, where: str) -> dict[str, int]:
    if value is None:
        return dict(INFINITE)
    if isinstance(value, Mapping) and set(value) <= {"sec", "nsec"}:
        try:
            sec, nsec = int(value.get("sec", 0)), int(value.get("nsec", 0))
        except (TypeError, ValueError):
            pass
        else:
            # Foxy-era bags wrote "infinite" three ways; rosbag2 reads them all as infinite.
            if (sec, nsec) in ((2147483647, 4294967295), (9223372036854775807, 0),
                               (9223372036, 854775807)) or sec >= 2**31 and nsec > 10**9:
                return dict(INFINITE)
            return {"sec": sec, "nsec": nsec}
    raise BagFormatError(f"{where}: {key} must be a map {{sec: int, nsec: int}}, got {value!r}")


def normalize(entry: Any, where: str = "QoS profile", *, strict: bool = False) -> dict[str, Any]:
    """Return one profile as a complete v9 map; integers or names are both read.

    With `strict` (an overrides file), a key that is not one of KEYS is an error, as in ros2;
    metadata of other writers may carry more, which is ignored.
    """
    if not isinstance(entry, Mapping):
        raise BagFormatError(f"{where}: expected a map of QoS policies, got {entry!r}")
    unknown = sorted(str(k) for k in entry if k not in KEYS)
    if strict and unknown:
        raise BagFormatError(
            f"{where}: unknown QoS key(s) {', '.join(unknown)}; valid: {', '.join(KEYS)}"
        )
    depth = entry.get("depth", 0)
    if isinstance(depth, bool) or not isinstance(depth, int) or depth < 0:
        raise BagFormatError(f"{where}: depth must be an integer >= 0, got {depth!r}")
    avoid = entry.get("avoid_ros_namespace_conventions", False)
    if not isinstance(avoid, bool):
        raise BagFormatError(
            f"{where}: avoid_ros_namespace_conventions must be true or false, got {avoid!r}"
        )
    out: dict[str, Any] = {}
    for key in KEYS:
        if key in _POLICIES:
            out[key] = _policy(key, entry.get(key, "system_default"), where)
        elif key in _DURATIONS:
            out[key] = _duration(key, entry.get(key), where)
        elif key == "depth":
            out[key] = depth
        else:
            out[key] = avoid
    return out


def parse_profiles(value: Any, where: str = "offered_qos_profiles") -> list[dict[str, Any]]:
    """Return the profiles of a metadata or channel field: a v9 sequence, or a YAML string."""
    if value is None or value == "":
        return []
    if isinstance(value, str):
        try:
            value = yaml.safe_load(value)
        except yaml.YAMLError as exc:
            raise BagFormatError(f"{where}: not YAML: {exc}") from exc
        if value is None:
            return []
    if not isinstance(value, list):
        raise BagFormatError(f"{where}: expected a list of QoS profiles, got {value!r}")
    return [normalize(item, f"{where}[{i}]") for i, item in enumerate(value)]


def dump_profiles(profiles: Sequence[Mapping[str, Any]]) -> str:
    """Return the profiles as the YAML text of an MCAP channel's `offered_qos_profiles`."""
    if not profiles:
        return "[]"
    return yaml.safe_dump([dict(p) for p in profiles], sort_keys=False, default_flow_style=False)


def to_profile(entry: Mapping[str, Any], depth: int | None = None) -> QoSProfile:
    """Return the graph profile of a v9 map; `depth` replaces its history depth when given.

    Policies the graph cannot take (unknown, best_available) become what serves every peer: a
    reliable publisher reaches reliable and best-effort subscribers alike.
    """
    def pick(enum: Any, name: str, fallback: Any) -> Any:
        try:
            return enum[name.upper()]
        except KeyError:
            return fallback

    history = pick(HistoryPolicy, entry["history"], HistoryPolicy.KEEP_LAST)
    return QoSProfile(
        depth=entry["depth"] if depth is None else depth,
        reliability=pick(ReliabilityPolicy, entry["reliability"], ReliabilityPolicy.RELIABLE),
        durability=pick(DurabilityPolicy, entry["durability"], DurabilityPolicy.VOLATILE),
        history=history,
        liveliness=pick(LivelinessPolicy, entry["liveliness"], LivelinessPolicy.AUTOMATIC),
    )


def subscription_for(offers: Iterable[QoSProfile]) -> QoSProfile:
    """Return the profile a recorder subscribes with, given the publishers' offers.

    As rosbag2: reliable only if every publisher is, transient_local only if every one is, so
    that no publisher is left unmatched; keep_last, with room for every latched sample.
    """
    offers = [o.resolved() for o in offers]
    reliable = bool(offers) and all(o.reliability == ReliabilityPolicy.RELIABLE for o in offers)
    latched = bool(offers) and all(o.transient_local for o in offers)
    depth = max([DEFAULT_DEPTH, *(o.depth for o in offers)]) if latched else DEFAULT_DEPTH
    return QoSProfile(
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


def publisher_for(offers: Sequence[Mapping[str, Any]]) -> tuple[QoSProfile, str | None]:
    """Return the profile a player publishes a topic with, and a warning where it had to guess.

    rosbag2's rule: no recorded offer gives the default (keep_last 10, reliable, volatile); offers
    that agree give that profile with keep_last 10; offers that disagree give the default.
    """
    default = QoSProfile(depth=DEFAULT_DEPTH)
    if not offers:
        return default, None
    policies = {(o["reliability"], o["durability"], o["liveliness"]) for o in offers}
    if len(policies) > 1:
        return default, (
            "its recorded publishers offered different QoS profiles; publishing with the "
            "default (keep_last 10, reliable, volatile): use --qos-profile-overrides-path to "
            "choose"
        )
    profile = to_profile(offers[0], depth=DEFAULT_DEPTH)
    return QoSProfile(
        depth=DEFAULT_DEPTH,
        reliability=profile.reliability,
        durability=profile.durability,
        history=HistoryPolicy.KEEP_LAST,
        liveliness=profile.liveliness,
    ), None


def load_overrides(path: Path) -> dict[str, QoSProfile]:
    """Return the topic → profile map of a `--qos-profile-overrides-path` YAML file.

    Keys not given take the graph's defaults (keep_last 10, reliable, volatile). Deadline,
    lifespan and lease durations are read and checked; the graph does not act on them.
    """
    try:
        data = yaml.safe_load(Path(path).read_text())
    except OSError as exc:
        raise BagFormatError(f"cannot read QoS overrides {path}: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        raise BagFormatError(f"QoS overrides {path} is not YAML: {exc}") from exc
    if not isinstance(data, Mapping):
        raise BagFormatError(
            f"QoS overrides {path}: expected a map of topic name to profile, e.g. "
            "'/tf_static: {durability: transient_local, depth: 1}'"
        )
    out = {}
    for topic, entry in data.items():
        if not isinstance(entry, Mapping):
            raise BagFormatError(f"QoS overrides {path}: {topic}: expected a map of policies")
        filled = {"history": "keep_last", "depth": DEFAULT_DEPTH, "reliability": "reliable",
                  "durability": "volatile", "liveliness": "automatic", **entry}
        out[str(topic)] = to_profile(normalize(filled, f"QoS overrides {path}: {topic}",
                                               strict=True))
    return out
