"""The `parameter_bridge` executable: ros_gz_bridge's topic bridge, for what the world offers.

A spec is `TOPIC@ROS_TYPE<d>GZ_TYPE` where `<d>` is `@` (both ways), `[` (Gazebo to ROS) or
`]` (ROS to Gazebo); Gazebo types may be spelt `gz.msgs.X` or `ignition.msgs.X`. Specs come
as arguments, or as the XML `<arg name="arguments" value="SPEC SPEC …"/>`.

The world server publishes the ROS side of what it simulates itself, so bridging is a check:
`/clock@rosgraph_msgs/msg/Clock[gz.msgs.Clock` is served once a world server's /clock is on the
graph; every spec the world has no counterpart for is named, with why, and skipped.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext

NODE_NAME = "ros_gz_bridge"
NAMED_ARGS = ("arguments",)
DIRECTIONS = {"@": "both ways", "[": "Gazebo to ROS", "]": "ROS to Gazebo"}
# (ROS type, Gazebo type without its package prefix) pairs the world serves, by topic kind.
SERVED = {("rosgraph_msgs/msg/Clock", "Clock"): "/clock"}
_LOG = logging.getLogger("ar4sim.ros_gz_bridge")


class BridgeSpecError(Exception):
    """A spec that does not parse."""


@dataclass(frozen=True)
class BridgeSpec:
    """One bridged topic: its name, ROS and Gazebo types and direction (`@`, `[` or `]`)."""

    topic: str
    ros_type: str
    gz_type: str
    direction: str

    @property
    def gz_base_type(self) -> str:
        """Return the Gazebo type without its `gz.msgs.` / `ignition.msgs.` prefix."""
        for prefix in ("gz.msgs.", "ignition.msgs.", "ign.msgs."):
            if self.gz_type.startswith(prefix):
                return self.gz_type[len(prefix):]
        return self.gz_type


def parse_spec(text: str) -> BridgeSpec:
    """Return the spec `TOPIC@ROS_TYPE<d>GZ_TYPE`; raise BridgeSpecError saying what is wrong."""
    topic, at, rest = text.partition("@")
    if not at or not topic:
        raise BridgeSpecError(
            f"bridge spec '{text}' has no '@': write TOPIC@ROS_TYPE[GZ_TYPE "
            "(or @ both ways, ] ROS to Gazebo)"
        )
    for mark in ("[", "]", "@"):
        ros_type, found, gz_type = rest.partition(mark)
        if found:
            if not ros_type or not gz_type or ros_type.count("/") != 2:
                break
            return BridgeSpec(topic, ros_type, gz_type, mark)
    raise BridgeSpecError(
        f"bridge spec '{text}' is not TOPIC@pkg/msg/Type<d>gz.msgs.Type with <d> one of "
        + ", ".join(f"'{k}' ({v})" for k, v in DIRECTIONS.items())
    )


def specs_from(argv: list[str], named_args: Mapping[str, str] | None = None) -> list[str]:
    """Return the spec texts of the arguments (before `--ros-args`) and the XML named args."""
    own = argv[: argv.index("--ros-args")] if "--ros-args" in argv else list(argv)
    texts = [a for a in own if a]
    for key, value in (named_args or {}).items():
        if key not in NAMED_ARGS:
            raise BridgeSpecError(f"parameter_bridge: no argument '{key}'; valid: arguments")
        texts += value.split()
    return texts


def why_not_served(spec: BridgeSpec) -> str | None:
    """Return None when the world serves `spec`, else the reason it cannot be bridged."""
    topic = SERVED.get((spec.ros_type, spec.gz_base_type))
    if topic is None:
        known = ", ".join(f"{t}@{r}[gz.msgs.{g}" for (r, g), t in SERVED.items())
        return f"the simulated world has no {spec.gz_type} topic to bridge (served: {known})"
    if topic != spec.topic:
        return f"the world publishes {spec.ros_type} on '{topic}', not '{spec.topic}'"
    if spec.direction == "]":
        return f"'{spec.topic}' is made by the world; it cannot be sent to it"
    return None


def main(run: RunContext) -> int:
    """Check each spec, report the ones that cannot be served, then stay up until shutdown."""
    from ar4sim.graph import Node

    try:
        specs = [parse_spec(text) for text in specs_from(run.argv, run.named_args)]
    except BridgeSpecError as exc:
        _LOG.error(str(exc))
        return 2
    node = Node(run.graph, NODE_NAME, cli_args=run.argv)
    log = node.get_logger()
    served: list[BridgeSpec] = []
    for spec in specs:
        reason = why_not_served(spec)
        if reason is None:
            served.append(spec)
        else:
            log.warning(f"cannot bridge '{spec.topic}' ({spec.ros_type}): {reason}")
    waiting = {s.topic for s in served}
    try:
        while not run.shutdown.is_set():
            present = _published_topics(run.graph.graph)
            for topic in sorted(waiting & present):
                log.info(f"bridging '{topic}' (published by the world server)")
                waiting.discard(topic)
            run.shutdown.wait(0.2 if waiting else 1.0)
    finally:
        destroy = getattr(node, "destroy_node", None)
        if destroy is not None:
            destroy()
    return 0


def _published_topics(graph: Any) -> set[str]:
    try:
        return {name for name, _ in graph.topic_names_and_types()}
    except Exception:  # noqa: BLE001 - a graph query failing only delays the report
        time.sleep(0.1)
        return set()
