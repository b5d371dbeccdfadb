"""Real-time factor of the dual-arm world: the full step vs raw mj_step of the same model.

Full: the shipped empty world served by the world server (/clock and model poses published on
a graph of its own: a free loopback port, a random ROS domain), two AR4 arms spawned from the
real xacro at x = ∓0.5 m, each with its controller manager (joint_state_broadcaster,
joint_trajectory_controller, gripper_controller) at 60 Hz on MuJoCo-backed hardware, both arms
following back-and-forth trajectories, the world run by its own loop, unpaced (AR4SIM_RTF=0).
Raw: `mj_step` alone on a fresh state of the same compiled model, for as many steps. The two
take turns in rounds, so that load from other work on the machine weighs on both. Prints one
JSON line: full_rtf, raw_rtf, ratio (goals: full_rtf >= 20, ratio >= 0.5).
"""

from __future__ import annotations

import json
import math
import os
import threading
import time

import mujoco

from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint
from ar4sim.description.xacro import process_xacro
from ar4sim.graph import Context
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.pose import Pose
from ar4sim.sim.ros2_control_plugin import RobotControl, attach_controller_manager, find_plugin
from ar4sim.sim.world import HookStage, World
from startup import isolate_graph  # a sibling script; `python bench/rtf.py` puts bench/ first

SIM_SECONDS = float(os.environ.get("BENCH_SIM_SECONDS", "10"))
ROUNDS = 5
CONTROLLERS = ("joint_state_broadcaster", "joint_trajectory_controller", "gripper_controller")
JOINTS = [f"joint_{i}" for i in range(1, 7)]


def build_world() -> tuple[World, list[RobotControl]]:
    share = get_package_share_directory
    controllers = str(share("annin_ar4_driver") / "config" / "controllers.yaml")
    world = World.from_file(share("annin_ar4_gazebo") / "worlds" / "empty.world",
                            environ={"AR4SIM_RTF": "0"})
    robots = []
    for namespace, x in (("/left", -0.5), ("/right", 0.5)):
        urdf = process_xacro(
            share("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
            {"ar_model": "mk3", "namespace": namespace, "simulation_controllers": controllers},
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


def main() -> None:
    isolate_graph()
    context = Context()
    try:
        measure(context)
    finally:
        context.close()


def measure(context: Context) -> None:
    from ar4sim.sim.world_server import WorldServer

    world, robots = build_world()
    server = WorldServer(context, world)
    try:
        full_wall, raw_wall, steps = race(world, robots)
    finally:
        server.close()
    sim_s = steps * world.step_size_s
    full_rtf, raw_rtf = sim_s / full_wall, sim_s / raw_wall
    print(json.dumps({"full_rtf": round(full_rtf, 2), "raw_rtf": round(raw_rtf, 2),
                      "ratio": round(full_rtf / raw_rtf, 3), "sim_seconds": sim_s,
                      "arms": len(robots)}))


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

    send_all(world.time_s)
    world.add_hook(HookStage.AFTER_STEP, harness, "bench trajectories and end")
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


if __name__ == "__main__":
    main()
