"""`ar4sim interface`: listing and showing the types of the message store.

Most checks call the command line in this process (no graph is involved); the last ones run it
as a real process, for the exit code, the one-line error and stdin.
"""

from __future__ import annotations

import contextlib
import io
import subprocess
import sys
from dataclasses import dataclass

from ar4sim.cli.main import main


@dataclass
class Result:
    returncode: int
    stdout: str
    stderr: str


def _run(*args: str) -> Result:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["interface", *args])
    return Result(code, out.getvalue(), err.getvalue())


def _process(*args: str, stdin: str = "") -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "ar4sim", "interface", *args],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=30,
    )


def test_list_prints_the_three_sections_sorted() -> None:
    out = _run("list")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0] == "Messages:"
    sections = [i for i, line in enumerate(lines) if not line.startswith("    ")]
    assert [lines[i] for i in sections] == ["Messages:", "Services:", "Actions:"]
    messages = lines[1 : sections[1]]
    assert "    std_msgs/msg/String" in messages
    assert messages == sorted(messages)
    assert "    example_interfaces/srv/AddTwoInts" in lines[sections[1] : sections[2]]
    assert "    control_msgs/action/FollowJointTrajectory" in lines[sections[2] :]
    # Parts of services and actions are not interfaces of their own.
    assert not any(line.endswith(("_Request", "_Goal", "_FeedbackMessage")) for line in lines)


def test_list_only_actions() -> None:
    out = _run("list", "-a")
    assert out.returncode == 0
    assert out.stdout.startswith("Actions:\n")
    assert "Messages:" not in out.stdout and "    example_interfaces/action/Fibonacci" in out.stdout


def test_show_expands_nested_types_with_tabs() -> None:
    out = _run("show", "sensor_msgs/msg/JointState")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[:5] == [
        "std_msgs/Header header",
        "\tbuiltin_interfaces/Time stamp",
        "\t\tint32 sec",
        "\t\tuint32 nanosec",
        "\tstring frame_id",
    ]
    assert "float64[] effort" in out.stdout


def test_show_action_keeps_comments_unless_told() -> None:
    shown = _run("show", "example_interfaces/action/Fibonacci").stdout
    assert "# Goal: how many numbers to compute.\nint32 order\n---\n" in shown
    bare = _run("show", "example_interfaces/action/Fibonacci", "--no-comments").stdout
    assert bare == "int32 order\n---\nint32[] sequence\n---\nint32[] sequence\n"


def test_show_reads_the_type_from_stdin() -> None:
    out = _process("show", "-", stdin="std_msgs/msg/String\n")
    assert out.returncode == 0 and out.stdout == "string data\n"


def test_unknown_type_is_one_line_with_suggestions_and_exit_2() -> None:
    out = _process("show", "std_msgs/msg/Strin")
    assert out.returncode == 2
    assert out.stdout == ""
    assert out.stderr.count("\n") == 1 and "Traceback" not in out.stderr
    assert out.stderr.startswith("error: unknown message type 'std_msgs/msg/Strin'")
    assert "std_msgs/msg/String" in out.stderr


def test_malformed_type_name_says_what_is_valid() -> None:
    out = _run("show", "String")
    assert out.returncode == 2
    assert "expected three parts separated by '/'" in out.stderr


def test_a_part_of_a_service_points_at_the_service() -> None:
    out = _run("show", "example_interfaces/srv/AddTwoInts_Request")
    assert out.returncode == 2
    assert "`ar4sim interface show example_interfaces/srv/AddTwoInts`" in out.stderr


def test_packages_package_and_proto() -> None:
    assert "example_interfaces" in _run("packages", "-a").stdout.splitlines()
    assert _run("package", "example_interfaces", "-s").stdout == (
        "example_interfaces/srv/AddTwoInts\nexample_interfaces/srv/SetBool\n"
        "example_interfaces/srv/Trigger\n"
    )
    unknown = _run("package", "nope")
    assert unknown.returncode == 1 and "unknown package 'nope'" in unknown.stderr
    assert _run("proto", "example_interfaces/action/Fibonacci").stdout == '"order: 0\n"\n'
    assert _run("proto", "example_interfaces/srv/AddTwoInts", "--no-quotes").stdout == (
        "a: 0\nb: 0\n\n"
    )
