"""Real-time factor of the system a user runs, against raw mj_step of the same model.

Full: the shipped `ar4sim launch annin_ar4_multi_arm gazebo.launch.py` with AR4SIM_RTF=0 (the
launch machinery and every node it starts: world server, robot state publishers, controller
managers with their spawner-loaded broadcaster, trajectory and gripper controllers, the /clock
bridge), on a graph of its own (a free loopback port, a random ROS domain). A client in another
process (`arm_client.py`) keeps both arms following trajectories through their
follow_joint_trajectory actions and subscribes to /left/joint_states and /right/tf. The bench
measures /clock against wall time while the world runs, from /clock messages it receives.
Raw: `mj_step` alone, in the bench's process, on a fresh state of the world's compiled model
(fetched from its scene service). The two take turns: the world is paused (its control
service) while raw stepping runs, so that each has the machine to itself, and the rounds
alternate so that a change of machine load (the machine is shared) hits both alike.

Beside it, `world_only_ratio`: the world with its controller managers stepped in this process,
no launch, no nodes, no client: what the graph and the nodes cost shows as the gap between the
two ratios. Prints one JSON line: full_rtf, raw_rtf, ratio (goals: full_rtf >= 20,
ratio >= 0.5), world_only_ratio, no_client_rtf and no_client_ratio (the same launch measured
before the client starts: arms standing, nothing sent to another process but /clock), rounds_rtf
(each round's full factor), client (what the client did and received).
"""

from __future__ import annotations

import json
import math
import os
import statistics
import tempfile
import threading
import time
from typing import Any

import mujoco

from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint
from ar4sim.description.xacro import process_xacro
from ar4sim.graph import Context
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.pose import Pose
from ar4sim.sim.ros2_control_plugin import RobotControl, attach_controller_manager, find_plugin
from ar4sim.sim.world import HookStage, World
from startup import isolate_graph  # siblings; `python bench/rtf.py` puts bench/ first
from system_rig import ArmClient, ClockWatch, Launch, span

SIM_SECONDS = float(os.environ.get("BENCH_SIM_SECONDS", "10"))
ROUNDS = 5
WINDOW_S = float(os.environ.get("BENCH_WINDOW_S", "3"))
"""Wall time the world runs in each round of the full measurement."""
RAW_STEPS = 3000
"""Raw mj_step calls before and after each round."""
READY_TIMEOUT_S = 90.0
CONTROLLERS = ("joint_state_broadcaster", "joint_trajectory_controller", "gripper_controller")
JOINTS = [f"joint_{i}" for i in range(1, 7)]


def build_world(world_file: tuple[str, str] = ("annin_ar4_gazebo", "empty.world"),
                xacro_args: dict[str, str] | None = None) -> tuple[World, list[RobotControl]]:
    """Return the two arms' world (package, file) with their managers, controllers active."""
    share = get_package_share_directory
    controllers = str(share("annin_ar4_driver") / "config" / "controllers.yaml")
    world = World.from_file(share(world_file[0]) / "worlds" / world_file[1],
                            environ={"AR4SIM_RTF": "0"})
    robots = []
    for namespace, x in (("/left", -0.5), ("/right", 0.5)):
        urdf = process_xacro(
            share("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
            {"ar_model": "mk3", "namespace": namespace, "simulation_controllers": controllers,
             **(xacro_args or {})},
        )
        model = world.spawn_urdf(f"{namespace}_arm", urdf, Pose((x, 0.0, 0.0)))
        config = find_plugin(urdf)
        assert config is not None
        robot = attach_controller_manager(world, model, urdf, config)
        for name in CONTROLLERS:
            robot.manager.load_controller(name)
            robot.manager.configure_controller(name)
        result = robot.manager.switch_controllers(list(CONTROLLERS), [], 2)
        assert result.ok, result.message
        robots.append(robot)
    return world, robots


def send_trajectory(robot: RobotControl, sign: float, now_s: float) -> None:
    jtc = robot.manager.get("joint_trajectory_controller").controller
    points = []
    for k in range(1, 5):
        q = [sign * 0.4 * math.sin(k * math.pi / 8) for _ in JOINTS]
        points.append(TrajectoryPoint(q, time_from_start_s=0.5 * k))
    why = jtc.submit_trajectory(JointTrajectory(JOINTS, points), now_s)  # type: ignore[attr-defined]
    assert why is None, why


def raw_steps(model: mujoco.MjModel, count: int) -> float:
    """Return the wall time of `count` bare mj_step calls on a fresh state of `model`."""
    data = mujoco.MjData(model)
    start = time.perf_counter()
    for _ in range(count):
        mujoco.mj_step(model, data)
    return time.perf_counter() - start


def world_only_ratio(context: Context) -> float:
    """Return full / raw for the world and its managers stepped here (no launch, no nodes)."""
    from ar4sim.sim.world_server import WorldServer

    world, robots = build_world()
    server = WorldServer(context, world)
    try:
        full_wall, raw_wall, steps = race(world, robots)
    finally:
        server.close()
    return raw_wall / full_wall


def race(world: World, robots: list[RobotControl]) -> tuple[float, float, int]:
    """Return the wall times of the full run and of raw stepping, and the steps each took.

    The run is cut into ROUNDS of equal simulated time; each round of the full run sits
    between two half rounds of raw stepping, so that a change of machine load (the machine is
    shared) hits both alike.
    """
    steps = round(SIM_SECONDS / world.step_size_s)
    period = round(2.0 / world.step_size_s)  # each trajectory lasts 2 s, then the next one goes
    flip = [1.0]
    period_ns, last_ns = period * world.step_ns, steps * world.step_ns
    round_steps = [steps * (k + 1) // ROUNDS - steps * k // ROUNDS for k in range(ROUNDS)]
    stop = [threading.Event()]
    end_ns = [0]

    def send_all(now_s: float) -> None:
        for i, robot in enumerate(robots):
            send_trajectory(robot, flip[0] if i == 0 else -flip[0], now_s)
        flip[0] = -flip[0]

    def harness(w: World) -> None:
        # One hook for the bench's own work, so that its cost to the full run stays small:
        # start the next trajectories on time, end the round once it is long enough.
        now_ns = w.time_ns
        if now_ns % period_ns == 0 and now_ns < last_ns:
            send_all(w.time_s)
        if now_ns >= end_ns[0]:
            stop[0].set()
            w.pause()  # the batch in flight ends here

    def harness_due() -> int:
        # The next trajectory start or the end of the round, whichever comes first.
        now_ns = world.time_ns
        return min(end_ns[0], (now_ns // period_ns + 1) * period_ns)

    send_all(world.time_s)
    world.add_hook(HookStage.AFTER_STEP, harness, "bench trajectories and end",
                   next_due_ns=harness_due)
    model = world.model
    full_wall = raw_wall = 0.0
    for count in round_steps:
        raw_wall += raw_steps(model, count // 2)
        end_ns[0] += count * world.step_ns
        stop[0] = threading.Event()
        world.unpause()
        start = time.perf_counter()
        world.run(stop[0])  # the world server's own loop
        full_wall += time.perf_counter() - start
        raw_wall += raw_steps(model, count - count // 2)
    moved = max(abs(float(v)) for v in world.data.qpos)
    assert moved > 0.05, "the arms did not follow their trajectories"
    assert world.time_ns == steps * world.step_ns

    return full_wall, raw_wall, steps


def control(node: Any, client: Any, pause: bool) -> None:
    """Pause or run the world through its control service."""
    request = client.new_request()
    request.world_control.pause = pause
    response = client.call(request, timeout_s=10.0)
    assert response.success, "the world refused its control request"


def against_raw(
    node: Any, controls: Any, clock: ClockWatch, rounds_wanted: int = ROUNDS
) -> dict[str, Any]:
    """Alternate windows of the running world with raw mj_step; return the factors."""
    from ar4sim.viewer.remote_world import RemoteWorld

    world = RemoteWorld(node, "default")
    world.refresh()
    model = world.model
    step_s = float(model.opt.timestep)
    full_sim = full_wall = raw_wall = 0.0
    raw_count = 0
    rounds = []
    for _ in range(rounds_wanted):
        control(node, controls, pause=True)
        raw_wall += raw_steps(model, RAW_STEPS)
        raw_count += RAW_STEPS
        clock.take()
        control(node, controls, pause=False)
        time.sleep(WINDOW_S)
        samples = clock.take()
        control(node, controls, pause=True)
        # From the first /clock of the window to the last: the world running, all of it.
        sim_s, wall_s = span(samples)
        rounds.append(sim_s / wall_s)
        full_sim += sim_s
        full_wall += wall_s
        raw_wall += raw_steps(model, RAW_STEPS)
        raw_count += RAW_STEPS
    full_rtf, raw_rtf = full_sim / full_wall, raw_count * step_s / raw_wall
    return {"full_rtf": round(full_rtf, 2), "raw_rtf": round(raw_rtf, 2),
            "ratio": round(full_rtf / raw_rtf, 3), "rounds_rtf": [round(r, 2) for r in rounds],
            "median_round_rtf": round(statistics.median(rounds), 2)}


def full_system(context: Context) -> dict[str, Any]:
    """Measure the shipped launch with a client in another process (see the module doc)."""
    from ar4sim.graph import MultiThreadedExecutor, Node

    node = Node(context, "rtf_bench")
    clock = ClockWatch(node)
    controls = node.create_client("ros_gz_interfaces/srv/ControlWorld", "/world/default/control")
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(node)
    threading.Thread(target=executor.spin, daemon=True).start()
    try:
        with Launch(["annin_ar4_multi_arm", "gazebo.launch.py"]) as launch:
            launch.wait_ready(READY_TIMEOUT_S)
            # The same launch before any client: the arms stand, nothing leaves the process
            # but /clock to this bench. What the client costs is the gap to the full figure.
            idle = against_raw(node, controls, clock, rounds_wanted=2)
            with ArmClient(["/left", "/right"], states=["/left"], tf=["/right"]) as client:
                client.wait_ready(READY_TIMEOUT_S)
                result = against_raw(node, controls, clock)
                result["client"] = client.finish()
        result["no_client_rtf"], result["no_client_ratio"] = idle["full_rtf"], idle["ratio"]
        return result
    finally:
        executor.shutdown()


def main() -> None:
    isolate_graph()
    logs = tempfile.TemporaryDirectory(prefix="ar4sim-rtf-bench-")
    os.environ["AR4SIM_LOG_DIR"] = logs.name
    context = Context()
    try:
        result = full_system(context)
        result["world_only_ratio"] = round(world_only_ratio(context), 3)
    finally:
        context.close()
        logs.cleanup()
    print(json.dumps(result))


if __name__ == "__main__":
    main()
