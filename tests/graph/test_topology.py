"""How processes meet: the first opens the router endpoint, the others join, and the graph
outlives the process that opened it."""

import socket
import time

import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.graph.transport import TransportError, TransportSettings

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
        newcomer = peer(PUBLISHER.format(name="newcomer", topic="from_newcomer"), env)
        assert newcomer.wait_line("holds") == "holds True"  # the free port is taken afresh
        assert wait_for("newcomer"), "the survivors did not rejoin the new router"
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
