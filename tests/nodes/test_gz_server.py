"""gz_server, create and parameter_bridge as executables, the way the seed's launch runs them."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from typing import Any

import pytest

from ar4sim.description.xacro import process_xacro
from ar4sim.graph import Context, Node, SingleThreadedExecutor, qos_profile_latched
from ar4sim.nodes.registry import RunContext
from ar4sim.nodes.ros_gz_bridge import parameter_bridge
from ar4sim.nodes.ros_gz_sim import create, gz_server


@pytest.fixture
def context() -> Iterator[Context]:
    ctx = Context()
    yield ctx
    ctx.close()


def _share(package: str) -> Any:
    from ar4sim.packages.index import get_package_share_directory

    return get_package_share_directory(package)


def _thread(target: Any, run: RunContext, codes: list[int]) -> threading.Thread:
    thread = threading.Thread(target=lambda: codes.append(target(run)), daemon=True)
    thread.start()
    return thread


def test_seed_world_server_spawn_and_joint_states(context: Context) -> None:
    from ar4sim.nodes.controller_manager import spawner

    world_file = str(_share("annin_ar4_gazebo") / "worlds" / "empty.world")
    server_run = RunContext(argv=["-r", "-v", "4", world_file], graph=context)
    server_codes: list[int] = []
    server = _thread(gz_server.main, server_run, server_codes)
    probe = Node(context, "probe")
    try:
        controllers = str(_share("annin_ar4_driver") / "config" / "controllers.yaml")
        urdf = process_xacro(
            _share("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
            {"ar_model": "mk3", "namespace": "/left", "simulation_controllers": controllers})
        pub = probe.create_publisher("std_msgs/msg/String", "/left/robot_description",
                                     qos_profile_latched)
        pub.publish(context.store.new("std_msgs/msg/String", data=urdf))
        spawned = create.main(RunContext(
            argv=[], graph=context,
            named_args={"name": "/left_arm", "topic": "/left/robot_description", "x": "-0.5",
                        "y": "0", "z": "0"}))
        assert spawned == 0
        assert spawner.main(RunContext(
            argv=["joint_state_broadcaster", "-c", "/left/controller_manager"],
            graph=context)) == 0
        states: list[Any] = []
        clock: list[Any] = []
        probe.create_subscription("sensor_msgs/msg/JointState", "/left/joint_states",
                                  states.append, 10)
        probe.create_subscription("rosgraph_msgs/msg/Clock", "/clock", clock.append, 10)
        executor = SingleThreadedExecutor()
        executor.add_node(probe)
        deadline = time.monotonic() + 10
        while (len(states) < 5 or not clock) and time.monotonic() < deadline:
            executor.spin_once(timeout_s=0.05)
        executor.shutdown()
        assert len(states) >= 5
        last = states[-1]
        assert sorted(last.name) == sorted(
            [f"joint_{i}" for i in range(1, 7)] + ["gripper_jaw1_joint", "gripper_jaw2_joint"])
        assert max(abs(v) for v in last.position) < 1e-6  # the arm stays put
        # Joint states carry simulated time, the time /clock tells.
        stamp = last.header.stamp.sec + last.header.stamp.nanosec * 1e-9
        assert 0 < stamp < clock[-1].clock.sec + clock[-1].clock.nanosec * 1e-9 + 1.0
    finally:
        server_run.shutdown.set()
        server.join(timeout=10)
    assert server_codes == [0]


def test_gz_server_refuses_bad_arguments_and_bad_worlds(
    context: Context, tmp_path: Any, caplog: pytest.LogCaptureFixture
) -> None:
    assert gz_server.main(RunContext(argv=["-g"], graph=context)) == 2
    assert gz_server.main(RunContext(argv=["/no/such.world"], graph=context)) == 2
    bad = tmp_path / "bad.world"
    bad.write_text("<sdf version='1.6'>\n<world name='w'>\n<physics>\n</world></sdf>\n")
    with caplog.at_level("ERROR"):
        assert gz_server.main(RunContext(argv=["-r", str(bad)], graph=context)) == 1
    assert f"{bad}:4: not well-formed XML" in caplog.text


def test_parameter_bridge_runs_for_the_seeds_spec_and_refuses_bad_ones(
    context: Context,
) -> None:
    assert parameter_bridge.main(RunContext(argv=["/clock"], graph=context)) == 2
    run = RunContext(argv=[], graph=context,
                     named_args={"arguments": "/clock@rosgraph_msgs/msg/Clock[ignition.msgs.Clock"})
    codes: list[int] = []
    thread = _thread(parameter_bridge.main, run, codes)
    time.sleep(0.3)
    assert thread.is_alive()
    run.shutdown.set()
    thread.join(timeout=5)
    assert codes == [0]


def test_a_second_world_on_the_domain_is_warned_about_at_once(
    context: Context, caplog: pytest.LogCaptureFixture
) -> None:
    from ar4sim.viewer.remote_world import world_names

    caplog.set_level("WARNING")
    first = RunContext(argv=["-r"], graph=context)
    codes: list[int] = []
    threads = [_thread(gz_server.main, first, codes)]
    second_context = Context()
    second = RunContext(argv=["-r"], graph=second_context)
    try:
        deadline = time.monotonic() + 20
        while world_names(context) != ["empty"]:
            assert time.monotonic() < deadline, "the first world never served its scene"
            time.sleep(0.05)
        assert not [r for r in caplog.records if "already running" in r.getMessage()]
        started = time.monotonic()
        threads.append(_thread(gz_server.main, second, codes))
        while not [r for r in caplog.records if "already running" in r.getMessage()]:
            assert time.monotonic() - started < 5, "no warning about the first world"
            time.sleep(0.02)
        message = next(
            r.getMessage() for r in caplog.records if "already running" in r.getMessage()
        )
        domain = context.domain_id
        assert f"ROS_DOMAIN_ID={domain}: empty (this one's name too" in message, message
        assert "Stop the first" in message and "ROS_DOMAIN_ID=" in message.split("e.g.")[1]
    finally:
        first.shutdown.set()
        second.shutdown.set()
        for thread in threads:
            thread.join(20)
        second_context.close()
    assert codes == [0, 0]
