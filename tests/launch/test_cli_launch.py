"""`ar4sim launch` as users run it: a subprocess, its output and exit code."""

import re
import subprocess
import sys
import time
from pathlib import Path

import pytest


def ar4sim(*args: str, timeout: float = 30.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "ar4sim", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


def nodes_of(tree: str) -> list[tuple[str, str, str]]:
    """Return (package, executable, namespace) of every Node line of a -p tree."""
    found = re.findall(
        r"Node\(package='([^']+)', executable='([^']+)',(?: name='[^']+',)? namespace='([^']+)'",
        tree,
    )
    return [tuple(f) for f in found]


SEED_NODES = {
    ("robot_state_publisher", "robot_state_publisher", "/left"),
    ("robot_state_publisher", "robot_state_publisher", "/right"),
    ("ros_gz_sim", "create", "/left"),
    ("ros_gz_sim", "create", "/right"),
    ("ros_gz_bridge", "parameter_bridge", "/"),
}


def test_seed_print_description_shows_every_node(shared_fixtures: Path) -> None:
    done = ar4sim("launch", str(shared_fixtures / "gazebo.launch.py"), "-p")
    assert done.returncode == 0, done.stderr
    nodes = nodes_of(done.stdout)
    assert len(nodes) == 11
    assert SEED_NODES <= set(nodes)
    spawners = [n for n in nodes if n[:2] == ("controller_manager", "spawner")]
    assert len(spawners) == 6
    assert "Command(" not in done.stdout or "xacro" in done.stdout  # shown, never run
    assert "DeclareLaunchArgument('ar_model'" in done.stdout


def test_seed_xml_twin_gives_the_same_nodes(shared_fixtures: Path) -> None:
    py = nodes_of(ar4sim("launch", str(shared_fixtures / "gazebo.launch.py"), "-p").stdout)
    done = ar4sim("launch", str(shared_fixtures / "gazebo.launch.xml"), "-p")
    assert done.returncode == 0, done.stderr
    xml = nodes_of(done.stdout)
    assert sorted(n[:2] for n in xml) == sorted(n[:2] for n in py)
    assert SEED_NODES <= set(xml)


def test_seed_show_args(shared_fixtures: Path) -> None:
    done = ar4sim("launch", str(shared_fixtures / "gazebo.launch.py"), "-s")
    assert done.returncode == 0, done.stderr
    assert "'ar_model':" in done.stdout
    assert "Valid choices are: ['mk1', 'mk2', 'mk3']" in done.stdout
    assert "(default: 'mk3')" in done.stdout


def test_seed_bad_choice_stops_fast(shared_fixtures: Path) -> None:
    start = time.monotonic()
    done = ar4sim("launch", str(shared_fixtures / "gazebo.launch.py"), "ar_model:=mk4")
    assert time.monotonic() - start < 10
    assert done.returncode != 0
    assert "mk4" in done.stderr and "mk1, mk2, mk3" in done.stderr
    assert "process started" not in done.stdout


def test_package_and_file_form() -> None:
    done = ar4sim("launch", "annin_ar4_multi_arm", "gazebo.launch.py", "-p")
    assert done.returncode == 0, done.stderr
    assert SEED_NODES <= set(nodes_of(done.stdout))
    xml = ar4sim("launch", "annin_ar4_multi_arm", "gazebo.launch.xml", "-p")
    assert xml.returncode == 0, xml.stderr
    assert sorted(nodes_of(xml.stdout)) == sorted(nodes_of(done.stdout))


def test_unknown_package_and_file() -> None:
    done = ar4sim("launch", "no_such_package", "x.launch.py")
    assert done.returncode == 1 and "no_such_package" in done.stderr
    done = ar4sim("launch", "annin_ar4_multi_arm", "nope.launch.py")
    assert done.returncode == 1 and "gazebo.launch.py" in done.stderr


def test_unknown_argument_warns_and_required_argument_errors(tmp_path: Path) -> None:
    launch = tmp_path / "req.launch.py"
    launch.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import DeclareLaunchArgument, LogInfo\n"
        "from launch.substitutions import LaunchConfiguration\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([DeclareLaunchArgument('need', description='needed'),\n"
        "        LogInfo(msg=['need=', LaunchConfiguration('need')])])\n"
    )
    done = ar4sim("launch", str(launch))
    assert done.returncode == 1 and "Required launch argument 'need'" in done.stderr
    done = ar4sim("launch", str(launch), "need:=1", "extra:=2")
    assert done.returncode == 0, done.stderr
    assert "argument 'extra' is not declared" in done.stderr
    assert "need=1" in done.stdout


def test_raising_launch_file_shows_its_own_traceback(tmp_path: Path) -> None:
    launch = tmp_path / "broken.launch.py"
    launch.write_text(
        "from launch import LaunchDescription\n"
        "def helper():\n"
        "    raise RuntimeError('the file is broken')\n"
        "def generate_launch_description():\n"
        "    helper()\n"
    )
    done = ar4sim("launch", str(launch))
    assert done.returncode == 1
    assert "the file is broken" in done.stderr
    assert f'File "{launch}", line 3, in helper' in done.stderr
    assert "ar4sim/launch" not in done.stderr


def test_failing_command_shows_line_and_stderr(tmp_path: Path) -> None:
    launch = tmp_path / "cmd.launch.xml"
    launch.write_text(
        "<launch><let name='c' value=\"$(command 'ls /no/such/dir/ar4sim')\"/></launch>"
    )
    done = ar4sim("launch", str(launch))
    assert done.returncode == 1
    assert "ls /no/such/dir/ar4sim" in done.stdout
    assert "No such file or directory" in done.stdout


def test_launch_of_missing_path() -> None:
    done = ar4sim("launch", "/no/such/file.launch.py")
    assert done.returncode == 1 and "/no/such/file.launch.py" in done.stderr


@pytest.mark.parametrize("flag", ["-p", "-s"])
def test_print_and_show_never_run_commands(tmp_path: Path, flag: str) -> None:
    marker = tmp_path / "ran"
    launch = tmp_path / "cmd.launch.py"
    launch.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import LogInfo\n"
        "from launch.substitutions import Command\n"
        "def generate_launch_description():\n"
        f"    return LaunchDescription([LogInfo(msg=Command('touch {marker}'))])\n"
    )
    done = ar4sim("launch", str(launch), flag)
    assert done.returncode == 0, done.stderr
    assert not marker.exists()


def test_error_at_run_time_in_the_launch_file_shows_its_line(tmp_path: Path) -> None:
    launch = tmp_path / "late.launch.py"
    launch.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import OpaqueFunction\n"
        "def boom(context):\n"
        "    return [1 / 0]\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([OpaqueFunction(function=boom)])\n"
    )
    done = ar4sim("launch", str(launch))
    assert done.returncode == 1
    assert "ZeroDivisionError" in done.stdout
    assert f'File "{launch}", line 4, in boom' in done.stdout
    assert "launch_service.py" not in done.stdout
