"""`ar4sim service|action|node|param` against a graph peer running in another process."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml

from ar4sim.cli.main import main
from ar4sim.graph.param_files import parse_params_yaml

Background = Cli = Any


def test_service_call_across_processes(cli: Cli, peer: Background) -> None:
    out = cli.run(
        "service",
        "call",
        "/add_two_ints",
        "example_interfaces/srv/AddTwoInts",
        "{a: 2, b: 3}",
        "--timeout",
        "10",
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines() == [
        "requester: making request: example_interfaces.srv.AddTwoInts_Request(a=2, b=3)",
        "",
        "response:",
        "example_interfaces.srv.AddTwoInts_Response(sum=5)",
        "",
    ]


def test_service_list_find_and_type(cli: Cli, peer: Background) -> None:
    listed, found, typed = cli.run_many(
        ["service", "list", "-t"],
        ["service", "find", "example_interfaces/srv/AddTwoInts"],
        ["service", "type", "/add_two_ints"],
    )
    assert "/add_two_ints [example_interfaces/srv/AddTwoInts]" in listed.stdout.splitlines()
    # The peer's parameter services, as every node has them.
    assert (
        "/demo/cli_peer/get_parameters [rcl_interfaces/srv/GetParameters]"
        in listed.stdout.splitlines()
    )
    assert found.stdout == "/add_two_ints\n"
    assert typed.stdout == "example_interfaces/srv/AddTwoInts\n"


def test_service_call_without_a_server_times_out(cli: Cli) -> None:
    out = cli.run("service", "call", "/nobody", "std_srvs/srv/Trigger", "--timeout", "0.5")
    assert out.returncode == 1
    assert "waiting for service to become available..." in out.stdout
    assert out.stderr == "error: no server for /nobody appeared within 0.5 s\n"


def test_service_call_reads_the_request_from_stdin(cli: Cli, peer: Background) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "ar4sim", "service", "call", "/add_two_ints",
         "example_interfaces/srv/AddTwoInts", "--stdin", "--timeout", "10"],
        input="a: 40\nb: 2\n", env=cli.env, capture_output=True, text=True, timeout=30,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "example_interfaces.srv.AddTwoInts_Response(sum=42)" in out.stdout


def test_service_call_at_a_rate_until_ctrl_c(cli: Cli, peer: Background) -> None:
    caller = cli.start_cli(
        "service", "call", "/add_two_ints", "example_interfaces/srv/AddTwoInts", "{a: 1, b: 1}",
        "-r", "20",
    )  # fmt: skip
    for _ in range(3):
        caller.wait_for("example_interfaces.srv.AddTwoInts_Response(sum=2)")
    assert caller.stop(signal.SIGINT) == 130


def test_a_server_of_another_type_is_named(cli: Cli, peer: Background) -> None:
    call, goal = cli.run_many(
        ["service", "call", "/add_two_ints", "std_srvs/srv/Trigger", "--timeout", "5"],
        [
            "action",
            "send_goal",
            "/fibonacci",
            "control_msgs/action/GripperCommand",
            "--timeout",
            "5",
        ],
    )
    assert call.returncode == 2
    assert call.stderr == (
        "error: service /add_two_ints is served as example_interfaces/srv/AddTwoInts, not"
        " std_srvs/srv/Trigger (`ar4sim service type /add_two_ints` prints it)\n"
    )
    assert goal.returncode == 2
    assert "action /fibonacci is served as example_interfaces/action/Fibonacci" in goal.stderr


def test_bad_requests_and_goals_are_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    # Refused before any graph is joined, so these run in the test's own process.
    cases = [
        (
            ["service", "call", "/add_two_ints", "example_interfaces/srv/AddTwoInts", "{a: x}"],
            "field 'a' of example_interfaces/srv/AddTwoInts_Request: expected int64",
        ),
        (["service", "call", "/add_two_ints", "std_msgs/msg/String"], "is not a service type"),
        (
            ["action", "send_goal", "/fibonacci", "example_interfaces/action/Fibonacci", "{x: 1}"],
            "no such field; valid fields: order",
        ),
        (["action", "send_goal", "/f", "std_srvs/srv/Trigger"], "is not an action type"),
    ]
    for argv, problem in cases:
        assert main([*argv, "--timeout", "0.1"]) == 2, argv
        err = capsys.readouterr().err
        assert problem in err and err.count("\n") == 1, err


def test_send_goal_with_feedback(cli: Cli, peer: Background) -> None:
    out = cli.run(
        "action",
        "send_goal",
        "/fibonacci",
        "example_interfaces/action/Fibonacci",
        "{order: 5}",
        "--feedback",
        "--timeout",
        "15",
    )
    assert out.returncode == 0, out.stderr
    text = out.stdout
    assert text.startswith(
        "Waiting for an action server to become available...\nSending goal:\n     order: 5\n\n"
    )
    assert re.search(r"^Goal accepted with ID: [0-9a-f]{32}$", text, re.M)
    assert "Feedback:\n    sequence:\n- 0\n- 1\n- 1\n" in text
    assert "Result:\n    sequence:\n- 0\n- 1\n- 1\n- 2\n- 3\n" in text
    assert text.rstrip().endswith("Goal finished with status: SUCCEEDED")


def test_send_goal_rejected_and_aborted(cli: Cli, peer: Background) -> None:
    rejected = cli.run(
        "action",
        "send_goal",
        "/fibonacci",
        "example_interfaces/action/Fibonacci",
        "{order: -1}",
        "--timeout",
        "15",
    )
    assert rejected.returncode == 0, rejected.stderr
    assert rejected.stdout.rstrip().endswith("Goal was rejected.")
    aborted = cli.run(
        "action",
        "send_goal",
        "/fibonacci",
        "example_interfaces/action/Fibonacci",
        "{order: 11}",
        "--timeout",
        "15",
    )
    assert aborted.returncode == 0, aborted.stderr
    assert aborted.stdout.rstrip().endswith("Goal finished with status: ABORTED")


def test_ctrl_c_cancels_a_running_goal(cli: Cli, peer: Background) -> None:
    send = cli.start_cli(
        "action", "send_goal", "/fibonacci", "example_interfaces/action/Fibonacci", "{order: 100}"
    )
    send.wait_for("Goal accepted with ID:")
    assert send.stop(signal.SIGINT) == 130
    lines = send.all_lines()
    assert lines[-2:] == ["Canceling goal...", "Goal canceled."]


def test_send_goal_without_a_server_times_out(cli: Cli) -> None:
    out = cli.run(
        "action",
        "send_goal",
        "/nowhere",
        "example_interfaces/action/Fibonacci",
        "{order: 1}",
        "--timeout",
        "0.5",
    )
    assert out.returncode == 1
    assert out.stderr == "error: no action server for /nowhere appeared within 0.5 s\n"


def test_action_list_type_and_info(cli: Cli, peer: Background) -> None:
    typed, listed, info = cli.run_many(
        ["action", "type", "/fibonacci"],
        ["action", "list", "-t"],
        ["action", "info", "/fibonacci"],
    )
    assert typed.stdout == "example_interfaces/action/Fibonacci\n"
    assert "/fibonacci [example_interfaces/action/Fibonacci]" in listed.stdout.splitlines()
    lines = info.stdout.splitlines()
    assert lines[0] == "Action: /fibonacci"
    assert "Action servers: 1" in lines and "    /demo/cli_peer" in lines


def test_node_list_and_info(cli: Cli, peer: Background) -> None:
    listed, info = cli.run_many(["node", "list"], ["node", "info", "/demo/cli_peer"])
    assert "/demo/cli_peer" in listed.stdout.splitlines()
    assert info.returncode == 0, info.stderr
    lines = info.stdout.splitlines()
    assert lines[0] == "/demo/cli_peer"
    titles = [line for line in lines if line.startswith("  ") and not line.startswith("    ")]
    assert titles == [
        "  Subscribers:",
        "  Publishers:",
        "  Service Servers:",
        "  Service Clients:",
        "  Action Servers:",
        "  Action Clients:",
    ]
    assert "    /add_two_ints: example_interfaces/srv/AddTwoInts" in lines
    assert "    /fibonacci: example_interfaces/action/Fibonacci" in lines


def test_node_info_of_an_unknown_node(cli: Cli, peer: Background) -> None:
    out = cli.run("node", "info", "/demo/cli_peeer", "--timeout", "0.3")
    assert out.returncode == 1
    assert out.stderr == (
        "error: unable to find node '/demo/cli_peeer' within 0.3 s; closest known:"
        " /demo/cli_peer (`ar4sim node list` lists them)\n"
    )


def test_param_list_get_set_dump(cli: Cli, peer: Background) -> None:
    listed = cli.run("param", "list", "/demo/cli_peer")
    assert listed.returncode == 0, listed.stderr
    for name in ("  flags", "  gains.kp", "  label", "  rate"):
        assert name in listed.stdout.splitlines()
    assert cli.run("param", "get", "/demo/cli_peer", "rate").stdout == "Integer value is: 10\n"
    assert cli.run("param", "get", "/demo/cli_peer", "rate", "--hide-type").stdout == "10\n"
    changed = cli.run("param", "set", "/demo/cli_peer", "label", "robot")
    assert changed.returncode == 0 and changed.stdout == "Set parameter successful\n"
    assert cli.run("param", "get", "/demo/cli_peer", "label", "--hide-type").stdout == "robot\n"
    text = cli.run("param", "dump", "/demo/cli_peer").stdout
    params = yaml.safe_load(text)["/demo/cli_peer"]["ros__parameters"]
    assert params["rate"] == 10 and params["gains"] == {"kp": 1.5}
    assert params["flags"] == [True, False] and params["label"] == "robot"
    # What dump prints is a params file, as nodes read them.
    flat = parse_params_yaml(text)["/demo/cli_peer"]
    assert flat["gains.kp"] == 1.5 and flat["label"] == "robot" and flat["flags"] == [True, False]


def test_param_load_sets_what_the_file_gives_the_node(
    cli: Cli, peer: Background, tmp_path: Path
) -> None:
    params = tmp_path / "params.yaml"
    params.write_text(
        "/**:\n  ros__parameters:\n    tag: from_wildcard\n"
        "/demo/cli_peer:\n  ros__parameters:\n    scale:\n      x: 2.5\n"
        "/other:\n  ros__parameters:\n    rate: 1\n"
    )
    out = cli.run("param", "load", "/demo/cli_peer", str(params))
    assert out.returncode == 0, out.stderr
    assert sorted(out.stdout.splitlines()) == [
        "Set parameter scale.x successful",
        "Set parameter tag successful",
    ]
    assert cli.run("param", "get", "/demo/cli_peer", "scale.x").stdout == "Double value is: 2.5\n"
    missing = cli.run("param", "load", "/demo/cli_peer", str(tmp_path / "nope.yaml"))
    assert missing.returncode == 2 and "cannot read the parameter file" in missing.stderr


def test_param_describe(cli: Cli, peer: Background) -> None:
    out = cli.run("param", "describe", "/demo/cli_peer", "rate")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines() == [
        "Parameter name: rate",
        "  Type: integer",
        "  Description: loop rate in Hz",
        "  Constraints:",
        "    Min value: 1",
        "    Max value: 100",
    ]
    unknown = cli.run("param", "describe", "/demo/cli_peer", "rate", "nope")
    assert unknown.returncode == 1 and "parameter(s) nope not declared" in unknown.stderr


def test_param_set_out_of_range_is_refused(cli: Cli, peer: Background) -> None:
    out = cli.run("param", "set", "/demo/cli_peer", "rate", "1000")
    assert out.returncode == 1
    assert out.stderr.startswith("Setting parameter failed")


def test_param_set_of_the_wrong_type_fails(cli: Cli, peer: Background) -> None:
    out = cli.run("param", "set", "/demo/cli_peer", "rate", "fast")
    assert out.returncode == 1
    assert out.stderr.startswith("Setting parameter failed")


def test_param_get_of_an_unset_parameter(cli: Cli, peer: Background) -> None:
    out = cli.run("param", "get", "/demo/cli_peer", "nope")
    assert out.returncode == 1
    assert "parameter 'nope' is not set on /demo/cli_peer" in out.stderr
