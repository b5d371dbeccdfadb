"""What one simulated second of the dual-arm system costs, piece by piece, in this process.

The reduced figures behind `rtf.py`'s real one, each timed alone (median of 5 repetitions) on
the shipped models and messages, so that `docs/performance.md` can say where the time goes:

- `mj_step_us`: one physics step of the two-arm world (1 ms of simulated time);
- `world_step_us`: one step of the world with both controller managers attached and both arms
  following trajectories (physics, hooks, read → update → write), no nodes;
- `cycle_us`: one read → update → write cycle of one arm's manager (broadcaster, trajectory
  and gripper controllers), inside those steps (60 per arm per simulated second);
- `joint_state_new_us`, `tf_message_new_us`, `clock_new_us`: building a /joint_states message
  (8 joints), one robot_state_publisher /tf message (8 transforms), a /clock message;
- `joint_state_cdr_us`: serialising that joint state for another process;
- `transforms_us`: robot_state_publisher's transforms of one arm from a joint state;
- `deliver_local_us`: publishing the joint state to one subscription in this process and its
  callback running in that subscription's executor thread (the round trip).
Prints one JSON line with these, and `per_sim_second_ms`: the same pieces scaled to one
simulated second of two arms at the rates the shipped launch runs them.
"""

from __future__ import annotations

import json
import statistics
import threading
import time
from collections.abc import Callable
from typing import Any

import mujoco

import rtf
from startup import isolate_graph

REPEATS = 5


def timed(action: Callable[[], Any], count: int) -> float:
    """Return the median over REPEATS of the microseconds one call of `action` takes."""
    runs = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(count):
            action()
        runs.append((time.perf_counter() - start) / count * 1e6)
    return statistics.median(runs)


def world_costs() -> dict[str, float]:
    """Time the physics alone, the world with its managers, and one manager's cycle."""
    world, robots = rtf.build_world()
    model = world.model
    data = mujoco.MjData(model)
    out = {"mj_step_us": timed(lambda: mujoco.mj_step(model, data), 2000)}
    for sign, robot in zip((1.0, -1.0), robots, strict=True):
        rtf.send_trajectory(robot, sign, world.time_s)
    # In runs of 32, as the world's own loop takes them unpaced.
    out["world_step_us"] = timed(lambda: world.step(32), 60) / 32
    manager = robots[0].manager
    cycles: list[float] = []
    original = manager.cycle

    def measured(time_s: float, period_s: float) -> Any:
        start = time.perf_counter()
        try:
            return original(time_s, period_s)
        finally:
            cycles.append((time.perf_counter() - start) * 1e6)

    # The control loop calls the bound method it was given: time that one call.
    robots[0].loop._cycle = measured
    world.step(3000)
    out["cycle_us"] = statistics.median(cycles)
    return out


def message_costs() -> dict[str, float]:
    """Time building and serialising the messages the hot paths build."""
    from ar4sim.description.urdf import parse_urdf
    from ar4sim.description.xacro import process_xacro
    from ar4sim.msgs import default_store
    from ar4sim.nodes.robot_state_publisher.node import tf_message
    from ar4sim.nodes.robot_state_publisher.transforms import JointTransforms
    from ar4sim.packages.index import get_package_share_directory

    store = default_store()
    urdf = process_xacro(
        get_package_share_directory("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
        {"ar_model": "mk3", "namespace": "/left", "simulation_controllers": "unused.yaml"},
    )
    transforms = JointTransforms(parse_urdf(urdf, "<bench>"))
    names = [*rtf.JOINTS, "gripper_jaw1_joint", "gripper_jaw2_joint"]
    values = [0.1] * len(names)
    stamp = store.new("builtin_interfaces/msg/Time", sec=1, nanosec=5)

    def joint_state() -> Any:
        header = store.new("std_msgs/msg/Header", stamp=stamp)
        return store.new("sensor_msgs/msg/JointState", header=header, name=list(names),
                         position=list(values), velocity=list(values), effort=list(values))

    moving = transforms.moving_transforms(dict(zip(names, values, strict=True)))

    def tf() -> Any:
        return tf_message(store, moving, stamp)

    msg = joint_state()
    by_name = dict(zip(names, values, strict=True))
    return {
        "joint_state_new_us": timed(joint_state, 2000),
        "tf_message_new_us": timed(tf, 500),
        "clock_new_us": timed(lambda: store.new("rosgraph_msgs/msg/Clock", clock=stamp), 5000),
        "joint_state_cdr_us": timed(lambda: store.serialize(msg, "sensor_msgs/msg/JointState"),
                                    2000),
        "transforms_us": timed(lambda: transforms.moving_transforms(by_name), 1000),
    }


def delivery_cost() -> float:
    """Return the microseconds of one local publish → callback in another thread, round trip."""
    from ar4sim.graph import Context, Node, SingleThreadedExecutor
    from ar4sim.graph.qos import qos_profile_sensor_data

    context = Context()
    try:
        node = Node(context, "costs_bench")
        store = context.store
        got = threading.Event()
        node.create_subscription("sensor_msgs/msg/JointState", "/costs/joint_states",
                                 lambda _m: got.set(), qos_profile_sensor_data)
        publisher = node.create_publisher("sensor_msgs/msg/JointState", "/costs/joint_states",
                                          qos_profile_sensor_data)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, daemon=True)
        spinner.start()
        msg = store.new("sensor_msgs/msg/JointState", name=["a"], position=[0.0])

        def round_trip() -> None:
            got.clear()
            publisher.publish(msg)
            got.wait(1.0)

        cost = timed(round_trip, 500)
        executor.shutdown()
        return cost
    finally:
        context.close()


def main() -> None:
    isolate_graph()
    out: dict[str, Any] = {**world_costs(), **message_costs(),
                           "deliver_local_us": delivery_cost()}
    # One simulated second of two arms at the shipped rates: 1000 steps, 60 cycles per arm,
    # 60 joint states per arm (each to robot_state_publisher here and to a client elsewhere),
    # robot_state_publisher's /tf at 20 Hz per arm.
    arms, rate_hz, tf_hz = 2, 60, 20
    out["per_sim_second_ms"] = {
        "physics": round(1000 * out["mj_step_us"] / 1000, 2),
        "world_with_managers": round(1000 * out["world_step_us"] / 1000, 2),
        "manager_cycles": round(arms * rate_hz * out["cycle_us"] / 1000, 2),
        "joint_states": round(arms * rate_hz * (out["joint_state_new_us"]
                                                + out["deliver_local_us"]) / 1000, 2),
        "joint_states_to_another_process": round(arms * rate_hz * out["joint_state_cdr_us"]
                                                 / 1000, 2),
        "tf": round(arms * tf_hz * (out["transforms_us"] + out["tf_message_new_us"]) / 1000, 2),
    }
    print(json.dumps({k: round(v, 2) if isinstance(v, float) else v for k, v in out.items()}))


if __name__ == "__main__":
    main()
