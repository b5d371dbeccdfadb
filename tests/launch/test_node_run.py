"""Nodes run by a launch: embedded (threads sharing one graph) and as OS processes."""

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from ar4sim.launch.actions import GroupAction, Shutdown, TimerAction
from ar4sim.launch.launch_ros.actions import Node, PushRosNamespace, SetRemap

Runner = Callable[..., tuple[int, str]]


def echo_lines(out: str) -> list[dict]:  # type: ignore[type-arg]
    return [json.loads(line.split("echo ", 1)[1]) for line in out.splitlines() if " echo {" in line]


def stop_after(seconds: float) -> TimerAction:
    return TimerAction(period=seconds, actions=[Shutdown(reason="test over")])


@pytest.mark.parametrize("processes", [False, True], ids=["embedded", "processes"])
def test_node_gets_ros_arguments_and_named_args(run_launch: Runner, processes: bool) -> None:
    node = Node(
        package="ar4sim_testing",
        executable="echo",
        name="talker",
        output="screen",
        parameters=[{"rate": 5}],
        remappings=[("/tf", "tf")],
        arguments=["positional"],
        named_args={"greeting": "hello"},
    )
    code, out = run_launch(
        GroupAction([PushRosNamespace("left"), SetRemap("/clock", "/sim_clock"), node]),
        stop_after(3.0 if processes else 0.5),
        processes=processes,
    )
    assert code == 0, out  # a Shutdown ends a launch with 0, as in ROS 2
    (seen,) = echo_lines(out)
    argv = seen["argv"]
    assert argv[:2] == ["positional", "--ros-args"]
    joined = " ".join(argv)
    assert "-r __node:=talker" in joined and "-r __ns:=/left" in joined
    assert joined.index("/clock:=/sim_clock") < joined.index("/tf:=tf")
    assert seen["named"] == {"greeting": "hello"}
    assert "[echo-1] echo" in out
    assert "ready: 1 started" in out
    pid_line = next(line for line in out.splitlines() if "process started with pid" in line)
    assert (str(os.getpid()) in pid_line) is (not processes)


def test_embedded_node_exit_code_and_crash(run_launch: Runner) -> None:
    code, out = run_launch(
        Node(package="ar4sim_testing", executable="echo", arguments=["--exit", "3"]),
    )
    assert code == 0, out
    assert "exit code 3" in out


def test_unknown_executable_lists_what_the_package_offers(run_launch: Runner) -> None:
    code, out = run_launch(Node(package="ar4sim_testing", executable="nope"))
    assert code == 1
    assert "no executable 'nope'" in out and "echo, idle, stubborn" in out


def test_embedded_respawn(run_launch: Runner) -> None:
    node = Node(
        package="ar4sim_testing",
        executable="echo",
        arguments=["--exit", "1"],
        respawn=True,
        respawn_delay=0.1,
        respawn_max_retries=1,
        output="screen",
    )
    code, out = run_launch(node)
    assert code == 0, out
    assert len(echo_lines(out)) == 2 and "respawning" in out


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_stops_every_node_with_exit_code_0(tmp_path: Path, signum: int) -> None:
    launch = tmp_path / "three.launch.py"
    launch.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import ExecuteProcess\n"
        "from launch_ros.actions import Node\n"
        "import sys\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([\n"
        "        Node(package='ar4sim_testing', executable='idle', name='a', namespace='/left'),\n"
        "        Node(package='ar4sim_testing', executable='idle', name='b', namespace='/right'),\n"
        "        ExecuteProcess(cmd=[sys.executable, '-c', 'import time; time.sleep(60)'],\n"
        "                       name='sleeper'),\n"
        "    ])\n"
    )
    log_dir = tmp_path / "logs"
    proc = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "launch", str(launch)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=dict(os.environ, AR4SIM_LOG_DIR=str(log_dir)),
    )
    assert proc.stdout is not None
    lines = []
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        lines.append(line)
        if "ready" in line or not line:
            break
    assert any("ready: 3 started" in line for line in lines), "".join(lines)
    sleeper_pid = int(
        next(line for line in lines if "[sleeper-3]: process started" in line)
        .split("[")[-1]
        .rstrip("]\n")
    )
    proc.send_signal(signum)
    rest, _ = proc.communicate(timeout=20)
    assert proc.returncode == 0, rest
    assert "sending signal 'SIGINT'" in rest
    with pytest.raises(ProcessLookupError):
        os.kill(sleeper_pid, 0)
    (run_dir,) = log_dir.iterdir()
    log = (run_dir / "launch.log").read_text()
    assert "ready: 3 started" in log and "cmd: idle --ros-args -r __node:=a -r __ns:=/left" in log


def test_unregistered_executable_runs_from_the_package_lib_folder(
    run_launch: Runner, tmp_path: Path
) -> None:
    from ar4sim.launch.actions import SetEnvironmentVariable

    prefix = tmp_path / "prefix"
    (prefix / "share" / "ament_index" / "resource_index" / "packages").mkdir(parents=True)
    (prefix / "share" / "ament_index" / "resource_index" / "packages" / "mypkg").touch()
    (prefix / "share" / "mypkg").mkdir()
    script = prefix / "lib" / "mypkg" / "hello"
    script.parent.mkdir(parents=True)
    script.write_text('#!/bin/sh\necho "hello $*"\n')
    script.chmod(0o755)
    code, out = run_launch(
        SetEnvironmentVariable("AMENT_PREFIX_PATH", str(prefix)),
        Node(package="mypkg", executable="hello", name="h", output="screen"),
    )
    assert code == 0, out
    assert "[hello-1] hello --ros-args -r __node:=h" in out


def test_embedded_node_ignoring_shutdown_is_left_behind_not_waited_for(run_launch: Runner) -> None:
    start = time.monotonic()
    code, out = run_launch(
        Node(package="ar4sim_testing", executable="stubborn"),
        stop_after(0.2),
        timeouts_s=0.2,
    )
    assert time.monotonic() - start < 5
    assert code == 0  # a Shutdown ends a launch with 0, as in ROS 2
    assert "sending signal 'SIGTERM'" in out and "sending signal 'SIGKILL'" in out
    assert "did not stop; its thread is left behind" in out
