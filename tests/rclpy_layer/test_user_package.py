"""A user's ament package on AMENT_PREFIX_PATH: its executables, its interfaces, its launch file."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from ar4sim.msgs.store import user_interface_packages
from ar4sim.packages.executables import (
    command_line,
    find_installed,
    installed_executables,
    is_python_program,
    unknown_executable_message,
)

TALKER = '''\
#!/usr/bin/env python3
"""Publish my_pkg/msg/Thing on `thing` with the `text` parameter, ten times a second."""
import rclpy
from rclpy.node import Node
from my_pkg.msg import Thing


def main():
    rclpy.init()
    node = Node("talker")
    text = node.declare_parameter("text", "unset").value
    publisher = node.create_publisher(Thing, "thing", 10)
    count = [0]

    def tick():
        count[0] += 1
        publisher.publish(Thing(text=f"{text} from {node.get_fully_qualified_name()}",
                                count=count[0]))

    node.create_timer(0.1, tick)
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
'''

LAUNCH = '''\
from launch import LaunchDescription
from launch_ros.actions import Node


def generate_launch_description():
    return LaunchDescription([
        Node(package="my_pkg", executable="talker", name="speaker", namespace="ns",
             parameters=[{"text": "hello"}], remappings=[("thing", "things")], output="screen"),
    ])
'''


def make_executable(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    path.chmod(0o755)
    return path


@pytest.fixture
def prefix(tmp_path: Path) -> Path:
    """Return an install prefix as colcon leaves it for an ament_python package `my_pkg`."""
    root = tmp_path / "install"
    markers = root / "share" / "ament_index" / "resource_index" / "packages"
    markers.mkdir(parents=True)
    (markers / "my_pkg").touch()
    share = root / "share" / "my_pkg"
    (share / "msg").mkdir(parents=True)
    (share / "package.xml").write_text(
        '<?xml version="1.0"?>\n<package format="3"><name>my_pkg</name><version>0.1.0</version>'
        "<description>a user's package</description><maintainer email='me@example.com'>me"
        "</maintainer><license>MIT</license></package>\n"
    )
    (share / "msg" / "Thing.msg").write_text("# A thing.\nstring text\nint32 count\n")
    (share / "launch").mkdir()
    (share / "launch" / "talk.launch.py").write_text(LAUNCH)
    make_executable(root / "lib" / "my_pkg" / "talker", TALKER)
    make_executable(root / "lib" / "my_pkg" / "show", '#!/bin/sh\necho "show $*"\n')
    (root / "lib" / "my_pkg" / "notes.txt").write_text("not a program\n")
    return root


def env_with(prefix: Path) -> dict[str, str]:
    environ = {k: v for k, v in os.environ.items() if k not in ("AR4SIM_RCLPY", "PYTHONPATH")}
    environ["AMENT_PREFIX_PATH"] = str(prefix)
    return environ


def ar4sim(*words: str, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "ar4sim", *words],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
        check=False,
    )


# -- executables -----------------------------------------------------------------------------


def test_installed_executables_are_found_and_python_ones_run_with_the_layer(prefix: Path) -> None:
    env = env_with(prefix)
    talker = find_installed("my_pkg", "talker", env)
    assert talker == prefix / "lib" / "my_pkg" / "talker"
    assert find_installed("my_pkg", "notes.txt", env) is None
    assert find_installed("my_pkg", "../my_pkg/talker", env) is None
    assert find_installed("no_pkg", "talker", env) is None
    assert installed_executables("my_pkg", env) == ["show", "talker"]
    assert command_line(talker, ["--ros-args"]) == [
        sys.executable, "-m", "ar4sim", "python", str(talker), "--ros-args",
    ]
    show = prefix / "lib" / "my_pkg" / "show"
    assert command_line(show, ["a"]) == [str(show), "a"]


@pytest.mark.parametrize(
    ("name", "text", "python"),
    [
        ("a.py", "print(1)\n", True),
        ("b", "#!/usr/bin/python3\n", True),
        ("c", "#!/usr/bin/env -S python3.11 -u\n", True),
        ("d", "#!/bin/sh\necho python\n", False),
        ("e", "\x7fELF\x02\x01", False),
    ],
)
def test_python_programs_are_told_by_name_or_shebang(
    tmp_path: Path, name: str, text: str, python: bool
) -> None:
    assert is_python_program(make_executable(tmp_path / name, text)) is python


def test_an_unknown_executable_lists_registry_and_lib_folder(prefix: Path) -> None:
    env = env_with(prefix)
    message = unknown_executable_message("my_pkg", "nope", ["extra"], ["demo_nodes"], env)
    assert message == "package 'my_pkg' has no executable 'nope'; it offers: extra, show, talker"
    message = unknown_executable_message("no_pkg", "x", [], ["demo_nodes", "rviz2"], env)
    assert "no package 'no_pkg'" in message and "known packages: demo_nodes, rviz2" in message


def test_run_executes_what_the_lib_folder_holds(prefix: Path) -> None:
    env = env_with(prefix)
    done = ar4sim("run", "my_pkg", "show", "a", "--ros-args", "-r", "__node:=s", env=env)
    assert (done.returncode, done.stdout) == (0, "show a --ros-args -r __node:=s\n"), done.stderr
    done = ar4sim("run", "my_pkg", "nope", env=env)
    assert done.returncode == 1
    assert "package 'my_pkg' has no executable 'nope'; it offers: show, talker" in done.stderr
    done = ar4sim("run", "demo_nodes", "nope", env=env)
    assert "it offers: listener, talker" in done.stderr


# -- interfaces ------------------------------------------------------------------------------


def test_the_store_takes_users_packages_and_skips_its_own(prefix: Path, tmp_path: Path) -> None:
    ros = tmp_path / "ros"
    (ros / "share" / "std_msgs" / "msg").mkdir(parents=True)
    (ros / "share" / "std_msgs" / "msg" / "String.msg").write_text("int64 other\n")
    (ros / "share" / "my_pkg" / "msg").mkdir(parents=True)  # later on the path: hidden
    (ros / "share" / "no_interfaces").mkdir()
    environ = {"AMENT_PREFIX_PATH": os.pathsep.join([str(prefix), str(ros)])}
    found = user_interface_packages({"std_msgs"}, environ)
    assert found == [prefix / "share" / "my_pkg"]


def test_interface_show_knows_a_users_message_and_its_changes(prefix: Path) -> None:
    env = env_with(prefix)
    done = ar4sim("interface", "show", "my_pkg/msg/Thing", env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["# A thing.", "string text", "int32 count"]
    (prefix / "share" / "my_pkg" / "msg" / "Thing.msg").write_text("string text\nfloat64 size\n")
    done = ar4sim("interface", "show", "my_pkg/msg/Thing", env=env)
    assert done.stdout.splitlines() == ["string text", "float64 size"], done.stderr


def test_a_broken_users_package_leaves_the_store_working(prefix: Path) -> None:
    (prefix / "share" / "my_pkg" / "msg" / "Thing.msg").write_text("nope_msgs/Nope thing\n")
    done = ar4sim("interface", "show", "std_msgs/msg/Bool", env=env_with(prefix))
    assert done.returncode == 0 and done.stdout.strip() == "bool data"
    assert "my_pkg" in done.stderr and "left out of the message store" in done.stderr


# -- end to end ------------------------------------------------------------------------------


def test_a_launch_file_starts_the_users_python_node(prefix: Path) -> None:
    env = env_with(prefix)
    launch = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "launch", "my_pkg", "talk.launch.py"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=env,
    )
    try:
        echo = ar4sim(
            "topic", "echo", "/ns/things", "my_pkg/msg/Thing", "--once", "--timeout", "30",
            env=env,
        )
        assert echo.returncode == 0, echo.stderr
        assert "text: hello from /ns/speaker" in echo.stdout, echo.stdout
    finally:
        launch.send_signal(signal.SIGINT)
        out, _ = launch.communicate(timeout=30)
    assert launch.returncode == 0, out
    assert "[talker-1]: process started" in out, out


def test_python_node_gets_its_ros_arguments(prefix: Path) -> None:
    script = textwrap.dedent(
        """\
        #!/usr/bin/env python3
        import rclpy
        from rclpy.node import Node
        rclpy.init()
        node = Node("probe")
        print(node.get_fully_qualified_name(), node.get_parameter("use_sim_time").value)
        node.destroy_node()
        rclpy.shutdown()
        """
    )
    make_executable(prefix / "lib" / "my_pkg" / "probe", script)
    done = ar4sim(
        "run", "my_pkg", "probe", "--ros-args", "-r", "__node:=p", "-r", "__ns:=/left",
        "-p", "use_sim_time:=true", env=env_with(prefix),
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["/left/p", "True"]
