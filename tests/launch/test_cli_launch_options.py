"""`ar4sim launch`'s options that `ros2 launch` has: prefix, filter, -a, -n, -p/-s exclusive."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

SHOW = "import os; print('seen', os.environ.get('AR4SIM_PREFIXED', 'no'))"


def ar4sim(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ar4sim", "launch", *args], capture_output=True,
                          text=True, timeout=60, check=False, stdin=subprocess.DEVNULL)


@pytest.fixture
def launch_file(tmp_path: Path) -> Path:
    path = tmp_path / "show.launch.py"
    path.write_text(
        "import sys\n"
        "from launch import LaunchDescription\n"
        "from launch.actions import ExecuteProcess\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([\n"
        f"        ExecuteProcess(cmd=[sys.executable, '-c', {SHOW!r}], name='show',\n"
        "                       output='screen'),\n"
        "        ExecuteProcess(cmd=[sys.executable, '-c', 'print(\"quiet one\")'], name='quiet',\n"
        "                       output='log'),\n"
        "    ])\n"
    )
    return path


def test_launch_prefix_goes_before_every_executable(launch_file: Path) -> None:
    plain = ar4sim(str(launch_file))
    assert plain.returncode == 0 and "seen no" in plain.stdout
    done = ar4sim(str(launch_file), "--launch-prefix", "env AR4SIM_PREFIXED=yes")
    assert done.returncode == 0, done.stderr
    assert "seen yes" in done.stdout
    # Not a launch argument of the file: no warning that it declares none such.
    assert "not declared" not in done.stderr


def test_launch_prefix_filter_picks_executables_by_name(launch_file: Path) -> None:
    done = ar4sim(str(launch_file), "--launch-prefix", "env AR4SIM_PREFIXED=yes",
                  "--launch-prefix-filter", "nothing-like-python")
    assert done.returncode == 0 and "seen no" in done.stdout
    done = ar4sim(str(launch_file), "--launch-prefix", "env AR4SIM_PREFIXED=yes",
                  "--launch-prefix-filter", "python.*")
    assert done.returncode == 0 and "seen yes" in done.stdout


@pytest.mark.parametrize(("args", "said"), [
    (["--launch-prefix-filter", "x"], "--launch-prefix-filter needs --launch-prefix"),
    (["--launch-prefix", "env", "--launch-prefix-filter", "("], "is not a regular expression"),
])
def test_bad_prefix_options_are_refused_before_anything_starts(
        launch_file: Path, args: list[str], said: str) -> None:
    done = ar4sim(str(launch_file), *args)
    assert done.returncode == 1 and said in done.stderr
    assert "seen" not in done.stdout


def test_show_all_output_puts_log_only_output_on_screen(launch_file: Path) -> None:
    assert "quiet one" not in ar4sim(str(launch_file)).stdout
    done = ar4sim(str(launch_file), "-a")
    assert done.returncode == 0 and "quiet one" in done.stdout


def test_print_and_show_args_exclude_each_other(launch_file: Path) -> None:
    done = ar4sim(str(launch_file), "-p", "-s")
    assert done.returncode == 2 and "not allowed with" in done.stderr


def test_noninteractive_runs_the_same(launch_file: Path) -> None:
    done = ar4sim(str(launch_file), "-n")
    assert done.returncode == 0 and "seen no" in done.stdout


def test_a_registered_node_with_a_prefix_runs_as_a_process(tmp_path: Path) -> None:
    # A prefix wraps a command: the node that would run embedded becomes an OS process.
    path = tmp_path / "node.launch.py"
    path.write_text(
        "from launch import LaunchDescription\n"
        "from launch_ros.actions import Node\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([Node(package='ar4sim_testing', executable='echo',\n"
        "                                   arguments=['--exit', '0'], output='screen')])\n"
    )
    def started_pid(*args: str) -> tuple[int, int]:
        """Return (the launch's pid, the pid the node's process started line names)."""
        proc = subprocess.Popen([sys.executable, "-m", "ar4sim", "launch", str(path), *args],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                stdin=subprocess.DEVNULL)
        out, _ = proc.communicate(timeout=60)
        assert proc.returncode == 0 and '"--exit", "0"' in out, out
        found = re.search(r"\[echo-1\]: process started with pid \[(\d+)\]", out)
        assert found, out
        return proc.pid, int(found.group(1))

    launch_pid, node_pid = started_pid()
    assert node_pid == launch_pid  # embedded: a thread of the launch's own process
    launch_pid, node_pid = started_pid("--launch-prefix", "env AR4SIM_PREFIXED=yes")
    assert node_pid != launch_pid
