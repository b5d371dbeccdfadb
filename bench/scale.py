"""How the whole system scales with the number of arms: N = 2, 8, 32 in one simulated world.

For each N a launch file is generated with the seed's structure (the ros_gz_sim world include,
then per arm under its own namespace: xacro robot_description, robot_state_publisher, three
spawners, create; one /clock bridge), the arms on a grid 1 m apart. It runs as
`ar4sim launch FILE` (one process, AR4SIM_RTF=0: as fast as it goes) on a graph of its own (a
free loopback port, a random ROS domain); ready_s is the time from its start to its `ready:`
line. A client in another process (`arm_client.py`) then keeps every arm following trajectories
through its follow_joint_trajectory action and subscribes to the first arm's joint_states and
the last arm's tf. Once it says `client ready`, the bench measures the real-time factor from the
/clock messages a node of its own receives over a window of wall time (first to last), and the
launch's resident memory (VmRSS, with its descendants). The client's report proves the arms
moved: every arm finished a goal. Prints one JSON line: {"scale": [{arms, rtf, rss_mb, ready_s,
wall_ms_per_sim_s_per_arm, goals_done}, ...], "cost_per_arm_growth" (wall_ms_per_sim_s_per_arm
at the most arms over that at the fewest; 1.0 is flat), "window_s", "goal"}. A count that fails
is reported with its error, the others still measure, and the bench exits 1.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from arm_client import TRAJECTORY_S  # siblings; `python bench/scale.py` puts bench/ first
from startup import isolate_graph
from system_rig import ArmClient, ClockWatch, Launch, span, watched_clock

COUNTS = [int(n) for n in os.environ.get("BENCH_ARMS", "2,8,32").split(",")]
WINDOW_S = float(os.environ.get("BENCH_WINDOW_S", "5"))
READY_TIMEOUT_S = float(os.environ.get("BENCH_READY_TIMEOUT_S", "120"))
GOAL = {"arms": 32, "rtf_min": 1.0, "cost_per_arm": "flat from 2 to 32 arms"}

LAUNCH = '''
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import Command, FindExecutable, LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

ARMS = {arms!r}


def generate_launch_description():
    model = LaunchConfiguration("ar_model")
    world = os.path.join(get_package_share_directory("annin_ar4_gazebo"), "worlds", "empty.world")
    controllers = PathJoinSubstitution(
        [FindPackageShare("annin_ar4_driver"), "config", "controllers.yaml"])
    entities = [
        DeclareLaunchArgument("ar_model", default_value="mk3", choices=["mk1", "mk2", "mk3"]),
        IncludeLaunchDescription(
            PythonLaunchDescriptionSource(
                [FindPackageShare("ros_gz_sim"), "/launch/gz_sim.launch.py"]),
            launch_arguments={{
                "gz_args": f"-r -v 4 {{world}}", "on_exit_shutdown": "True"}}.items()),
    ]
    for ns, x, y in ARMS:
        description = Command([
            PathJoinSubstitution([FindExecutable(name="xacro")]), " ",
            PathJoinSubstitution([FindPackageShare("annin_ar4_description"), "urdf",
                                  "ar_gazebo.urdf.xacro"]),
            " ar_model:=", model, f" namespace:={{ns}} simulation_controllers:=", controllers])
        entities.append(Node(
            package="robot_state_publisher", executable="robot_state_publisher", namespace=ns,
            parameters=[{{"robot_description": description}}, {{"use_sim_time": True}}],
            remappings=[("/tf", "tf"), ("/tf_static", "tf_static")]))
        for name in ("joint_state_broadcaster", "joint_trajectory_controller",
                     "gripper_controller"):
            arguments = [name, "-c", f"{{ns}}/controller_manager"]
            if name != "joint_state_broadcaster":
                arguments += ["--param-file", controllers]
            entities.append(Node(package="controller_manager", executable="spawner",
                                 arguments=arguments, namespace=ns))
        entities.append(Node(
            package="ros_gz_sim", executable="create", namespace=ns,
            arguments=["-name", f"{{ns}}_arm", "-topic", f"{{ns}}/robot_description",
                       "-x", str(x), "-y", str(y), "-z", "0"]))
    entities.append(Node(package="ros_gz_bridge", executable="parameter_bridge",
                         arguments=["/clock@rosgraph_msgs/msg/Clock[ignition.msgs.Clock"]))
    return LaunchDescription(entities)
'''


def arms_on_grid(count: int) -> list[tuple[str, float, float]]:
    """Return (namespace, x, y) of `count` arms on a square grid, 1 m apart."""
    side = math.ceil(math.sqrt(count))
    return [(f"/arm_{i}", float(i % side), float(i // side)) for i in range(count)]


def family(pid: int) -> list[int]:
    """Return `pid` and its descendants, from every process's parent in /proc."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            # "pid (comm) state ppid ...": comm may hold spaces and parentheses.
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue  # it ended meanwhile
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    found, todo = [], [pid]
    while todo:
        member = todo.pop()
        found.append(member)
        todo += children.get(member, [])
    return found


def rss_mb(pid: int) -> float:
    """Return the resident memory of process `pid` and its descendants, in MiB (VmRSS)."""
    total_kb = 0
    for member in family(pid):
        try:
            status = Path(f"/proc/{member}/status").read_text()
        except OSError:
            continue  # it ended meanwhile
        total_kb += sum(int(line.split()[1]) for line in status.splitlines()
                        if line.startswith("VmRSS:"))
    return total_kb / 1024.0


def measure(clock: ClockWatch, count: int, folder: Path) -> dict[str, Any]:
    """Run the generated launch with `count` arms, driven by the client; return its numbers."""
    arms = arms_on_grid(count)
    namespaces = [ns for ns, _, _ in arms]
    path = folder / f"arms_{count}.launch.py"
    path.write_text(LAUNCH.format(arms=arms))
    entry: dict[str, Any] = {"arms": count, "rtf": None, "rss_mb": None, "ready_s": None}
    try:
        with Launch([str(path)]) as launch:
            entry["ready_s"] = round(launch.wait_ready(READY_TIMEOUT_S), 2)
            with ArmClient(namespaces, states=namespaces[:1], tf=namespaces[-1:]) as client:
                client.wait_ready(READY_TIMEOUT_S)
                clock.take()
                time.sleep(WINDOW_S)
                samples = clock.take()
                entry["rss_mb"] = round(rss_mb(launch.proc.pid), 1)
                sim_s, wall_s = span(samples)
                # However slow the world, every arm gets the time to finish the goal it had
                # accepted before the window (the client was ready then).
                goal_ends_ns = samples[0][1] + int((TRAJECTORY_S + 1.0) * 1e9)
                clock.wait_for_sim_ns(goal_ends_ns, READY_TIMEOUT_S)
                report = client.finish()
    except (RuntimeError, AssertionError, subprocess.TimeoutExpired) as exc:
        # Reported, not raised: the other counts still measure.
        return {**entry, "error": str(exc)}
    rtf = sim_s / wall_s
    return {**entry, "rtf": round(rtf, 2),
            "wall_ms_per_sim_s_per_arm": round(1000.0 / (rtf * count), 2),
            "goals_done": sum(report["goals_done"].values())}


def cost_growth(results: list[dict[str, Any]]) -> float | None:
    """Return the cost per arm at the most arms over that at the fewest (None: too few ran)."""
    costs = [r["wall_ms_per_sim_s_per_arm"] for r in sorted(results, key=lambda r: r["arms"])
             if "wall_ms_per_sim_s_per_arm" in r]
    return round(costs[-1] / costs[0], 2) if len(costs) >= 2 else None


def main() -> int:
    isolate_graph()
    results = []
    with tempfile.TemporaryDirectory(prefix="ar4sim-scale-bench-") as folder:
        os.environ["AR4SIM_LOG_DIR"] = str(Path(folder) / "log")
        with watched_clock("scale_bench") as clock:
            for count in COUNTS:
                results.append(measure(clock, count, Path(folder)))
    print(json.dumps({"scale": results, "cost_per_arm_growth": cost_growth(results),
                      "window_s": WINDOW_S, "goal": GOAL}))
    return 1 if any("error" in r for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
