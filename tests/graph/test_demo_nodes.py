"""`ar4sim demo` and the demo_nodes talker and listener."""

import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.nodes.catalog import default_registry
from ar4sim.nodes.registry import RunContext

from .conftest import REPO


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_demo_verb_prints_ready_talks_and_exits_0_on_signal(signum: int) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "demo", "--period", "0.05"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        cwd=REPO,
        env=dict(os.environ),
    )
    lines: list[str] = []
    try:
        assert proc.stdout is not None
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            lines.append(line)
            if "I heard: [Hello World: 2]" in line:
                break
        text = "".join(lines)
        assert "ready" in text and "I heard: [Hello World: 2]" in text, text
        proc.send_signal(signum)
        assert proc.wait(10) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if proc.stdout is not None:
            proc.stdout.close()


def test_talker_and_listener_executables_in_a_shared_context(ctx: Context) -> None:
    registry = default_registry()
    stop = threading.Event()
    heard: list[str] = []
    probe = Node(ctx, "probe")
    probe.create_subscription(
        "std_msgs/msg/String", "/demo/chatter", lambda m: heard.append(m.data), 10
    )
    threads = []
    for name in ("talker", "listener"):
        run = RunContext(
            argv=["--ros-args", "-r", "__ns:=/demo", "-p", "period_s:=0.02"],
            graph=ctx,
            shutdown=stop,
        )
        main = registry.get("demo_nodes", name).load()
        thread = threading.Thread(target=lambda main=main, run=run: main(run), daemon=True)
        thread.start()
        threads.append(thread)
    executor = SingleThreadedExecutor()
    executor.add_node(probe)
    deadline = time.monotonic() + 5
    while len(heard) < 3 and time.monotonic() < deadline:
        executor.spin_once(0.05)
    assert heard[:3] == ["Hello World: 1", "Hello World: 2", "Hello World: 3"]
    assert {"/demo/talker", "/demo/listener"} <= set(ctx.graph.node_names())
    stop.set()
    for thread in threads:
        thread.join(5.0)
        assert not thread.is_alive()
    assert ctx.graph.wait_for(lambda g: "/demo/talker" not in g.node_names(), 3.0)
