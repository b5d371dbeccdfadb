"""Time from `ar4sim launch` (a new process) to its `ready` line, for a seed-shaped description.

The description has the seed's structure: a model argument with choices, an included launch
file with arguments, five nodes per arm under /left and /right (parameters, remappings,
arguments) and one bridge node: eleven trivial registered nodes ("ar4sim_testing", "idle").
Prints one JSON line; the goal is ready_s <= 1.0.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

RUNS = 3
GOAL_S = 1.0

INCLUDED = """
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
def generate_launch_description():
    return LaunchDescription([DeclareLaunchArgument('gz_args', default_value=''),
                              DeclareLaunchArgument('on_exit_shutdown', default_value='False')])
"""

MAIN = """
import os
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

def generate_launch_description():
    model = LaunchConfiguration('ar_model')
    nodes = []
    for ns in ['/left', '/right']:
        nodes.append(Node(package='ar4sim_testing', executable='idle', namespace=ns,
                          parameters=[{'robot_description': model}, {'use_sim_time': True}],
                          remappings=[('/tf', 'tf'), ('/tf_static', 'tf_static')]))
        for controller in ['joint_state_broadcaster', 'joint_trajectory_controller',
                           'gripper_controller']:
            nodes.append(Node(package='ar4sim_testing', executable='idle', namespace=ns,
                              arguments=[controller, '-c', ns + '/controller_manager']))
        nodes.append(Node(package='ar4sim_testing', executable='idle', namespace=ns,
                          arguments=['-name', ns + '_arm', '-x', '0']))
    nodes.append(Node(package='ar4sim_testing', executable='idle',
                      arguments=['/clock@rosgraph_msgs/msg/Clock[ignition.msgs.Clock']))
    return LaunchDescription([
        DeclareLaunchArgument('ar_model', default_value='mk3', choices=['mk1', 'mk2', 'mk3']),
        IncludeLaunchDescription(PythonLaunchDescriptionSource(
            os.path.join(os.path.dirname(__file__), 'included.launch.py')),
            launch_arguments={'gz_args': '-r -v 4 w.world', 'on_exit_shutdown': 'True'}.items()),
        *nodes,
    ])
"""


def free_port() -> int:
    """Return a TCP port on loopback that nothing listens on now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        port: int = sock.getsockname()[1]
        return port


def one_run(launch_file: Path, env: dict[str, str]) -> tuple[float, int, int]:
    """Return (seconds to the ready line, nodes it reports started, exit code after SIGINT)."""
    start = time.monotonic()
    proc = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "launch", str(launch_file)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
    )
    assert proc.stdout is not None
    ready_s, started = float("nan"), -1
    for line in proc.stdout:
        if "ready" in line:
            ready_s = time.monotonic() - start
            started = int(line.split("ready:")[1].split()[0])
            break
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=30)
    return ready_s, started, proc.returncode


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "included.launch.py").write_text(INCLUDED)
        launch_file = folder / "seed_shaped.launch.py"
        launch_file.write_text(MAIN)
        env = dict(os.environ, AR4SIM_LOG_DIR=str(folder / "log"))
        # A graph of its own: no user's running system is joined or disturbed.
        env.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))
        env.setdefault("AR4SIM_ROUTER", f"tcp/127.0.0.1:{free_port()}")
        runs = [one_run(launch_file, env) for _ in range(RUNS)]
    times = [r[0] for r in runs]
    print(json.dumps({
        "bench": "launch",
        "ready_s": round(statistics.median(times), 3),
        "ready_s_runs": [round(t, 3) for t in times],
        "goal_s": GOAL_S,
        "nodes_started": runs[0][1],
        "exit_codes": [r[2] for r in runs],
    }))


if __name__ == "__main__":
    main()
