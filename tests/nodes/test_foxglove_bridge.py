"""foxglove_bridge seen by a real WebSocket client speaking `foxglove.sdk.v1`.

One bridge runs in this process for the module (on the test session's graph); one test starts
the package's launch file as a user does and reads a topic of this process through it.
"""

from __future__ import annotations

import json
import os
import socket
import struct
import threading
import time
from collections.abc import Iterator
from typing import Any

import pytest
from websockets.sync.client import ClientConnection, connect

from ar4sim.graph import Context, Node
from ar4sim.graph.parameters import ParameterError
from ar4sim.nodes.foxglove_bridge import node as bridge_node
from ar4sim.nodes.foxglove_bridge.parameters import BridgeParameterError
from ar4sim.nodes.registry import RunContext
from system.rig import wait_until

SUBPROTOCOL = "foxglove.sdk.v1"
STRING = "std_msgs/msg/String"
MESSAGE_DATA = 0x01  # server binary opcode (and client's, for a message it publishes)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


class Client:
    """A Foxglove client: JSON control messages and binary frames, read as they come."""

    def __init__(self, port: int, connect_timeout_s: float = 2.0) -> None:
        self.ws: ClientConnection = connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL],
                                            open_timeout=connect_timeout_s)
        self.channels: dict[int, dict[str, Any]] = {}
        self.info: dict[str, Any] = self.next_json("serverInfo")

    def next_json(self, op: str, timeout_s: float = 3.0) -> dict[str, Any]:
        deadline = time.monotonic() + timeout_s
        while True:
            frame = self.ws.recv(timeout=max(0.01, deadline - time.monotonic()))
            if isinstance(frame, str):
                message: dict[str, Any] = json.loads(frame)
                self._note(message)
                if message["op"] == op:
                    return message

    def _note(self, message: dict[str, Any]) -> None:
        if message["op"] == "advertise":
            self.channels.update({c["id"]: c for c in message["channels"]})
        elif message["op"] == "unadvertise":
            for cid in message["channelIds"]:
                self.channels.pop(cid, None)

    def channel_of(self, topic: str, timeout_s: float = 3.0) -> dict[str, Any]:
        deadline = time.monotonic() + timeout_s
        while True:
            found = [c for c in self.channels.values() if c["topic"] == topic]
            if found:
                return found[0]
            self.next_json("advertise", max(0.01, deadline - time.monotonic()))

    def next_binary(self, timeout_s: float = 3.0) -> bytes:
        deadline = time.monotonic() + timeout_s
        while True:
            frame = self.ws.recv(timeout=max(0.01, deadline - time.monotonic()))
            if isinstance(frame, bytes):
                return frame
            self._note(json.loads(frame))

    def send(self, message: dict[str, Any]) -> None:
        self.ws.send(json.dumps(message))

    def close(self) -> None:
        self.ws.close()


@pytest.fixture(scope="module")
def graph() -> Iterator[Context]:
    ctx = Context()
    yield ctx
    ctx.close()


@pytest.fixture(scope="module")
def bridge(graph: Context) -> Iterator[tuple[bridge_node.FoxgloveBridge, int]]:
    port = _free_port()
    argv = ["--ros-args", "-p", f"port:={port}",
            "-p", "topic_whitelist:=['/fx/.*', '/parameter_events']"]
    served = bridge_node.FoxgloveBridge(graph, argv)
    run = RunContext(argv=argv, graph=graph)
    thread = threading.Thread(target=bridge_node.serve, args=(served, run), daemon=True)
    thread.start()
    assert run.ready.wait(10.0), "the bridge never read the graph"
    yield served, port
    run.shutdown.set()
    thread.join(10.0)
    assert not thread.is_alive()


@pytest.fixture(scope="module")
def talker(graph: Context) -> Iterator[Node]:
    node = Node(graph, "fx_talker")
    yield node
    node.destroy_node()


def test_topic_advertised_subscribed_and_forwarded_as_cdr(
    graph: Context, bridge: tuple[bridge_node.FoxgloveBridge, int], talker: Node
) -> None:
    served, port = bridge
    publisher = talker.create_publisher(STRING, "/fx/chatter", 10)
    hidden = talker.create_publisher(STRING, "/fx/_hidden", 10)
    outside = talker.create_publisher(STRING, "/elsewhere", 10)
    client = Client(port)
    try:
        assert client.info["supportedEncodings"] == ["cdr"]
        assert set(client.info["capabilities"]) == {"clientPublish", "connectionGraph", "assets"}
        channel = client.channel_of("/fx/chatter")
        assert (channel["encoding"], channel["schemaEncoding"]) == ("cdr", "ros2msg")
        assert channel["schemaName"] == STRING
        assert channel["schema"] == bridge_node.schema_text(graph.store, STRING)
        time.sleep(bridge_node.DISCOVER_PERIOD_S * 2)  # a whole discovery round more
        while True:  # drain what came meanwhile
            try:
                client.next_json("advertise", 0.05)
            except TimeoutError:
                break
        topics = {c["topic"] for c in client.channels.values()}
        assert "/fx/_hidden" not in topics and "/elsewhere" not in topics
        assert "/parameter_events" in topics  # several patterns, each a whole-name match

        client.send({"op": "subscribe",
                     "subscriptions": [{"id": 42, "channelId": channel["id"]}]})
        wait_until(lambda: "/fx/chatter" in served.subscribed(), 3.0,
              "the bridge to subscribe on the client's request")
        publisher.publish(graph.store.new(STRING, data="hello foxglove"))
        frame = client.next_binary()
        opcode, subscription_id, log_time_ns = struct.unpack_from("<BIQ", frame)
        assert (opcode, subscription_id) == (MESSAGE_DATA, 42)
        assert abs(log_time_ns - time.time_ns()) < 5e9
        payload = frame[13:]
        assert payload[:4] == b"\x00\x01\x00\x00"  # little-endian CDR encapsulation header
        assert graph.store.deserialize(payload, STRING).data == "hello foxglove"

        client.send({"op": "unsubscribe", "subscriptionIds": [42]})
        wait_until(lambda: "/fx/chatter" not in served.subscribed(), 3.0,
              "the bridge to unsubscribe once no client watches")
    finally:
        client.close()
        for p in (publisher, hidden, outside):
            talker.destroy_publisher(p)


def test_topics_come_and_go_while_connected(
    graph: Context, bridge: tuple[bridge_node.FoxgloveBridge, int], talker: Node
) -> None:
    _, port = bridge
    client = Client(port)
    try:
        client.next_json("advertise")
        assert all(c["topic"] != "/fx/late" for c in client.channels.values())
        late = talker.create_publisher("sensor_msgs/msg/JointState", "/fx/late", 10)
        channel = client.channel_of("/fx/late", timeout_s=3.0)
        assert channel["schemaName"] == "sensor_msgs/msg/JointState"
        assert "MSG: std_msgs/Header" in channel["schema"]
        talker.destroy_publisher(late)
        gone = client.next_json("unadvertise")
        assert channel["id"] in gone["channelIds"]
    finally:
        client.close()


def test_client_publishes_cdr_onto_the_graph(
    graph: Context, bridge: tuple[bridge_node.FoxgloveBridge, int]
) -> None:
    _, port = bridge
    heard: list[str] = []
    listener = Node(graph, "fx_listener")
    listener.create_subscription(STRING, "/fx/from_client", lambda m: heard.append(m.data), 10,
                                 direct=True)
    client = Client(port)
    try:
        client.send({"op": "advertise", "channels": [
            {"id": 7, "topic": "/fx/from_client", "encoding": "cdr", "schemaName": STRING}]})
        wait_until(lambda: any(e.node == "/foxglove_bridge"
                          for e in graph.graph.publishers("/fx/from_client")), 3.0,
              "the bridge's publisher for the client's channel")
        data = graph.store.serialize(graph.store.new(STRING, data="sent from foxglove"), STRING)
        client.ws.send(struct.pack("<BI", MESSAGE_DATA, 7) + data)
        wait_until(lambda: heard, 3.0, "the client's message on the graph")
        assert heard == ["sent from foxglove"]
        client.send({"op": "unadvertise", "channelIds": [7]})
        wait_until(lambda: not graph.graph.publishers("/fx/from_client"), 3.0,
              "the publisher to go with the client's channel")
    finally:
        client.close()
        listener.destroy_node()


def test_connection_graph_names_the_nodes(
    bridge: tuple[bridge_node.FoxgloveBridge, int], talker: Node
) -> None:
    _, port = bridge
    publisher = talker.create_publisher(STRING, "/fx/graphed", 10)
    client = Client(port)
    try:
        client.send({"op": "subscribeConnectionGraph"})
        published: dict[str, list[str]] = {}
        services: dict[str, list[str]] = {}

        def heard_all() -> bool:
            try:
                update = client.next_json("connectionGraphUpdate", timeout_s=0.5)
            except TimeoutError:
                return False
            published.update({t["name"]: t["publisherIds"]
                              for t in update.get("publishedTopics", [])})
            services.update({s["name"]: s["providerIds"]
                             for s in update.get("advertisedServices", [])})
            return "/fx/graphed" in published

        wait_until(heard_all, 5.0, "the connection graph to name /fx/graphed")
        assert published["/fx/graphed"] == ["/fx_talker"]
        assert services["/fx_talker/get_parameters"] == ["/fx_talker"]
    finally:
        client.close()
        talker.destroy_publisher(publisher)


def test_assets_only_inside_package_shares(
    bridge: tuple[bridge_node.FoxgloveBridge, int]
) -> None:
    bridge_object, _ = bridge
    xacro = bridge_object._asset("package://annin_ar4_description/urdf/ar.urdf.xacro")
    assert xacro is not None and b"<robot" in xacro
    assert bridge_object._asset("package://foxglove_bridge/package.xml") is None  # not listed
    assert bridge_object._asset("package://foxglove_bridge/../annin_ar4_description/urdf/"
                                "ar.urdf.xacro") is None
    assert bridge_object._asset("package://no_such_package/a.stl") is None
    assert bridge_object._asset("file:///etc/passwd") is None


@pytest.mark.parametrize(("arguments", "complaint"), [
    (["port:=70000"], "port must be within 0..65535 (0: any free port), got 70000"),
    (["topic_whitelist:=['(']"], "topic_whitelist: '(' is not a regular expression"),
    (["capabilities:=[clientPublish,teleport]"], "unknown capability 'teleport'; valid: "
                                                 "clientPublish, connectionGraph, assets, time"),
    (["min_qos_depth:=5", "max_qos_depth:=2"],
     "need 0 <= min_qos_depth <= max_qos_depth, got 5 and 2"),
    (["port:=near"], "parameter 'port' is declared INTEGER but the override"),
])
def test_bad_parameters_are_refused_with_what_is_valid(
    graph: Context, arguments: list[str], complaint: str
) -> None:
    argv = ["--ros-args", "-r", "__node:=fx_checked"]
    for argument in arguments:
        argv += ["-p", argument]
    with pytest.raises((BridgeParameterError, ParameterError)) as caught:
        bridge_node.FoxgloveBridge(graph, argv)
    assert complaint in str(caught.value)
    wait_until(lambda: "/fx_checked" not in graph.graph.node_names(), 3.0,
          "the refused bridge's node to leave the graph")


def test_main_reports_a_taken_port(graph: Context, caplog: pytest.LogCaptureFixture,
                                   bridge: tuple[bridge_node.FoxgloveBridge, int]) -> None:
    _, taken = bridge
    run = RunContext(argv=["--ros-args", "-r", "__node:=fx_second", "-p", f"port:={taken}"],
                     graph=graph)
    assert bridge_node.main(run) == 1
    assert f"cannot serve on 127.0.0.1:{taken}" in caplog.text


def test_launch_file_serves_another_process_topic(graph: Context, talker: Node) -> None:
    from system.rig import System

    port = _free_port()
    publisher = talker.create_publisher(STRING, "/fx/across", 10)
    system = System(["foxglove_bridge", "foxglove_bridge_launch.xml", f"port:={port}",
                     "topic_whitelist:=['/fx/across']"], dict(os.environ))
    system.start()
    try:
        client = wait_until(lambda: _try_client(port), 20.0, "the launched bridge's port")
        try:
            channel = client.channel_of("/fx/across", timeout_s=5.0)
            assert set(client.channels) == {channel["id"]}  # the whitelist, as one argument
            client.send({"op": "subscribe",
                         "subscriptions": [{"id": 1, "channelId": channel["id"]}]})
            wait_until(lambda: any(e.node == "/foxglove_bridge"
                              for e in graph.graph.subscriptions("/fx/across")), 5.0,
                  "the launched bridge's subscription")
            # The subscription's token can reach this process before its route does: publish
            # until the first message comes through.
            frame = wait_until(lambda: _publish_and_read(publisher, client, "across processes"),
                          10.0, "a message through the launched bridge")
            assert graph.store.deserialize(frame[13:], STRING).data == "across processes"
        finally:
            client.close()
    finally:
        system.close()
        talker.destroy_publisher(publisher)


def _publish_and_read(publisher: Any, client: Client, text: str) -> bytes | None:
    publisher.publish(publisher.node.context.store.new(STRING, data=text))
    try:
        return client.next_binary(timeout_s=0.2)
    except TimeoutError:
        return None


def _try_client(port: int) -> Client | None:
    try:
        return Client(port, connect_timeout_s=1.0)
    except OSError:
        return None
