"""`ar4sim topic` across processes: one terminal publishes, others list, echo and measure."""

from __future__ import annotations

import re
import signal
from typing import Any

import pytest

from ar4sim.cli.main import main

Background = Cli = Any


@pytest.fixture(scope="module")
def talker(cli: Cli) -> Background:
    """Terminal A: `ar4sim topic pub /chatter std_msgs/msg/String "{data: hi}" --rate 10`."""
    proc = cli.start_cli(
        "topic", "pub", "/chatter", "std_msgs/msg/String", "{data: hi}", "--rate", "10"
    )
    proc.wait_for("publisher: beginning loop")
    proc.wait_for("publishing #1: std_msgs.msg.String(data='hi')")
    return proc


def test_echo_once_prints_the_message_as_yaml(cli: Cli, talker: Background) -> None:
    out = cli.run("topic", "echo", "/chatter", "--once", "--timeout", "10")
    assert out.returncode == 0, out.stderr
    assert out.stdout == "data: hi\n---\n"


def test_echo_with_type_and_field(cli: Cli, talker: Background) -> None:
    out = cli.run(
        "topic",
        "echo",
        "/chatter",
        "std_msgs/msg/String",
        "--field",
        "data",
        "--once",
        "--timeout",
        "10",
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout == "hi\n---\n"


def test_echo_filter(cli: Cli, talker: Background, capsys: pytest.CaptureFixture[str]) -> None:
    out = cli.run("topic", "echo", "/chatter", "--filter", "m.data == 'hi'", "--once", "--csv")
    assert out.returncode == 0, out.stderr
    assert out.stdout == "hi\n"
    # A malformed expression is refused before the graph is joined.
    assert main(["topic", "echo", "/chatter", "--filter", "m.data ==", "--once"]) == 2
    assert "--filter 'm.data ==' is not a Python expression" in capsys.readouterr().err


def test_echo_of_an_unknown_field_lists_the_fields(cli: Cli, talker: Background) -> None:
    out = cli.run("topic", "echo", "/chatter", "--field", "nope", "--once", "--timeout", "10")
    assert out.returncode == 2
    assert "String has no field 'nope'; its fields: data" in out.stderr


def test_echo_with_another_type_than_published_is_refused(cli: Cli, talker: Background) -> None:
    out = cli.run("topic", "echo", "/chatter", "std_msgs/msg/Int32", "--once", "--timeout", "5")
    assert out.returncode == 2
    assert out.stderr.startswith(
        "error: topic /chatter is published as std_msgs/msg/String, not std_msgs/msg/Int32"
    )


def test_list_find_type_and_info(cli: Cli, talker: Background) -> None:
    listed, typed_list, found, not_found, typed, info, verbose, verbose_list = cli.run_many(
        ["topic", "list"],
        ["topic", "list", "-t"],
        ["topic", "find", "std_msgs/msg/String"],
        ["topic", "find", "std_msgs/msg/Bool"],
        ["topic", "type", "/chatter"],
        ["topic", "info", "/chatter"],
        ["topic", "info", "/chatter", "-v"],
        ["topic", "list", "-v"],
    )
    assert listed.returncode == 0, listed.stderr
    assert "/chatter" in listed.stdout.splitlines()
    assert "/chatter [std_msgs/msg/String]" in typed_list.stdout.splitlines()
    assert "/chatter" in found.stdout.splitlines() and not_found.stdout == ""
    assert typed.stdout == "std_msgs/msg/String\n"
    assert info.stdout.splitlines()[:2] == ["Type: std_msgs/msg/String", "Publisher count: 1"]
    assert "Endpoint type: PUBLISHER" in verbose.stdout
    assert (
        "Topic type hash: RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
        in verbose.stdout
    )
    assert " * /chatter [std_msgs/msg/String] 1 publisher" in verbose_list.stdout.splitlines()


def test_hz_reports_about_ten_hz(cli: Cli, talker: Background) -> None:
    out = cli.run("topic", "hz", "/chatter", "--timeout", "4")
    assert out.returncode == 0, out.stderr
    rates = [float(r) for r in re.findall(r"^average rate: (\d+\.\d{3})$", out.stdout, re.M)]
    assert rates, out.stdout
    assert all(8.0 < rate < 12.0 for rate in rates), rates
    assert re.search(
        r"^\tmin: \d\.\d{3}s max: \d\.\d{3}s std dev: \d\.\d{5}s window: \d+$", out.stdout, re.M
    )


def test_echo_ends_cleanly_on_ctrl_c(cli: Cli, talker: Background) -> None:
    echo = cli.start_cli("topic", "echo", "/chatter")
    echo.wait_for("data: hi")
    assert echo.stop(signal.SIGINT) == 0


def test_echo_times_out_on_a_topic_nobody_publishes(cli: Cli) -> None:
    out = cli.run("topic", "echo", "/nobody", "std_msgs/msg/String", "--timeout", "0.5")
    assert out.returncode == 1
    # A wait shorter than discovery ends before it would say what it waits for.
    assert out.stderr == "error: no message on /nobody arrived within 0.5 s\n"


def test_pub_once_waits_for_a_subscription_and_times_out(cli: Cli) -> None:
    out = cli.run(
        "topic", "pub", "/lonely", "std_msgs/msg/Int32", "{data: 1}", "--once", "--timeout", "0.5"
    )
    assert out.returncode == 1
    assert "Waiting for at least 1 matching subscription(s)..." in out.stdout
    assert "error: no 1 matching subscription(s) on /lonely appeared within 0.5 s" in out.stderr


def test_pub_once_reaches_an_echo(cli: Cli) -> None:
    echo = cli.start_cli(
        "topic", "echo", "/numbers", "std_msgs/msg/Int32", "--once", "--timeout", "20"
    )
    out = cli.run(
        "topic", "pub", "/numbers", "std_msgs/msg/Int32", "{data: 7}", "--once", "--timeout", "15"
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[:3] == [
        "Waiting for at least 1 matching subscription(s)...",
        "publisher: beginning loop",
        "publishing #1: std_msgs.msg.Int32(data=7)",
    ]
    echo.wait_for("data: 7")
    assert echo.proc.wait(10) == 0


@pytest.mark.parametrize(
    ("args", "problem"),
    [
        (["std_msgs/msg/Strin", "{data: hi}"], "unknown message type 'std_msgs/msg/Strin'"),
        (["std_msgs/msg/String", "{data: hi"], "VALUES is not valid YAML"),
        (["std_msgs/msg/String", "{date: hi}"], "no such field; valid fields: data"),
        (["std_msgs/msg/Int32", "{data: [1]}"], "expected int32"),
        (["std_msgs/msg/String", "hello"], "must be a YAML mapping"),
    ],
)
def test_pub_bad_input_is_one_line_and_exit_2(
    args: list[str], problem: str, capsys: pytest.CaptureFixture[str]
) -> None:
    # Refused before any graph is joined, so this runs in the test's own process; the
    # subprocess checks below show the same line and exit code from a real process.
    code = main(["topic", "pub", "/bad", *args, "--once", "--timeout", "0.1"])
    out = capsys.readouterr()
    assert code == 2, (out.out, out.err)
    assert out.err.startswith("error: ") and out.err.count("\n") == 1
    assert problem in out.err


def test_pub_bad_input_from_a_real_process(cli: Cli) -> None:
    out = cli.run("topic", "pub", "/bad", "std_msgs/msg/String", "{date: hi}", "--once")
    assert out.returncode == 2
    assert out.stderr.startswith("error: VALUES does not fit std_msgs/msg/String: field 'date'")
    assert out.stderr.count("\n") == 1 and "Traceback" not in out.stderr


def test_bad_topic_name_is_exit_2(cli: Cli) -> None:
    out = cli.run("topic", "echo", "/no spaces", "--once")
    assert out.returncode == 2
    assert "invalid topic name '/no spaces'" in out.stderr


def test_errors_of_the_graph_layer_are_one_line(cli: Cli) -> None:
    bad_node = cli.run("topic", "pub", "/x", "std_msgs/msg/String", "-n", "bad name", "--once")
    assert bad_node.returncode == 2
    assert bad_node.stderr.startswith("error: invalid node name 'bad name'")
    bad_domain = cli.run("topic", "list", env={"ROS_DOMAIN_ID": "abc"})
    assert bad_domain.returncode == 1
    assert bad_domain.stderr == (
        "error: cannot join the graph: ROS_DOMAIN_ID='abc' is not a domain id (an integer 0..232)\n"
    )


def test_pub_times_without_waiting(cli: Cli) -> None:
    out = cli.run(
        "topic", "pub", "/t", "std_msgs/msg/Int32", "{data: 4}", "-t", "3", "-w", "0", "-r", "50"
    )
    assert out.returncode == 0, out.stderr
    published = [line for line in out.stdout.splitlines() if line.startswith("publishing #")]
    assert published == [f"publishing #{n}: std_msgs.msg.Int32(data=4)" for n in (1, 2, 3)]


def test_a_late_echo_gets_a_latched_message(cli: Cli) -> None:
    latched = cli.start_cli(
        "topic", "pub", "/latched", "std_msgs/msg/String", "{data: kept}", "--once", "-w", "0",
        "--qos-durability", "transient_local", "--keep-alive", "20",
    )  # fmt: skip
    latched.wait_for("publishing #1")
    out = cli.run("topic", "echo", "/latched", "--once", "--timeout", "10")
    assert out.returncode == 0, out.stderr
    assert out.stdout == "data: kept\n---\n"
    info = cli.run("topic", "info", "/latched", "-v").stdout
    assert "  Durability: TRANSIENT_LOCAL" in info
    latched.stop()
