"""Two AR4 arms spawned into the shipped empty world stay put and follow their hardware."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.control.hardware.component_parser import parse_control_resources, parse_joint_limits
from ar4sim.control.interfaces import CommandInterface, StateInterface
from ar4sim.control.return_type import CallbackReturn
from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.errors import SpawnError
from ar4sim.sim.hardware import MujocoSystem, sim_hardware
from ar4sim.sim.pose import Pose
from ar4sim.sim.world import World


@pytest.fixture(scope="module")
def ar4_urdf() -> str:
    path = get_package_share_directory("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro"
    return process_xacro(path, {"ar_model": "mk3", "namespace": "/left",
                                "simulation_controllers": "controllers.yaml"})


def _empty_world() -> World:
    path = get_package_share_directory("annin_ar4_gazebo") / "worlds" / "empty.world"
    return World.from_file(path, environ={})


def _hardware(world: World, urdf: str, prefix: str) -> list[MujocoSystem]:
    systems = []
    for info in parse_control_resources(urdf):
        system = sim_hardware(world, parse_joint_limits(urdf), prefix)[info.plugin_name]()
        assert isinstance(system, MujocoSystem)
        assert system.on_init(info) is CallbackReturn.SUCCESS
        assert system.on_configure() is CallbackReturn.SUCCESS, system.last_error
        assert system.on_activate() is CallbackReturn.SUCCESS
        systems.append(system)
    return systems


def test_two_spawned_arms_stay_put_without_commands(ar4_urdf: str) -> None:
    world = _empty_world()
    world.spawn_urdf("/left_arm", ar4_urdf, Pose((-0.5, 0.0, 0.0)))
    world.spawn_urdf("/right_arm", ar4_urdf, Pose((0.5, 0.0, 0.0)))
    assert [m.name for m in world.models] == ["/left_arm", "/right_arm"]
    status = world.step(2000)
    assert status.ok, status.errors
    np.testing.assert_allclose(world.data.qpos, 0.0, atol=1e-6)
    assert world.model_pose("/left_arm").position == pytest.approx((-0.5, 0.0, 0.0))
    assert world.model_pose("/right_arm").position == pytest.approx((0.5, 0.0, 0.0))
    with pytest.raises(SpawnError, match="already in world 'default'"):
        world.spawn_urdf("/left_arm", ar4_urdf, Pose())


def test_spawning_the_second_arm_keeps_the_first_arm_moving(ar4_urdf: str) -> None:
    world = _empty_world()
    world.spawn_urdf("/left_arm", ar4_urdf, Pose((-0.5, 0.0, 0.0)))
    left = _hardware(world, ar4_urdf, "left_arm/")
    commands = {h.name: h for s in left for h in s.export_command_interfaces()}
    states = {h.name: h for s in left for h in s.export_state_interfaces()}

    def cycle(count: int) -> None:
        for _ in range(count):
            for s in left:
                s.read(world.time_s, 1 / 60)
                s.write(world.time_s, 1 / 60)
            assert world.step(17).ok

    commands["joint_2/position"].set_value(0.4)
    commands["gripper_jaw1_joint/position"].set_value(0.012)
    cycle(10)
    q_before = world.data.qpos.copy()
    assert 0.0 < q_before[1] < 0.4
    world.spawn_urdf("/right_arm", ar4_urdf, Pose((0.5, 0.0, 0.0)))
    np.testing.assert_array_equal(world.data.qpos[:8], q_before)
    cycle(120)
    _read(left, world)
    assert states["joint_2/position"].get_value() == pytest.approx(0.4, abs=1e-3)
    assert states["gripper_jaw1_joint/position"].get_value() == pytest.approx(0.012, abs=1e-4)
    # The mimic jaw follows through the model's constraint.
    assert states["gripper_jaw2_joint/position"].get_value() == pytest.approx(0.012, abs=1e-4)
    np.testing.assert_allclose(world.data.qpos[8:], 0.0, atol=1e-6)  # the right arm is untouched


def test_position_command_outside_min_max_is_clamped(ar4_urdf: str) -> None:
    world = _empty_world()
    world.spawn_urdf("arm", ar4_urdf, Pose())
    systems = _hardware(world, ar4_urdf, "arm/")
    commands: dict[str, CommandInterface] = {
        h.name: h for s in systems for h in s.export_command_interfaces()}
    states: dict[str, StateInterface] = {
        h.name: h for s in systems for h in s.export_state_interfaces()}
    commands["joint_3/position"].set_value(3.0)  # mk3 joint_3 max: 52° = 0.9076 rad
    for _ in range(200):
        for s in systems:
            s.write(world.time_s, 1 / 60)
        world.step(17)
    _read(systems, world)
    assert states["joint_3/position"].get_value() == pytest.approx(0.9076, abs=2e-3)


def _read(systems: list[MujocoSystem], world: World) -> None:
    for s in systems:
        s.read(world.time_s, 0.0)


def test_servo_moves_no_faster_than_the_urdf_velocity_limit(ar4_urdf: str) -> None:
    world = _empty_world()
    world.spawn_urdf("arm", ar4_urdf, Pose())
    systems = _hardware(world, ar4_urdf, "arm/")
    commands = {h.name: h for s in systems for h in s.export_command_interfaces()}
    states = {h.name: h for s in systems for h in s.export_state_interfaces()}
    commands["joint_1/position"].set_value(2.5)
    fastest = 0.0
    for _ in range(200):
        for s in systems:
            s.write(world.time_s, 1 / 60)
        world.step(17)
        _read(systems, world)
        fastest = max(fastest, abs(states["joint_1/velocity"].get_value()))
    assert fastest == pytest.approx(1.0472, abs=1e-4)  # reached, never exceeded
    assert states["joint_1/position"].get_value() == pytest.approx(2.5, abs=1e-4)


def test_a_spawned_arm_can_be_moved_keeping_its_joints(ar4_urdf: str) -> None:
    world = _empty_world()
    world.spawn_urdf("/left_arm", ar4_urdf, Pose((-0.5, 0.0, 0.0)))
    world.data.qpos[1] = 0.3
    world.set_model_pose("/left_arm", Pose.from_xyz_rpy(0.0, 1.0, 0.2, 0.0, 0.0, 1.0))
    assert world.model_pose("/left_arm").position == pytest.approx((0.0, 1.0, 0.2))
    assert world.data.qpos[1] == pytest.approx(0.3)
