"""`ar4sim router`: processes meet through it; with TLS and an access-control file, a remote
client reads everything and commands only what the file allows."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from ar4sim.graph import Context, MultiThreadedExecutor, Node
from ar4sim.graph.errors import GraphError
from ar4sim.graph.security import AccessPolicy, make_test_certificates, ros_pattern_to_keys
from ar4sim.graph.transport import TransportError
from system.rig import wait_until

from .test_topology import free_endpoint


class RouterProcess:
    """`ar4sim router` with the given arguments, until stopped."""

    def __init__(self, *args: str) -> None:
        self.proc = subprocess.Popen(
            # faulthandler: a router that does not stop dumps its threads on SIGABRT (below).
            [sys.executable, "-X", "faulthandler", "-m", "ar4sim", "router", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True, env=dict(os.environ))
        assert self.proc.stdout is not None
        self.line = self.proc.stdout.readline()
        assert "listening on" in self.line, self.line + self.proc.stdout.read()

    def stop(self) -> str:
        import signal

        self.proc.terminate()
        try:
            out, _ = self.proc.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.send_signal(signal.SIGABRT)
            out, _ = self.proc.communicate(timeout=10)
            raise AssertionError(f"the router did not stop on SIGTERM:\n{out}") from None
        return out


def spin(node: Node) -> MultiThreadedExecutor:
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(node)
    threading.Thread(target=executor.spin, daemon=True).start()
    return executor


def test_processes_on_one_host_meet_through_the_router() -> None:
    endpoint = free_endpoint()
    router = RouterProcess("--listen", endpoint)
    try:
        with Context(router_endpoint=endpoint) as a, Context(router_endpoint=endpoint) as b:
            assert not a.holds_router and not b.holds_router  # the router holds it
            heard: list[str] = []
            listener = Node(b, "listener")
            listener.create_subscription("std_msgs/msg/String", "/chatter",
                                         lambda m: heard.append(m.data), 10)
            executor = spin(listener)
            talker = Node(a, "talker")
            pub = talker.create_publisher("std_msgs/msg/String", "/chatter", 10)
            assert b.graph.wait_for_node("/talker", 10.0)
            deadline = time.monotonic() + 10.0
            while not heard and time.monotonic() < deadline:
                pub.publish(a.store.new("std_msgs/msg/String", data="through the router"))
                time.sleep(0.05)
            executor.shutdown()
            assert heard and heard[0] == "through the router"
    finally:
        out = router.stop()
    assert "ar4sim router stopped" in out


def test_router_arguments_are_checked(tmp_path: Path) -> None:
    def router(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([sys.executable, "-m", "ar4sim", "router", *args],
                              capture_output=True, text=True, timeout=30)

    bad = router("--listen", "127.0.0.1:7447")
    assert bad.returncode != 0 and "is not of the form 'tcp/<host>:<port>'" in bad.stderr
    no_cert = router("--listen", f"tls/127.0.0.1:{free_endpoint().rsplit(':', 1)[1]}")
    assert no_cert.returncode != 0 and "give --tls-certificate" in no_cert.stderr
    acl = tmp_path / "acl.yaml"
    acl.write_text("command: [right/**]\n")
    relative = router("--access-control", str(acl))
    assert relative.returncode != 0
    assert "'right/**' is not an absolute ROS name pattern" in relative.stderr
    acl.write_text("command: [/right/**\n")
    broken = router("--access-control", str(acl))
    assert broken.returncode != 0 and f"{acl}:" in broken.stderr and "not YAML" in broken.stderr
    users = tmp_path / "users"
    users.write_text("operator:secret\n# a comment\n")
    commented = router("--users", str(users))
    assert commented.returncode != 0 and f"users file {users}:2: expected 'user:password'" \
        in commented.stderr
    assert "Traceback" not in (broken.stderr + relative.stderr + bad.stderr + no_cert.stderr
                               + commented.stderr)


def test_ros_patterns_become_key_expressions_of_every_domain() -> None:
    assert ros_pattern_to_keys("/right/**") == ["*/right/**"]
    assert ros_pattern_to_keys("/left/gripper_controller/gripper_cmd") == [
        "*/left/gripper_controller/gripper_cmd", "*/left/gripper_controller/gripper_cmd/**"]
    with pytest.raises(TransportError, match="empty or invalid part"):
        ros_pattern_to_keys("/left//x")
    acl = AccessPolicy(("/right/**",)).zenoh_access_control()
    assert acl["default_permission"] == "deny"
    command = next(r for r in acl["rules"] if r["id"] == "command")
    assert command["key_exprs"] == ["*/right/**"] and "query" in command["messages"]


@pytest.fixture
def secured(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[tuple[str, str]]:
    """A router with a loopback TCP endpoint for this host and a TLS one for 'remote' hosts,
    users, and an access-control file letting remote hosts command /right/** only."""
    certs = make_test_certificates(tmp_path / "certs")
    (tmp_path / "users").write_text("operator:correct horse\n")
    (tmp_path / "acl.yaml").write_text("command:\n  - /right/**\n")
    local, remote = free_endpoint(), "tls/" + free_endpoint().removeprefix("tcp/")
    router = RouterProcess(
        "--listen", local, "--listen", remote,
        "--tls-certificate", str(certs["certificate"]),
        "--tls-private-key", str(certs["private_key"]),
        "--users", str(tmp_path / "users"), "--access-control", str(tmp_path / "acl.yaml"))
    assert "TLS; users; remote hosts command /right/**" in router.line
    monkeypatch.setenv("AR4SIM_TLS_ROOT_CA", str(certs["ca"]))
    monkeypatch.setenv("AR4SIM_USER", "operator")
    monkeypatch.setenv("AR4SIM_PASSWORD", "correct horse")
    try:
        yield local, remote
    finally:
        router.stop()


def test_a_remote_client_reads_everything_and_commands_only_what_the_file_allows(
        secured: tuple[str, str], monkeypatch: pytest.MonkeyPatch) -> None:
    local_endpoint, remote_endpoint = secured
    with Context(router_endpoint=local_endpoint) as host:
        arms = Node(host, "arms")
        commands: dict[str, list[str]] = {"left": [], "right": []}
        for arm in commands:
            arms.create_subscription("std_msgs/msg/String", f"/{arm}/command",
                                     lambda m, arm=arm: commands[arm].append(m.data), 10)
            arms.create_service("std_srvs/srv/Trigger", f"/{arm}/stop",
                                lambda req, res, arm=arm: setattr(res, "message", arm) or res)
        state = arms.create_publisher("std_msgs/msg/String", "/left/joint_states", 10)
        executor = spin(arms)
        with Context(router_endpoint=remote_endpoint) as remote:
            assert not remote.holds_router
            node = Node(remote, "remote_operator")
            seen: list[str] = []
            node.create_subscription("std_msgs/msg/String", "/left/joint_states",
                                     lambda m: seen.append(m.data), 10)
            remote_executor = spin(node)
            assert remote.graph.wait_for_node("/arms", 10.0)
            wait_until(lambda: host.graph.subscriptions("/left/joint_states"), 10.0,
                       "the remote subscription in the host's graph")

            def echoed() -> bool:  # the remote reads /left
                state.publish(host.store.new("std_msgs/msg/String", data="left state"))
                return bool(seen)

            wait_until(echoed, 10.0, "/left/joint_states at the remote client")
            for arm in ("left", "right"):
                client = node.create_client("std_srvs/srv/Trigger", f"/{arm}/stop")
                assert client.wait_for_service(10.0)
                if arm == "right":
                    assert client.call(client.new_request(), timeout_s=5.0).message == "right"
                else:
                    with pytest.raises(GraphError, match="refused it"):
                        client.call(client.new_request(), timeout_s=5.0)
                pub = node.create_publisher("std_msgs/msg/String", f"/{arm}/command", 10)
                for _ in range(20):
                    pub.publish(remote.store.new("std_msgs/msg/String", data=f"go {arm}"))
                    time.sleep(0.02)
            wait_until(lambda: commands["right"], 5.0, "the command to /right")
            time.sleep(0.3)
            assert commands["left"] == [], "a remote command to /left got through"
            remote_executor.shutdown()
        executor.shutdown()


def test_a_wrong_password_or_authority_is_refused_with_the_reason(
        secured: tuple[str, str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    _, remote_endpoint = secured
    monkeypatch.setenv("AR4SIM_PASSWORD", "wrong")
    with pytest.raises(TransportError, match="cannot reach the router at tls/"):
        Context(router_endpoint=remote_endpoint)
    monkeypatch.setenv("AR4SIM_PASSWORD", "correct horse")
    other = make_test_certificates(tmp_path / "other")
    monkeypatch.setenv("AR4SIM_TLS_ROOT_CA", str(other["ca"]))
    with pytest.raises(TransportError, match="cannot reach the router at tls/"):
        Context(router_endpoint=remote_endpoint)
