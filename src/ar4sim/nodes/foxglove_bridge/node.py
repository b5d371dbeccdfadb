"""foxglove_bridge's `foxglove_bridge`: the live graph served to the Foxglove app over WebSocket.

The foxglove-sdk package runs the server (protocol `foxglove.sdk.v1`). Every topic with a
publisher whose name passes `topic_whitelist` is advertised as one channel per message type:
encoding `cdr`, schema `ros2msg` (the type's complete definition, as rosbag2 stores it). The bridge
subscribes to a topic, raw, only while a client subscribes to its channel and hands the CDR bytes
on untouched; topics that appear later are advertised within `DISCOVER_PERIOD_S`, and those whose
last publisher left are taken back. A client may publish CDR on topics that pass
`client_topic_whitelist` (clientPublish), watch the graph's publishers, subscribers and services
(connectionGraph), fetch `package://` assets that pass `asset_uri_allowlist` (assets) and, with
use_sim_time, follow `/clock` (time).
"""

from __future__ import annotations

import logging
import queue
import re
import threading
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from foxglove.websocket import ServerListener

from ar4sim.nodes.foxglove_bridge.parameters import (
    BridgeParameterError,
    BridgeParameters,
    read_parameters,
)

if TYPE_CHECKING:
    from ar4sim.graph import Context, Node, Publisher, Subscription
    from ar4sim.nodes.registry import RunContext

NODE_NAME = "foxglove_bridge"
DISCOVER_PERIOD_S = 0.5
"""How often the graph is read for topics that came or went."""
TIME_PERIOD_S = 0.05
"""How often clients are told the node's time while the time capability is on."""
CLIENT_PUBLISH_QOS_DEPTH = 10
SCHEMA_ENCODING = "ros2msg"
MESSAGE_ENCODING = "cdr"


class BridgeError(Exception):
    """The bridge cannot start: bad parameters, a port taken, unreadable TLS files."""


def matches_any(patterns: tuple[str, ...], name: str) -> bool:
    """Tell whether one of the regexes matches the whole of `name` (upstream's whitelist rule)."""
    return any(re.fullmatch(pattern, name) for pattern in patterns)


def is_hidden(name: str) -> bool:
    """Tell whether a token of `name` starts with '_' (hidden, as ROS 2 defines it)."""
    return any(token.startswith("_") for token in name.split("/"))


def schema_text(store: Any, type_name: str) -> str:
    """Return the `ros2msg` schema of a type: its definition, then each nested one once.

    rosbags writes it as rosbag2 does (`MSG: std_msgs/Header` delimiters, comments left out),
    the form Foxglove reads from ROS 2 bags and bridges.
    """
    text: str = store.rosbags_typestore.generate_msgdef(type_name, ros_version=2)[0]
    return text


@dataclass
class _Channel:
    """One advertised (topic, type): its SDK channel and, while watched, its subscription."""

    topic: str
    type_name: str
    channel: Any
    clients: set[int] = field(default_factory=set)
    subscription: Subscription | None = None
    delivered: int = 0


class FoxgloveBridge(ServerListener):
    """The server, its channels and the graph side of them (and the server's listener)."""

    def __init__(self, context: Context, cli_args: list[str] | None = None) -> None:
        from ar4sim.graph import Node

        self.graph = context
        self.store = context.store
        self.node: Node = Node(context, NODE_NAME, cli_args=cli_args)
        self.log = self.node.get_logger()
        try:
            self.params: BridgeParameters = read_parameters(self.node)
        except Exception:
            self.node.destroy_node()
            raise
        self._lock = threading.Lock()  # guards the tables the SDK's and tests' threads read
        self.requests: queue.SimpleQueue[tuple[str, int, int]] = queue.SimpleQueue()
        self._channels: dict[tuple[str, str], _Channel] = {}
        self._by_id: dict[int, _Channel] = {}
        self._client_publishers: dict[tuple[int, int], Publisher] = {}
        self._refused: set[tuple[str, str]] = set()
        self._graph_watched = threading.Event()  # a client watches the connection graph
        self._graph_sent: Any = None
        self._use_sim_time = bool(self.node.get_parameter("use_sim_time").value)
        try:
            self._start_server()
        except Exception:
            self.node.destroy_node()
            raise
        for capability in self.params.left_out():
            self.log.info(f"capability '{capability}' is not offered by ar4sim's bridge")

    # -- server ----------------------------------------------------------------------------------
    def _start_server(self) -> None:
        import foxglove
        from foxglove.websocket import Capability

        params = self.params
        capabilities = []
        if params.has("clientPublish"):
            capabilities.append(Capability.ClientPublish)
        if params.has("connectionGraph"):
            capabilities.append(Capability.ConnectionGraph)
        if params.has("time") and self._use_sim_time:
            capabilities.append(Capability.Time)
        tls_cert = tls_key = None
        if params.tls:
            try:
                with open(params.certfile, "rb") as cert, open(params.keyfile, "rb") as key:
                    tls_cert, tls_key = cert.read(), key.read()
            except OSError as exc:
                raise BridgeError(f"tls: cannot read certfile or keyfile: {exc}") from exc
        self.fox = foxglove.Context()
        try:
            self.server = foxglove.start_server(
                name=self.node.get_fully_qualified_name(),
                host=params.address,
                port=params.port,
                capabilities=capabilities,
                server_listener=self,
                supported_encodings=[MESSAGE_ENCODING],
                asset_handler=self._asset if params.has("assets") else None,
                context=self.fox,
                message_backlog_size=params.message_backlog_size,
                tls_cert=tls_cert,
                tls_key=tls_key,
            )
        except Exception as exc:  # the SDK raises RuntimeError for a taken port or bad address
            raise BridgeError(
                f"cannot serve on {params.address}:{params.port}: {exc}") from exc

    @property
    def port(self) -> int:
        """Return the port the server listens on (the one chosen, for port 0)."""
        return int(self.server.port)

    @property
    def url(self) -> str:
        """Return the address clients connect to."""
        scheme = "wss" if self.params.tls else "ws"
        host = "127.0.0.1" if self.params.address in ("0.0.0.0", "::") else self.params.address
        return f"{scheme}://{host}:{self.port}"

    # -- graph side (the bridge's own thread) ----------------------------------------------------
    def wanted_topics(self) -> dict[tuple[str, str], None]:
        """Return the (topic, type) pairs to advertise now: published, allowed, of known types."""
        params = self.params
        wanted: dict[tuple[str, str], None] = {}
        for topic, types in self.graph.graph.topics(include_actions=True).items():
            if not matches_any(params.topic_whitelist, topic):
                continue
            if is_hidden(topic) and not params.include_hidden:
                continue
            for type_name in types:
                if not self.graph.graph.publishers(topic, type_name):
                    continue
                if type_name not in self.store:
                    if (topic, type_name) not in self._refused:
                        self._refused.add((topic, type_name))
                        self.log.warning(f"{topic}: type {type_name} is unknown here; not offered")
                    continue
                wanted[(topic, type_name)] = None
        return wanted

    def discover(self) -> None:
        """Advertise topics that appeared, take back those that went."""
        import foxglove

        wanted = self.wanted_topics()
        for key in [k for k in self._channels if k not in wanted]:
            with self._lock:
                entry = self._channels.pop(key)
                self._by_id.pop(entry.channel.id(), None)
            self._drop_subscription(entry)
            entry.channel.close()
        for topic, type_name in wanted:
            if (topic, type_name) in self._channels:
                continue
            schema = foxglove.Schema(name=type_name, encoding=SCHEMA_ENCODING,
                                     data=schema_text(self.store, type_name).encode())
            channel = foxglove.Channel(topic, schema=schema, message_encoding=MESSAGE_ENCODING,
                                       context=self.fox)
            entry = _Channel(topic, type_name, channel)
            with self._lock:
                self._channels[(topic, type_name)] = entry
                self._by_id[channel.id()] = entry

    def send_connection_graph(self) -> bool:
        """Send the graph's publishers, subscribers and services, if watched and changed."""
        import foxglove

        if not self._graph_watched.is_set():
            self._graph_sent = None
            return False
        view = self.graph.graph
        published: dict[str, list[str]] = {}
        subscribed: dict[str, list[str]] = {}
        for topic in view.topics(include_actions=True):
            published[topic] = sorted({e.node for e in view.publishers(topic)})
            subscribed[topic] = sorted({e.node for e in view.subscriptions(topic)})
        served = {name: sorted({e.node for e in view.service_servers(name)})
                  for name in view.services(include_actions=True)}
        picture = (published, subscribed, served)
        if picture == self._graph_sent:
            return False
        update = foxglove.ConnectionGraph()
        for topic, nodes in published.items():
            if nodes:
                update.set_published_topic(topic, nodes)
        for topic, nodes in subscribed.items():
            if nodes:
                update.set_subscribed_topic(topic, nodes)
        for name, nodes in served.items():
            if nodes:
                update.set_advertised_service(name, nodes)
        self.server.publish_connection_graph(update)  # the SDK sends each client the difference
        self._graph_sent = picture
        return True

    def channels(self) -> list[tuple[str, str]]:
        """Return the (topic, type) pairs advertised now."""
        with self._lock:
            return sorted(self._channels)

    def subscribed(self) -> list[str]:
        """Return the topics the bridge subscribes to now (those a client watches)."""
        with self._lock:
            return sorted(c.topic for c in self._channels.values() if c.subscription is not None)

    def _qos(self, topic: str, type_name: str) -> Any:
        """Return the subscription's QoS as upstream picks it from the publishers' offers."""
        from ar4sim.graph import DurabilityPolicy, QoSProfile, ReliabilityPolicy

        offers = [e.qos for e in self.graph.graph.publishers(topic, type_name) if e.qos]
        depth = sum(q.depth for q in offers)
        depth = min(max(depth, self.params.min_qos_depth), self.params.max_qos_depth)
        reliable = bool(offers) and all(
            q.reliability == ReliabilityPolicy.RELIABLE for q in offers)
        latched = bool(offers) and all(
            q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offers)
        return QoSProfile(
            depth=max(depth, 1),
            reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
            durability=(DurabilityPolicy.TRANSIENT_LOCAL if latched
                        else DurabilityPolicy.VOLATILE),
        )

    def _forward(self, entry: _Channel, data: Any) -> None:
        # The delivering thread (direct): one hand-over to the SDK, which queues per client.
        entry.delivered += 1
        payload = data if isinstance(data, bytes) else bytes(data)
        entry.channel.log(payload, log_time=self.node.get_clock().now().nanoseconds)

    def _drop_subscription(self, entry: _Channel) -> None:
        subscription, entry.subscription = entry.subscription, None
        if subscription is not None:
            self.node.destroy_subscription(subscription)

    def tell_time(self) -> None:
        """Send clients the node's time (sim time), where the time capability is on."""
        if self.params.has("time") and self._use_sim_time:
            self.server.broadcast_time(self.node.get_clock().now().nanoseconds)

    # -- server listener (the SDK's threads) -----------------------------------------------------
    # The SDK may hold its own locks while it calls these, and the graph's delivering threads
    # call into the SDK (channel.log): a subscription is therefore made and dropped by the
    # bridge's thread, never here. A publisher has no such callbacks, so a client's channel is
    # taken at once, and its first message, which the SDK hands over after it, finds it.
    def on_subscribe(self, client: Any, channel: Any) -> None:
        """Queue: a client subscribes to a channel."""
        self.requests.put(("subscribe", client.id, channel.id))

    def on_unsubscribe(self, client: Any, channel: Any) -> None:
        """Queue: a client unsubscribed from a channel, or left."""
        self.requests.put(("unsubscribe", client.id, channel.id))

    def on_connection_graph_subscribe(self) -> None:
        """Note that a client watches the graph (sent by the bridge's thread, never here)."""
        self._graph_watched.set()

    def on_connection_graph_unsubscribe(self) -> None:
        """Note that no client watches the graph any more."""
        self._graph_watched.clear()

    def on_client_advertise(self, client: Any, channel: Any) -> None:
        """Publish a client's channel on the graph, if its topic, type and encoding are allowed."""
        try:
            self._client_advertise(client.id, channel)
        except Exception as exc:  # noqa: BLE001 - the SDK's thread must not see it
            self.log.error(f"client {client.id}: cannot publish on {channel.topic}: {exc}")

    def on_client_unadvertise(self, client: Any, client_channel_id: int) -> None:
        """Take back the publisher of a client's channel."""
        with self._lock:
            publisher = self._client_publishers.pop((client.id, client_channel_id), None)
        if publisher is not None:
            self.node.destroy_publisher(publisher)

    def on_message_data(self, client: Any, client_channel_id: int, data: bytes) -> None:
        """Publish a client's CDR message as it came (a publisher of this node is thread-safe)."""
        with self._lock:
            publisher = self._client_publishers.get((client.id, client_channel_id))
        if publisher is None:
            return  # a channel refused at its advertise (said so then)
        try:
            publisher.publish_serialized(data)
        except Exception as exc:  # noqa: BLE001 - a bad message must not end the server
            self.log.warning(f"client {client.id}: message not published: {exc}")

    # -- requests (the bridge's thread) ----------------------------------------------------------
    def serve_requests(self, timeout_s: float) -> None:
        """Act on the clients' requests that come within `timeout_s`, then on any queued."""
        try:
            request = self.requests.get(timeout=timeout_s)
        except queue.Empty:
            return
        while True:
            try:
                self._act(*request)
            except Exception as exc:  # noqa: BLE001 - one bad request must not stop the bridge
                self.log.error(f"request {request[0]} of client {request[1]} failed: {exc}")
            try:
                request = self.requests.get_nowait()
            except queue.Empty:
                return

    def _act(self, what: str, client_id: int, channel_id: int) -> None:
        if what == "subscribe":
            self._subscribe(client_id, channel_id)
        else:
            self._unsubscribe(client_id, channel_id)

    def _subscribe(self, client_id: int, channel_id: int) -> None:
        entry = self._by_id.get(channel_id)
        if entry is None:
            return
        entry.clients.add(client_id)
        if entry.subscription is None:
            entry.subscription = self.node.create_subscription(
                entry.type_name, entry.topic, lambda data: self._forward(entry, data),
                self._qos(entry.topic, entry.type_name), raw=True, direct=True)

    def _unsubscribe(self, client_id: int, channel_id: int) -> None:
        entry = self._by_id.get(channel_id)
        if entry is None:
            return
        entry.clients.discard(client_id)
        if not entry.clients:
            self._drop_subscription(entry)

    def _client_advertise(self, client_id: int, channel: Any) -> None:
        if channel.encoding != MESSAGE_ENCODING:
            self.log.warning(f"client {client_id}: {channel.topic} sends '{channel.encoding}'; "
                             f"only '{MESSAGE_ENCODING}' is taken")
            return
        if not matches_any(self.params.client_topic_whitelist, channel.topic):
            self.log.warning(f"client {client_id}: {channel.topic} is not in "
                             "client_topic_whitelist; not published")
            return
        if channel.schema_name not in self.store:
            self.log.warning(f"client {client_id}: {channel.topic}: type {channel.schema_name} "
                             "is unknown here; not published")
            return
        publisher = self.node.create_publisher(channel.schema_name, channel.topic,
                                               CLIENT_PUBLISH_QOS_DEPTH)
        with self._lock:
            self._client_publishers[(client_id, channel.id)] = publisher

    def _asset(self, uri: str) -> bytes | None:
        """Return the file a `package://` URI names, if the allowlist lets it out."""
        from ar4sim.packages.index import get_package_share_directory

        if not matches_any(self.params.asset_uri_allowlist, uri) or not uri.startswith(
                "package://"):
            return None
        package, _, relative = uri[len("package://"):].partition("/")
        try:
            share = get_package_share_directory(package).resolve()
            path = (share / relative).resolve()
        except Exception:  # noqa: BLE001 - an unknown package is a missing asset
            return None
        if not path.is_relative_to(share) or not path.is_file():
            return None
        return path.read_bytes()

    # -- life ------------------------------------------------------------------------------------
    def close(self) -> None:
        """Stop serving and leave the graph."""
        self.server.stop()
        with self._lock:
            entries = list(self._channels.values())
            self._channels.clear()
            self._by_id.clear()
        for entry in entries:
            entry.channel.close()
            self._drop_subscription(entry)
        self.node.destroy_node()


def main(run: RunContext) -> int:
    """Serve the graph until shutdown; return 1 when the bridge cannot start."""
    from ar4sim.graph import GraphError

    try:
        bridge = FoxgloveBridge(run.graph, cli_args=run.argv)
    except (BridgeError, BridgeParameterError, GraphError) as exc:
        logging.getLogger(f"ar4sim.{NODE_NAME}").error(str(exc))
        return 1
    serve(bridge, run)
    return 0


def serve(bridge: FoxgloveBridge, run: RunContext) -> None:
    """Run `bridge` until `run.shutdown` is set, then close it."""
    import time

    from ar4sim.graph import SingleThreadedExecutor

    bridge.log.info(f"serving the graph to Foxglove on {bridge.url}")
    # The executor serves the node's parameter services and /clock (use_sim_time) on a thread
    # of its own; this one reads the graph and acts on the clients' requests.
    executor = SingleThreadedExecutor()
    executor.add_node(bridge.node)
    spinner = threading.Thread(target=executor.spin, name="foxglove_bridge executor",
                               daemon=True)
    spinner.start()
    next_discover = 0.0
    try:
        while not run.shutdown.is_set():
            now = time.monotonic()
            if now >= next_discover:
                next_discover = now + DISCOVER_PERIOD_S
                bridge.discover()
                bridge.send_connection_graph()
                run.ready.set()
            bridge.serve_requests(timeout_s=TIME_PERIOD_S)
            bridge.tell_time()
    finally:
        executor.shutdown()
        spinner.join(timeout=5.0)
        bridge.close()
