"""The `create` executable: spawn a model into the running world, as ros_gz_sim's create does.

Arguments (`ros2 run` style, or the XML `<arg name= value=>` children `name`, `topic`, `string`,
`file`, `x`, `y`, `z`, `R`, `P`, `Y`, `world`, `allow_renaming`): `-name NAME`, one source of
`-topic TOPIC` (wait for the first message of a transient-local std_msgs/String topic, e.g.
`robot_description`), `-string XML` or `-file PATH`, the pose `-x -y -z` (m) and `-R -P -Y`
(rad, fixed-axis roll, pitch, yaw), `-world NAME` (default: the one world there is) and
`-allow_renaming true|false`. It calls the world's `/world/<name>/create` service and exits
0 when the model is in the world, 1 otherwise.
"""

from __future__ import annotations

import argparse
import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext

NODE_NAME = "ros_gz_sim"
NAMED_ARGS = ("name", "topic", "string", "file", "x", "y", "z", "R", "P", "Y", "world",
              "allow_renaming")
_LOG = logging.getLogger("ar4sim.ros_gz_sim")
# How often waiting for the topic or the world says so (s).
_NAG_PERIOD_S = 10.0


class CreateError(Exception):
    """Arguments `create` cannot act on."""


@dataclass(frozen=True)
class CreateOptions:
    """What to spawn, from where, and where to put it."""

    name: str
    topic: str
    string: str
    file: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    world: str
    allow_renaming: bool


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise CreateError(f"create: {message}; usage: {self.format_usage().strip()}")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="create", add_help=False)
    for flag in ("name", "topic", "string", "file", "world"):
        parser.add_argument(f"-{flag}", default="")
    for flag in ("x", "y", "z", "R", "P", "Y"):
        parser.add_argument(f"-{flag}", type=float, default=0.0)
    parser.add_argument("-allow_renaming", default="false", choices=["true", "false", "True",
                                                                      "False", "1", "0"])
    return parser


def parse_arguments(argv: list[str], named_args: Mapping[str, str] | None = None) -> CreateOptions:
    """Return the options of `argv` (before `--ros-args`) and XML named args; raise CreateError."""
    own = argv[: argv.index("--ros-args")] if "--ros-args" in argv else list(argv)
    for key, value in (named_args or {}).items():
        if key not in NAMED_ARGS:
            raise CreateError(f"create: no argument '{key}'; valid: {', '.join(NAMED_ARGS)}")
        own += [f"-{key}", value]
    args = _parser().parse_args(own)
    sources = [s for s in ("topic", "string", "file") if getattr(args, s)]
    if len(sources) != 1:
        raise CreateError(
            "create: give exactly one model source: -topic, -string or -file "
            f"(got {', '.join('-' + s for s in sources) or 'none'})"
        )
    return CreateOptions(
        name=args.name, topic=args.topic, string=args.string, file=args.file,
        xyz=(args.x, args.y, args.z), rpy=(args.R, args.P, args.Y), world=args.world,
        allow_renaming=args.allow_renaming.lower() in ("true", "1"),
    )


def wait_for_topic_text(node: Any, topic: str, shutdown: Any) -> str | None:
    """Return the first std_msgs/String on transient-local `topic` (None on shutdown)."""
    from ar4sim.graph import SingleThreadedExecutor
    from ar4sim.graph.qos import qos_profile_latched

    received: list[str] = []
    node.create_subscription("std_msgs/msg/String", topic, lambda m: received.append(m.data),
                             qos_profile_latched)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    nag = time.monotonic() + _NAG_PERIOD_S
    while not received and not shutdown.is_set():
        executor.spin_once(timeout_s=0.1)
        if time.monotonic() > nag:
            node.get_logger().info(f"waiting for a message on topic '{topic}'")
            nag += _NAG_PERIOD_S
    executor.shutdown()
    return received[0] if received else None


def find_world(node: Any, graph: Any, shutdown: Any) -> str | None:
    """Return the name of the one world whose create service is on the graph."""
    nag = time.monotonic() + _NAG_PERIOD_S
    while not shutdown.is_set():
        names = [n for n, _ in graph.service_names_and_types()]
        worlds = sorted({n.split("/")[2] for n in names
                         if n.startswith("/world/") and n.endswith("/create")})
        if len(worlds) == 1:
            return worlds[0]
        if len(worlds) > 1:
            node.get_logger().error(f"several worlds run ({', '.join(worlds)}); pick one (-world)")
            return None
        if time.monotonic() > nag:
            node.get_logger().info("waiting for a world server (a /world/<name>/create service)")
            nag += _NAG_PERIOD_S
        time.sleep(0.1)
    return None


def main(run: RunContext) -> int:
    """Spawn the model and exit: 0 when it is in the world, 1 when not, 2 for bad arguments."""
    from ar4sim.graph import Node
    from ar4sim.msgs import default_store
    from ar4sim.sim.pose import Pose

    try:
        options = parse_arguments(run.argv, run.named_args)
    except CreateError as exc:
        _LOG.error(str(exc))
        return 2
    node = Node(run.graph, NODE_NAME, cli_args=run.argv)
    try:
        text = options.string
        if options.topic:
            got = wait_for_topic_text(node, options.topic, run.shutdown)
            if got is None:
                return 1
            text = got
        world = options.world or find_world(node, run.graph.graph, run.shutdown)
        if not world:
            return 1
        store = default_store()
        pose = Pose.from_xyz_rpy(*options.xyz, *options.rpy)
        w, x, y, z = pose.quaternion
        request = store.new(
            "ros_gz_interfaces/srv/SpawnEntity_Request",
            entity_factory=store.new(
                "ros_gz_interfaces/msg/EntityFactory",
                name=options.name, allow_renaming=options.allow_renaming, sdf=text,
                sdf_filename=options.file, clone_name="", relative_to="world",
                pose=store.new(
                    "geometry_msgs/msg/Pose",
                    position=store.new("geometry_msgs/msg/Point", x=pose.position[0],
                                       y=pose.position[1], z=pose.position[2]),
                    orientation=store.new("geometry_msgs/msg/Quaternion", x=x, y=y, z=z, w=w),
                ),
            ),
        )
        client = node.create_client("ros_gz_interfaces/srv/SpawnEntity",
                                    f"/world/{world}/create")
        while not client.wait_for_service(1.0):
            if run.shutdown.is_set():
                return 1
        response = client.call(request, timeout_s=30.0)
        if not response.success:
            node.get_logger().error(f"world '{world}' refused to create '{options.name}'")
            return 1
        node.get_logger().info(f"entity creation successful: '{options.name}' in '{world}'")
        return 0
    finally:
        destroy = getattr(node, "destroy_node", None)
        if destroy is not None:
            destroy()
