"""No silent waits: a verb that cannot find what it needs says so, and fails soon where ros2 does.

Each test runs the real `ar4sim` command against a graph of this module's own (a publisher of
`/left/joint_states` and the graph peer) and checks the exit code, how long it took and what it
printed. The bounds are generous: the machine may be two slow cores shared with other work.
"""

from __future__ import annotations

import select
import subprocess
import sys
import time
from typing import IO, Any

import pytest

Background = Cli = Any

START_WORLD = "ar4sim launch annin_ar4_multi_arm gazebo.launch.py"


@pytest.fixture(scope="module")
def joint_states(cli: Cli) -> Background:
    """A publisher of the topic the typos below miss: `/left/joint_states`."""
    proc = cli.start_cli(
        "topic", "pub", "/left/joint_states", "sensor_msgs/msg/JointState",
        "{name: [joint_1]}", "--rate", "5",
    )  # fmt: skip
    proc.wait_for("publishing #1")
    return proc


def _timed(cli: Cli, *args: str) -> tuple[subprocess.CompletedProcess[str], float]:
    started = time.monotonic()
    out = cli.run(*args)
    return out, time.monotonic() - started


def _line(stream: IO[str], timeout_s: float) -> str:
    """Return the next line of a child's pipe, or '' if none comes within `timeout_s`."""
    ready, _, _ = select.select([stream], [], [], timeout_s)
    return stream.readline() if ready else ""


@pytest.mark.parametrize(
    "argv",
    [["echo", "/left/joint_state", "--once"], ["hz", "/left/joint_state"]],
    ids=["echo", "hz"],
)
def test_a_typo_without_a_type_fails_within_5_s_naming_the_real_topic(
    cli: Cli, joint_states: Background, argv: list[str]
) -> None:
    out, elapsed_s = _timed(cli, "topic", *argv)
    assert out.returncode == 1, out.stderr
    assert elapsed_s < 8.0
    assert out.stdout == ""
    assert out.stderr.startswith(
        "error: cannot determine the type of topic '/left/joint_state': the graph has no such"
        " topic; closest known: /left/joint_states (`ar4sim topic list` lists them"
    ), out.stderr
    assert out.stderr.count("\n") == 1


def test_echo_of_a_topic_like_no_other_fails_with_the_hint_only(
    cli: Cli, joint_states: Background
) -> None:
    out, elapsed_s = _timed(cli, "topic", "echo", "/nonexistent", "--once")
    assert out.returncode == 1
    assert elapsed_s < 8.0
    assert out.stderr == (
        "error: cannot determine the type of topic '/nonexistent': the graph has no such topic"
        " (`ar4sim topic list` lists them; with the message type after the name, echo waits for"
        " a publisher)\n"
    )


def test_topic_info_and_type_name_the_close_topics(cli: Cli, joint_states: Background) -> None:
    for verb in ("info", "type"):
        out = cli.run("topic", verb, "/left/joint_state")
        assert out.returncode == 1
        assert out.stderr == (
            "error: unknown topic '/left/joint_state'; closest known: /left/joint_states"
            " (`ar4sim topic list` lists them)\n"
        )


def test_echo_with_a_type_waits_for_a_publisher_saying_so_once(
    cli: Cli, joint_states: Background
) -> None:
    echo = cli.start_cli("topic", "echo", "/left/joint_state", "sensor_msgs/msg/JointState",
                         "--once", "--field", "name")  # fmt: skip
    assert echo.proc.stderr is not None
    said = _line(echo.proc.stderr, 15.0)
    assert said == (
        "waiting for a publisher of /left/joint_state [sensor_msgs/msg/JointState]..."
        " (closest known: /left/joint_states)\n"
    )
    # Still waiting, as ros2 does: a publisher that comes now is heard.
    assert echo.proc.poll() is None
    pub = cli.run("topic", "pub", "/left/joint_state", "sensor_msgs/msg/JointState",
                  "{name: [late]}", "--once", "--timeout", "20")  # fmt: skip
    assert pub.returncode == 0, pub.stderr
    assert echo.wait_for("- late")
    assert echo.proc.wait(10) == 0
    assert echo.proc.stderr.read() == ""  # said once only


def test_echo_with_a_type_and_a_timeout_says_the_bound(cli: Cli) -> None:
    out, elapsed_s = _timed(
        cli, "topic", "echo", "/nobody", "std_msgs/msg/String", "--once", "--timeout", "3"
    )
    assert out.returncode == 1
    assert 3.0 <= elapsed_s < 8.0
    assert out.stderr == (
        "waiting for a publisher of /nobody [std_msgs/msg/String] (up to 3 s)...\n"
        "error: no message on /nobody arrived within 3.0 s\n"
    )


def test_service_call_and_send_goal_say_once_what_a_typo_meant(
    cli: Cli, peer: Background
) -> None:
    call, goal = cli.run_many(
        ["service", "call", "/add_two_int", "example_interfaces/srv/AddTwoInts", "{a: 1}",
         "--timeout", "3"],
        ["action", "send_goal", "/fibonaci", "example_interfaces/action/Fibonacci",
         "{order: 3}", "--timeout", "3"],
    )  # fmt: skip
    assert call.returncode == 1
    assert call.stdout == (
        "waiting for service to become available... (closest known: /add_two_ints)\n"
    )
    assert call.stderr == "error: no server for /add_two_int appeared within 3.0 s\n"
    assert goal.returncode == 1
    assert goal.stdout == (
        "Waiting for an action server to become available... (closest known: /fibonacci)\n"
    )
    assert goal.stderr == "error: no action server for /fibonaci appeared within 3.0 s\n"


def test_service_and_action_type_name_the_close_ones(cli: Cli, peer: Background) -> None:
    service, action = cli.run_many(
        ["service", "type", "/add_two_int"], ["action", "type", "/fibonaci"]
    )
    assert service.returncode == 1 and action.returncode == 1
    assert service.stderr == (
        "error: unknown service '/add_two_int'; closest known: /add_two_ints"
        " (`ar4sim service list` lists them)\n"
    )
    assert action.stderr == (
        "error: unknown action '/fibonaci'; closest known: /fibonacci"
        " (`ar4sim action list` lists them)\n"
    )


def test_param_on_a_missing_node_says_it_waits_then_names_the_close_one(
    cli: Cli, peer: Background
) -> None:
    out, elapsed_s = _timed(cli, "param", "get", "/demo/cli_peeer", "rate", "--timeout", "3")
    assert out.returncode == 1
    assert 3.0 <= elapsed_s < 8.0
    assert out.stdout == ""
    assert out.stderr == (
        "waiting for node /demo/cli_peeer to appear (up to 3 s)..."
        " (closest known: /demo/cli_peer)\n"
        "error: unable to find node '/demo/cli_peeer' within 3.0 s; closest known:"
        " /demo/cli_peer (`ar4sim node list` lists them)\n"
    )


# A process whose graph entry is what `control` looks for in a manager (it answers nothing).
_MANAGER = """
import sys
from ar4sim.graph import Context, Node
with Context() as ctx:
    node = Node(ctx, "controller_manager", namespace="/left")
    node.create_service("controller_manager_msgs/srv/ListControllers",
                        "/left/controller_manager/list_controllers", lambda req, res: res)
    print("ready", flush=True)
    sys.stdin.read()
"""


def test_control_on_a_missing_manager_says_it_waits_and_names_the_close_one(cli: Cli) -> None:
    cli.start([sys.executable, "-c", _MANAGER]).wait_for("ready")
    out, elapsed_s = _timed(
        cli, "control", "list_controllers", "-c", "/left/controller_manger", "--timeout", "3"
    )
    assert out.returncode == 1
    assert 3.0 <= elapsed_s < 8.0
    assert out.stderr == (
        "waiting for controller manager /left/controller_manger to appear (up to 3 s)..."
        " (closest known: /left/controller_manager)\n"
        "error: controller manager /left/controller_manger not found: no service"
        " /left/controller_manger/list_controllers within 3 s; closest known:"
        " /left/controller_manager (is it running? -c names it; `ar4sim node list` lists the"
        " nodes)\n"
    )


@pytest.mark.parametrize(
    "verb", [["snapshot"], ["record-video", "--duration", "1"]], ids=["snapshot", "record-video"]
)
def test_pictures_without_a_world_say_how_to_start_one(
    cli: Cli, tmp_path: Any, verb: list[str]
) -> None:
    out, elapsed_s = _timed(cli, *verb, "-o", str(tmp_path / "out"))
    assert out.returncode == 1
    assert elapsed_s < 8.0
    assert out.stderr.startswith("error: no world is running on ROS_DOMAIN_ID "), out.stderr
    assert f"start the system with `{START_WORLD}`" in out.stderr
    assert "--world" in out.stderr and "--timeout" in out.stderr
    assert out.stderr.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_snapshot_of_a_named_world_that_is_not_there(cli: Cli, tmp_path: Any) -> None:
    out = cli.run("snapshot", "--world", "elsewhere", "-o", str(tmp_path / "x.png"))
    assert out.returncode == 1
    assert out.stderr.startswith("error: world 'elsewhere' is not running on ROS_DOMAIN_ID ")
    assert f"`{START_WORLD}`" in out.stderr
