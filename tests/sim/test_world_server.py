"""The world server on the graph: /clock, world control, real-time factor, spawning by `create`."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest

from ar4sim.description.xacro import process_xacro
from ar4sim.graph import Context, Node, Parameter, SingleThreadedExecutor, qos_profile_latched
from ar4sim.nodes.registry import RunContext
from ar4sim.nodes.ros_gz_sim import create
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.pose import Pose
from ar4sim.sim.world import World
from ar4sim.sim.world_server import WorldServer, control_service, create_service


@pytest.fixture
def context() -> Iterator[Context]:
    ctx = Context()
    yield ctx
    ctx.close()


@pytest.fixture
def server(context: Context) -> Iterator[WorldServer]:
    world = World.from_file(
        get_package_share_directory("annin_ar4_gazebo") / "worlds" / "empty.world", environ={})
    srv = WorldServer(context, world)
    executor = SingleThreadedExecutor()
    executor.add_node(srv.node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    srv.start(paused=True)
    yield srv
    srv.close()
    executor.shutdown()
    spinner.join(timeout=5)


def _spin_until(node: Node, done: Callable[[], bool], timeout_s: float = 5.0) -> bool:
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + timeout_s
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_s=0.05)
    executor.shutdown()
    return done()


def _control(context: Context, node: Node, **fields: Any) -> bool:
    client = node.create_client("ros_gz_interfaces/srv/ControlWorld", control_service("default"))
    assert client.wait_for_service(5.0)
    request = context.store.new("ros_gz_interfaces/srv/ControlWorld_Request")
    for key, value in fields.items():
        if key == "reset_all":
            request.world_control.reset.all = value
        else:
            setattr(request.world_control, key, value)
    return bool(client.call(request, timeout_s=5.0).success)


def test_clock_and_world_control(context: Context, server: WorldServer) -> None:
    probe = Node(context, "probe")
    stamps: list[int] = []
    probe.create_subscription("rosgraph_msgs/msg/Clock", "/clock",
                              lambda m: stamps.append(m.clock.sec * 10**9 + m.clock.nanosec), 10)
    world = server.world
    # Started paused: only the first clock message (t = 0) comes.
    assert _spin_until(probe, lambda: bool(stamps))
    assert world.time_ns == 0
    assert _control(context, probe, multi_step=250)
    assert world.time_ns == 250_000_000 and world.paused
    assert _spin_until(probe, lambda: stamps[-1] == 250_000_000)
    assert _control(context, probe, pause=False)
    assert _spin_until(probe, lambda: stamps[-1] > 400_000_000)
    assert stamps == sorted(stamps)
    assert _control(context, probe, pause=True)
    held = world.time_ns
    time.sleep(0.1)
    assert world.time_ns == held
    assert _control(context, probe, reset_all=True, pause=True)
    assert world.time_ns == 0


def test_real_time_factor_is_a_parameter(context: Context, server: WorldServer) -> None:
    results = server.node.set_parameters([Parameter("real_time_factor", 0.0)])
    assert results[0].successful
    assert server.world.real_time_factor == 0.0
    refused = server.node.set_parameters([Parameter("real_time_factor", -1.0)])
    assert not refused[0].successful and ">= 0" in refused[0].reason
    assert server.world.real_time_factor == 0.0


def _ar4(namespace: str) -> str:
    controllers = get_package_share_directory("annin_ar4_driver") / "config" / "controllers.yaml"
    return process_xacro(
        get_package_share_directory("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
        {"ar_model": "mk3", "namespace": namespace, "simulation_controllers": str(controllers)})


def test_create_spawns_two_arms_from_their_description_topics(
    context: Context, server: WorldServer
) -> None:
    publisher_node = Node(context, "descriptions")
    for namespace in ("/left", "/right"):
        pub = publisher_node.create_publisher(
            "std_msgs/msg/String", f"{namespace}/robot_description", qos_profile_latched)
        pub.publish(context.store.new("std_msgs/msg/String", data=_ar4(namespace)))
    codes: dict[str, int] = {}

    def run_create(namespace: str, x: str) -> None:
        run = RunContext(argv=["-name", f"{namespace}_arm", "-topic",
                               f"{namespace}/robot_description", "-x", x, "-y", "0", "-z", "0"],
                         graph=context)
        codes[namespace] = create.main(run)

    threads = [threading.Thread(target=run_create, args=a)
               for a in (("/left", "-0.5"), ("/right", "0.5"))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=30)
    assert codes == {"/left": 0, "/right": 0}
    world = server.world
    assert sorted(m.name for m in world.models) == ["/left_arm", "/right_arm"]
    assert world.model_pose("/left_arm").position == pytest.approx((-0.5, 0.0, 0.0))
    assert sorted(r.node_name for r in server.robots) == [
        "/left/controller_manager", "/right/controller_manager"]
    assert create_service(world.name) == "/world/default/create"
    world.step(1000)
    np.testing.assert_allclose(world.data.qpos, 0.0, atol=1e-6)  # both arms stay put
    assert all(r.loop.cycles == 60 for r in server.robots)


def test_create_without_a_world_server_and_bad_models_fail_cleanly(
    context: Context, server: WorldServer
) -> None:
    run = RunContext(argv=["-name", "blob", "-string", "<robot name='blob'><oops></robot>"],
                     graph=context)
    assert create.main(run) == 1
    assert create.main(RunContext(argv=["-name", "x"], graph=context)) == 2
    assert server.world.models == []


BOX = """<sdf version="1.6"><model name="crate"><link name="l"><inertial><mass>1</mass>
<inertia><ixx>0.01</ixx><iyy>0.01</iyy><izz>0.01</izz></inertia></inertial>
<collision name="c"><geometry><box><size>0.1 0.1 0.1</size></box></geometry></collision>
</link></model></sdf>"""


def test_create_from_an_sdf_file_with_renaming(
    context: Context, server: WorldServer, tmp_path: Any
) -> None:
    path = tmp_path / "crate.sdf"
    path.write_text(BOX)
    argv = ["-file", str(path), "-x", "1", "-z", "0.5", "-Y", "1.5707963267948966"]
    assert create.main(RunContext(argv=argv, graph=context)) == 0
    # The same name again is refused, unless renaming is allowed.
    assert create.main(RunContext(argv=argv, graph=context)) == 1
    assert create.main(RunContext(argv=[*argv, "-allow_renaming", "true"], graph=context)) == 0
    world = server.world
    assert [m.name for m in world.models] == ["crate", "crate_1"]
    pose = world.model_pose("crate")
    assert pose.position == pytest.approx((1.0, 0.0, 0.5))
    assert pose.quaternion == pytest.approx((2 ** -0.5, 0.0, 0.0, 2 ** -0.5))


def test_reset_puts_spawned_arms_back_and_restarts_their_loops(
    context: Context, server: WorldServer
) -> None:
    world = server.world
    server.spawn(text=_ar4("/left"), name="/left_arm")
    robot = server.robots[0]
    world.data.qpos[1] = 0.3  # as if the arm had moved
    world.step(500)
    assert robot.loop.cycles == 30
    probe = Node(context, "probe")
    assert _control(context, probe, reset_all=True, pause=True)
    assert world.time_ns == 0 and world.data.qpos[1] == 0.0
    world.step(1)
    assert robot.loop.cycles == 1


def test_run_to_sim_time_runs_then_pauses(context: Context, server: WorldServer) -> None:
    probe = Node(context, "probe")
    client = probe.create_client("ros_gz_interfaces/srv/ControlWorld", control_service("default"))
    assert client.wait_for_service(5.0)
    request = context.store.new("ros_gz_interfaces/srv/ControlWorld_Request")
    request.world_control.run_to_sim_time.nanosec = 300_000_000
    assert client.call(request, timeout_s=5.0).success
    world = server.world
    deadline = time.monotonic() + 5
    while not (world.paused and world.time_ns >= 300_000_000) and time.monotonic() < deadline:
        time.sleep(0.02)
    assert world.paused
    assert world.time_ns == 300_000_000


def test_remove_takes_an_arm_and_its_manager_out(context: Context, server: WorldServer) -> None:
    world = server.world
    server.spawn(text=_ar4("/left"), name="/left_arm")
    server.spawn(text=_ar4("/right"), name="/right_arm", pose=None)
    world.data.qpos[8 + 1] = 0.25  # the right arm's joint_2
    probe = Node(context, "probe")
    client = probe.create_client("ros_gz_interfaces/srv/DeleteEntity", "/world/default/remove")
    assert client.wait_for_service(5.0)
    request = context.store.new("ros_gz_interfaces/srv/DeleteEntity_Request")
    request.entity.name = "/left_arm"
    assert client.call(request, timeout_s=5.0).success
    assert [m.name for m in world.models] == ["/right_arm"]
    assert [r.node_name for r in server.robots] == ["/right/controller_manager"]
    assert world.data.qpos[1] == 0.25
    request.entity.name = "/nobody"
    assert not client.call(request, timeout_s=5.0).success
    world.step(100)
    assert server.robots[0].loop.cycles == 6


def test_run_to_sim_time_is_exact_when_unpaced(context: Context, server: WorldServer) -> None:
    server.world.set_real_time_factor(0.0)
    test_run_to_sim_time_runs_then_pauses(context, server)


def test_spawn_relative_to_another_model(context: Context, server: WorldServer) -> None:
    quarter_turn = Pose.from_xyz_rpy(1.0, 0.0, 0.0, 0.0, 0.0, 1.5707963267948966)
    server.spawn(text=BOX, name="base", pose=quarter_turn)
    probe = Node(context, "probe")
    client = probe.create_client("ros_gz_interfaces/srv/SpawnEntity", create_service("default"))
    assert client.wait_for_service(5.0)
    request = context.store.new("ros_gz_interfaces/srv/SpawnEntity_Request")
    factory = request.entity_factory
    factory.name, factory.sdf, factory.relative_to = "on_top", BOX, "base"
    factory.pose.position.x = 0.5
    factory.pose.orientation.w = 1.0
    assert client.call(request, timeout_s=5.0).success
    # 0.5 m along the base's x axis, which the base's yaw turned onto the world's y.
    assert server.world.model_pose("on_top").position == pytest.approx((1.0, 0.5, 0.0))
    factory.name, factory.relative_to, factory.sdf, factory.clone_name = "c", "", "", "base"
    assert not client.call(request, timeout_s=5.0).success


def test_set_pose_service_moves_a_model(context: Context, server: WorldServer) -> None:
    server.spawn(text=BOX, name="crate")
    probe = Node(context, "probe")
    client = probe.create_client("ros_gz_interfaces/srv/SetEntityPose", "/world/default/set_pose")
    assert client.wait_for_service(5.0)
    request = context.store.new("ros_gz_interfaces/srv/SetEntityPose_Request")
    request.entity.name = "crate"
    request.pose.position.y = 2.0
    request.pose.orientation.w = 1.0
    assert client.call(request, timeout_s=5.0).success
    assert server.world.model_pose("crate").position == pytest.approx((0.0, 2.0, 0.0))
    request.entity.name = "nothing"
    assert not client.call(request, timeout_s=5.0).success


def test_real_time_factor_from_the_command_line(context: Context) -> None:
    world = World.from_sdf_text("<sdf version='1.6'><world name='w'/></sdf>", environ={})
    srv = WorldServer(context, world, cli_args=["--ros-args", "-p", "real_time_factor:=4.0"])
    try:
        assert world.real_time_factor == 4.0
    finally:
        srv.close()
