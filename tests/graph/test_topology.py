"""How processes meet: the first opens the router endpoint, the others join, and the graph
outlives the process that opened it."""

import socket
import time

import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.graph.transport import TransportError, TransportSettings, router_port_free

PUBLISHER = """
    import sys, threading
    from ar4sim.graph import Context, Node
    with Context() as ctx:
        print("holds", ctx.holds_router, flush=True)
        node = Node(ctx, sys.argv[1] if len(sys.argv) > 1 else "{name}")
        pub = node.create_publisher("std_msgs/msg/String", "/{topic}", 10)
        stop = threading.Event()
        threading.Thread(target=lambda: (sys.stdin.read(), stop.set()), daemon=True).start()
        while not stop.wait(0.02):
            pub.publish(ctx.store.new("std_msgs/msg/String", data="{name}"))
"""


def free_endpoint() -> str:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


def test_graph_survives_the_process_that_opened_the_router(peer) -> None:
    env = {"AR4SIM_ROUTER": free_endpoint()}
    hub = peer(PUBLISHER.format(name="hub", topic="from_hub"), env)
    assert hub.wait_line("holds") == "holds True"
    with Context(router_endpoint=env["AR4SIM_ROUTER"]) as ctx:
        assert not ctx.holds_router
        spoke = peer(PUBLISHER.format(name="spoke", topic="from_spoke"), env)
        assert spoke.wait_line("holds") == "holds False"
        node = Node(ctx, "observer")
        heard: dict[str, int] = {}

        def count(msg) -> None:
            heard[msg.data] = heard.get(msg.data, 0) + 1

        for topic in ("/from_hub", "/from_spoke", "/from_newcomer"):
            node.create_subscription("std_msgs/msg/String", topic, count, 10)
        executor = SingleThreadedExecutor()
        executor.add_node(node)

        def wait_for(name: str, timeout_s: float = 8.0) -> bool:
            heard.pop(name, None)
            deadline = time.monotonic() + timeout_s
            while heard.get(name, 0) < 3 and time.monotonic() < deadline:
                executor.spin_once(0.05)
            return heard.get(name, 0) >= 3

        assert wait_for("hub") and wait_for("spoke")
        hub.finish()  # the router endpoint's process exits
        assert wait_for("spoke"), "direct links did not outlive the router's process"
        # One of the long-lived survivors (this one or the spoke) takes the endpoint over.
        settings = TransportSettings.from_env(env["AR4SIM_ROUTER"])
        taken = time.monotonic()
        while router_port_free(settings) and time.monotonic() - taken < 5.0:
            time.sleep(0.05)
        assert not router_port_free(settings), "nobody took the router endpoint over"
        newcomer = peer(PUBLISHER.format(name="newcomer", topic="from_newcomer"), env)
        assert newcomer.wait_line("holds") == "holds False"  # it joins whoever took it
        assert wait_for("newcomer"), "the survivors and the newcomer did not meet"
        assert ctx.graph.wait_for_node("/newcomer", 3.0)
        spoke.finish()
        newcomer.finish()


def test_router_endpoint_is_checked_and_loopback_by_default(monkeypatch) -> None:
    monkeypatch.delenv("AR4SIM_LISTEN_ALL", raising=False)
    settings = TransportSettings.from_env("tcp/127.0.0.1:7447")
    assert settings.router_listen_endpoint() == "tcp/127.0.0.1:7447"
    assert settings.direct_listen_endpoint() == "tcp/127.0.0.1:0"
    monkeypatch.setenv("AR4SIM_LISTEN_ALL", "1")
    wide = TransportSettings.from_env("tcp/127.0.0.1:7447")
    assert wide.router_listen_endpoint() == "tcp/0.0.0.0:7447"
    monkeypatch.setenv("AR4SIM_ROUTER", "localhost:7447")
    with pytest.raises(TransportError, match="not of the form 'tcp/<host>:<port>'.*AR4SIM_ROUTER"):
        TransportSettings.from_env()


def test_domain_id_from_environment_and_bad_values(monkeypatch) -> None:
    from ar4sim.graph import GraphError

    monkeypatch.setenv("ROS_DOMAIN_ID", "not-a-number")
    with pytest.raises(GraphError, match="ROS_DOMAIN_ID='not-a-number' is not a domain id"):
        Context()
    with pytest.raises(GraphError, match="domain_id must be an integer >= 0"):
        Context(domain_id=-3)


def test_router_port_taken_by_something_else_warns_and_runs_alone(caplog) -> None:
    import logging

    with socket.socket() as squatter:
        squatter.bind(("127.0.0.1", 0))  # holds the port, answers nothing
        endpoint = f"tcp/127.0.0.1:{squatter.getsockname()[1]}"
        with caplog.at_level(logging.WARNING), Context(router_endpoint=endpoint) as ctx:
            assert not ctx.holds_router
            node = Node(ctx, "alone")
            got: list[str] = []
            node.create_subscription(
                "std_msgs/msg/String", "/solo", lambda m: got.append(m.data), 1
            )
            node.create_publisher("std_msgs/msg/String", "/solo", 1).publish(
                ctx.store.new("std_msgs/msg/String", data="still works")
            )
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            executor.spin_once(1.0)
            assert got == ["still works"]
    assert "does not answer as Zenoh" in caplog.text


def test_a_process_joins_a_domain_with_more_tokens_than_zenohs_default_channel() -> None:
    # Four arms make about 320 liveliness tokens; Zenoh's default reply channel holds 256 and a
    # joining Context used to hang reading them. 1000 tokens here, then a new process joins.
    import subprocess
    import sys

    from ar4sim.graph import Context

    context = Context()
    try:
        key = f"@ros2_lv/{context.domain_id}"
        tokens = [context.session.liveliness().declare_token(f"{key}/t{i}/x/y/z")
                  for i in range(1000)]
        joined = subprocess.run(
            [sys.executable, "-c",
             "from ar4sim.graph import Context\nc = Context()\nprint('joined')\nc.close()"],
            capture_output=True, text=True, timeout=30,
        )
        assert joined.returncode == 0 and "joined" in joined.stdout, joined.stderr
        for token in tokens:
            token.undeclare()
    finally:
        context.close()


def test_a_command_that_held_the_endpoint_leaves_it_to_a_long_lived_process() -> None:
    # A short-lived command (`topic echo --once`) may open the endpoint while a launch starts;
    # when it exits, the launch takes the endpoint over within a second, and a ROS 2 node that
    # joins afterwards (an rmw_zenoh session connecting to the endpoint, as its default
    # configuration does) still finds the graph.
    import json

    import zenoh

    endpoint = free_endpoint()
    command = Context(router_endpoint=endpoint, visitor=True)
    assert command.holds_router
    launch = Context(router_endpoint=endpoint)
    try:
        assert not launch.holds_router
        Node(launch, "world_stand_in")
        command.close()
        left = time.monotonic()
        while not launch.holds_router and time.monotonic() - left < 3.0:
            time.sleep(0.02)
        took_s = time.monotonic() - left
        assert launch.holds_router, "the long-lived process did not take the endpoint over"
        assert took_s < 1.5, took_s
        config = zenoh.Config()
        for key, value in {"mode": "peer", "connect/endpoints": [endpoint],
                           "listen/endpoints": ["tcp/127.0.0.1:0"],
                           "scouting/multicast/enabled": False}.items():
            config.insert_json5(key, json.dumps(value))
        with zenoh.open(config) as ros_node:
            keys: list[str] = []
            deadline = time.monotonic() + 10.0
            while not any("world_stand_in" in k for k in keys) and time.monotonic() < deadline:
                replies = ros_node.liveliness().get(f"@ros2_lv/{launch.domain_id}/**",
                                                    timeout=1.0)
                keys = [str(r.ok.key_expr) for r in replies if r.ok is not None]
            assert any("/NN/%/%/world_stand_in" in k for k in keys), keys
    finally:
        launch.close()
        command.close()


def test_zenoh_config_override_and_session_file_are_read_as_rmw_zenoh_reads_them(
        monkeypatch, tmp_path) -> None:
    from ar4sim.graph.transport import parse_override

    assert parse_override('mode="client";connect/endpoints=["tcp/10.0.0.2:7447","tcp/b:1"]') \
        == [("mode", '"client"'), ("connect/endpoints", '["tcp/10.0.0.2:7447","tcp/b:1"]')]
    monkeypatch.setenv("ZENOH_CONFIG_OVERRIDE", "mode")
    with pytest.raises(TransportError, match="entry 'mode' is not 'key/path=value'"):
        TransportSettings.from_env("tcp/127.0.0.1:7447")
    # An override reaches the session: a bad value is refused by Zenoh, named.
    monkeypatch.setenv("ZENOH_CONFIG_OVERRIDE", 'scouting/multicast/enabled="maybe"')
    with pytest.raises(TransportError, match="cannot set scouting/multicast/enabled"):
        Context(router_endpoint=free_endpoint())
    monkeypatch.delenv("ZENOH_CONFIG_OVERRIDE")
    monkeypatch.setenv("ZENOH_SESSION_CONFIG_URI", str(tmp_path / "missing.json5"))
    with pytest.raises(TransportError, match="ZENOH_SESSION_CONFIG_URI=.*no such file"):
        Context(router_endpoint=free_endpoint())
    # A whole session file: this one listens on its own endpoint, which the session then holds.
    endpoint = free_endpoint()
    file = tmp_path / "session.json5"
    file.write_text('{ mode: "peer", listen: { endpoints: ["' + endpoint + '"] }, '
                    'scouting: { multicast: { enabled: false } } }')
    monkeypatch.setenv("ZENOH_SESSION_CONFIG_URI", str(file))
    with Context(router_endpoint=free_endpoint()):
        assert not router_port_free(TransportSettings(endpoint))  # the session listens
