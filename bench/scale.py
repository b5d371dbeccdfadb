"""How the whole system scales with the number of arms: N = 2, 8, 32 in one simulated world.

For each N a launch file is generated with the seed's structure (the ros_gz_sim world include,
then per arm under its own namespace: xacro robot_description, robot_state_publisher, three
spawners, create; one /clock bridge), the arms on a grid 1 m apart. It runs as
`ar4sim launch` (one process, AR4SIM_RTF=0: as fast as it goes). Once every controller is active,
the bench publishes one long trajectory to every arm's joint_trajectory_controller and measures
the real-time factor from two /clock samples a window of wall time apart, while all arms move,
and the launch's resident memory. Prints one JSON line: {"scale": [{arms, rtf, rss_mb,
ready_s, wall_ms_per_sim_s_per_arm}, ...]} (goals: cost linear in N; 32 arms at rtf >= 1).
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

from startup import NotReadyError, isolate_graph, stop, wait_until_ready

COUNTS = [int(n) for n in os.environ.get("BENCH_ARMS", "2,8,32").split(",")]
WINDOW_S = float(os.environ.get("BENCH_WINDOW_S", "5"))
JOINTS = [f"joint_{i}" for i in range(1, 7)]
READY_TIMEOUT_S = float(os.environ.get("BENCH_READY_TIMEOUT_S", "120"))
TRAJECTORY_S = 600.0  # longer than any window at any factor, so no arm stops while measured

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


def one_message(node: Any, executor: Any, msg_type: str, topic: str) -> tuple[Any, float]:
    """Return the next message on `topic` and the perf_counter time it arrived."""
    got: list[tuple[Any, float]] = []
    subscription = node.create_subscription(
        msg_type, topic, lambda msg: got or got.append((msg, time.perf_counter())), 10
    )
    try:
        deadline = time.perf_counter() + 30.0
        while not got:
            if time.perf_counter() > deadline:
                raise SystemExit(f"no message on {topic} within 30 s")
            executor.spin_once(timeout_s=0.01)
        return got[0]
    finally:
        node.destroy_subscription(subscription)


def sim_seconds(clock: Any) -> float:
    """Return a rosgraph_msgs/Clock in seconds."""
    return float(clock.clock.sec) + float(clock.clock.nanosec) * 1e-9


def send_trajectories(node: Any, namespaces: list[str]) -> None:
    """Publish one long back-and-forth trajectory to every arm (starting now, phase per arm)."""
    from ar4sim.msgs.store import default_store

    store = default_store()
    for k, ns in enumerate(namespaces):
        points = []
        for i in range(1, int(TRAJECTORY_S / 0.5) + 1):
            t = 0.5 * i
            points.append(store.new(
                "trajectory_msgs/msg/JointTrajectoryPoint",
                positions=[0.4 * math.sin(0.8 * t + k)] * len(JOINTS),
                time_from_start=store.new("builtin_interfaces/msg/Duration",
                                          sec=int(t), nanosec=int(round((t % 1) * 1e9))),
            ))
        message = store.new("trajectory_msgs/msg/JointTrajectory", joint_names=JOINTS,
                            points=points)
        publisher = node.create_publisher(
            "trajectory_msgs/msg/JointTrajectory",
            f"{ns}/joint_trajectory_controller/joint_trajectory", 10,
        )
        deadline = time.perf_counter() + 10.0
        while publisher.get_subscription_count() == 0 and time.perf_counter() < deadline:
            time.sleep(0.01)
        publisher.publish(message)


def rss_mb(pid: int) -> float:
    """Return the resident memory of process `pid` and its children, in MiB (Linux /proc)."""
    total_kb = 0
    pids = [pid]
    try:
        children = Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
        pids += [int(c) for c in children]
    except OSError:
        pass
    for p in pids:
        try:
            for line in Path(f"/proc/{p}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    total_kb += int(line.split()[1])
        except OSError:
            continue
    return total_kb / 1024.0


def measure(node: Any, executor: Any, count: int, folder: Path) -> dict[str, Any]:
    """Run the generated launch with `count` arms and return its numbers."""
    arms = arms_on_grid(count)
    path = folder / f"arms_{count}.launch.py"
    path.write_text(LAUNCH.format(arms=arms))
    env = dict(os.environ, AR4SIM_RTF="0")
    start = time.perf_counter()
    proc = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "launch", str(path)],
        env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
    )
    try:
        namespaces = [ns for ns, _, _ in arms]
        try:
            ready = wait_until_ready(node, executor, proc, namespaces, timeout_s=READY_TIMEOUT_S)
        except NotReadyError as exc:
            # Reported, not raised: the other counts still measure.
            return {"arms": count, "rtf": None, "rss_mb": round(rss_mb(proc.pid), 1),
                    "ready_s": None, "error": str(exc)}
        send_trajectories(node, namespaces)
        time.sleep(0.5)  # let every controller take its trajectory before the window opens
        first, t0 = one_message(node, executor, "rosgraph_msgs/msg/Clock", "/clock")
        time.sleep(WINDOW_S)
        last, t1 = one_message(node, executor, "rosgraph_msgs/msg/Clock", "/clock")
        memory = rss_mb(proc.pid)
        for ns in (namespaces[0], namespaces[-1]):
            states, _ = one_message(node, executor, "sensor_msgs/msg/JointState",
                                    f"{ns}/joint_states")
            speed = max(abs(float(v)) for v in states.velocity)
            assert speed > 1e-3, f"{ns} is not following its trajectory (speed {speed})"
    finally:
        stop(proc)
    rtf = (sim_seconds(last) - sim_seconds(first)) / (t1 - t0)
    return {
        "arms": count,
        "rtf": round(rtf, 2),
        "rss_mb": round(memory, 1),
        "ready_s": round(ready - start, 2),
        "wall_ms_per_sim_s_per_arm": round(1000.0 / (rtf * count), 2),
    }


def main() -> None:
    isolate_graph()
    from ar4sim.graph import Context, Node, SingleThreadedExecutor

    results = []
    with tempfile.TemporaryDirectory(prefix="ar4sim-scale-bench-") as folder:
        os.environ["AR4SIM_LOG_DIR"] = str(Path(folder) / "log")
        context = Context()
        try:
            node = Node(context, "scale_bench")
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            for count in COUNTS:
                results.append(measure(node, executor, count, Path(folder)))
            executor.shutdown()
        finally:
            context.close()
    print(json.dumps({"scale": results, "window_s": WINDOW_S}))


if __name__ == "__main__":
    main()
