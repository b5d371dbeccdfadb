"""The MuJoCo-backed hardware exports what the URDF declares, honours limits, and mimics."""

from __future__ import annotations

import math

import pytest

from ar4sim.control.hardware.component_parser import parse_control_resources, parse_joint_limits
from ar4sim.control.interfaces import CommandInterface, StateInterface
from ar4sim.control.return_type import CallbackReturn, ReturnType
from ar4sim.sim.hardware import GAZEBO_SIM_SYSTEM, MujocoSystem, sim_hardware
from ar4sim.sim.world import HookStage, World

# A two-joint arm with a two-jaw gripper, as SDF for the world and as URDF for ros2_control.
ARM_SDF = """<model name="arm">
<link name="base"/><link name="l1"><inertial><mass>0.5</mass><inertia><ixx>0.001</ixx>
<iyy>0.001</iyy><izz>0.001</izz></inertia></inertial></link>
<link name="l2"><pose>0 0 0.2 0 0 0</pose><inertial><mass>0.3</mass><inertia><ixx>0.001</ixx>
<iyy>0.001</iyy><izz>0.001</izz></inertia></inertial></link>
<link name="jaw1"><pose>0 0 0.3 0 0 0</pose><inertial><mass>0.01</mass><inertia><ixx>1e-5</ixx>
<iyy>1e-5</iyy><izz>1e-5</izz></inertia></inertial></link>
<link name="jaw2"><pose>0 0 0.3 0 0 0</pose><inertial><mass>0.01</mass><inertia><ixx>1e-5</ixx>
<iyy>1e-5</iyy><izz>1e-5</izz></inertia></inertial></link>
<joint name="base_joint" type="fixed"><parent>world</parent><child>base</child></joint>
<joint name="joint_1" type="revolute"><parent>base</parent><child>l1</child>
  <axis><xyz>0 0 1</xyz></axis></joint>
<joint name="joint_2" type="revolute"><parent>l1</parent><child>l2</child>
  <axis><xyz>0 1 0</xyz></axis></joint>
<joint name="jaw1_joint" type="prismatic"><parent>l2</parent><child>jaw1</child>
  <axis><xyz>1 0 0</xyz></axis></joint>
<joint name="jaw2_joint" type="prismatic"><parent>l2</parent><child>jaw2</child>
  <axis><xyz>-1 0 0</xyz></axis></joint>
</model>"""

ARM_URDF = """<robot name="arm">
<link name="world"/><link name="base"/><link name="l1"/><link name="l2"/>
<link name="jaw1"/><link name="jaw2"/>
<joint name="base_joint" type="fixed"><parent link="world"/><child link="base"/></joint>
<joint name="joint_1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
  <limit lower="-1.0" upper="1.0" velocity="1.0472" effort="-1"/></joint>
<joint name="joint_2" type="revolute"><parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/>
  <limit lower="-0.7" upper="1.5" velocity="1.0472" effort="-1"/></joint>
<joint name="jaw1_joint" type="prismatic"><parent link="l2"/><child link="jaw1"/>
  <limit lower="0" upper="0.014" velocity="1.0" effort="-1"/></joint>
<joint name="jaw2_joint" type="prismatic"><parent link="l2"/><child link="jaw2"/>
  <limit lower="0" upper="0.014" velocity="1.0" effort="1000"/>
  <mimic joint="jaw1_joint" multiplier="1" offset="0"/></joint>
<ros2_control name="arm" type="system">
  <hardware><plugin>gz_ros2_control/GazeboSimSystem</plugin></hardware>
  <joint name="joint_1">
    <command_interface name="position"><param name="min">-0.5</param>
      <param name="max">0.5</param></command_interface>
    <command_interface name="velocity"/>
    <state_interface name="position"><param name="initial_value">0.0</param></state_interface>
    <state_interface name="velocity"><param name="initial_value">0.0</param></state_interface>
  </joint>
  <joint name="joint_2">
    <command_interface name="position"/><command_interface name="velocity"/>
    <state_interface name="position"/><state_interface name="velocity"/>
  </joint>
</ros2_control>
<ros2_control name="gripper" type="system">
  <hardware><plugin>gz_ros2_control/GazeboSimSystem</plugin></hardware>
  <joint name="jaw1_joint"><command_interface name="position"/>
    <state_interface name="position"/><state_interface name="velocity"/></joint>
  <joint name="jaw2_joint"><param name="mimic">jaw1_joint</param><param name="multiplier">1</param>
    <state_interface name="position"/><state_interface name="velocity"/></joint>
</ros2_control>
</robot>"""


def _world() -> World:
    text = ("<sdf version='1.6'><world name='w'><physics><max_step_size>0.001</max_step_size>"
            f"</physics><gravity>0 0 0</gravity>{ARM_SDF}</world></sdf>")
    return World.from_sdf_text(text, environ={})


def _system(world: World, index: int) -> MujocoSystem:
    info = parse_control_resources(ARM_URDF)[index]
    factory = sim_hardware(world, parse_joint_limits(ARM_URDF), joint_prefix="arm::")
    component = factory[info.plugin_name]()
    assert isinstance(component, MujocoSystem)
    assert component.on_init(info) is CallbackReturn.SUCCESS
    assert component.on_configure() is CallbackReturn.SUCCESS
    assert component.on_activate() is CallbackReturn.SUCCESS
    return component


def _handles(
    component: MujocoSystem,
) -> tuple[dict[str, StateInterface], dict[str, CommandInterface]]:
    states = {h.name: h for h in component.export_state_interfaces()}
    commands = {h.name: h for h in component.export_command_interfaces()}
    return states, commands


def test_exports_exactly_the_declared_interfaces() -> None:
    world = _world()
    arm = _system(world, 0)
    gripper = _system(world, 1)
    assert [h.name for h in arm.export_state_interfaces()] == [
        "joint_1/position", "joint_1/velocity", "joint_2/position", "joint_2/velocity"]
    assert [h.name for h in arm.export_command_interfaces()] == [
        "joint_1/position", "joint_1/velocity", "joint_2/position", "joint_2/velocity"]
    assert [h.name for h in gripper.export_command_interfaces()] == ["jaw1_joint/position"]
    assert [h.name for h in gripper.export_state_interfaces()] == [
        "jaw1_joint/position", "jaw1_joint/velocity", "jaw2_joint/position",
        "jaw2_joint/velocity"]
    assert world.hooks(HookStage.BEFORE_STEP) == ["hardware arm", "hardware gripper"]


def _cycle(world: World, systems: list[MujocoSystem], steps: int) -> None:
    for system in systems:
        assert system.write(world.time_s, 0.001) is ReturnType.OK
    world.step(steps)
    for system in systems:
        assert system.read(world.time_s, 0.001) is ReturnType.OK


def test_position_command_reached_within_velocity_and_min_max_limits() -> None:
    world = _world()
    arm = _system(world, 0)
    states, commands = _handles(arm)
    commands["joint_2/position"].set_value(0.3)
    commands["joint_1/position"].set_value(0.9)
    _cycle(world, [arm], 100)
    # After 0.1 s at most 1.0472 rad/s: the joint is on its way, not there.
    q2 = states["joint_2/position"].get_value()
    assert 0.05 < q2 <= 1.0472 * 0.1 + 1e-9
    assert abs(states["joint_2/velocity"].get_value()) <= 1.0472 + 1e-9
    _cycle(world, [arm], 2000)
    assert states["joint_2/position"].get_value() == pytest.approx(0.3, abs=1e-4)
    # joint_1's command interface says max 0.5 (tighter than the URDF's 1.0): it stops there.
    assert states["joint_1/position"].get_value() == pytest.approx(0.5, abs=1e-4)


def test_velocity_command_stops_at_the_urdf_position_limit() -> None:
    world = _world()
    arm = _system(world, 0)
    states, commands = _handles(arm)
    commands["joint_2/velocity"].set_value(-5.0)
    _cycle(world, [arm], 200)
    # Clamped to the 1.0472 rad/s limit.
    assert states["joint_2/velocity"].get_value() == pytest.approx(-1.0472)
    _cycle(world, [arm], 1500)
    assert states["joint_2/position"].get_value() == pytest.approx(-0.7, abs=1e-9)


def test_mimic_jaw_follows_its_source() -> None:
    world = _world()
    gripper = _system(world, 1)
    states, commands = _handles(gripper)
    commands["jaw1_joint/position"].set_value(0.010)
    for _ in range(30):
        _cycle(world, [gripper], 17)
        jaw1 = states["jaw1_joint/position"].get_value()
        jaw2 = states["jaw2_joint/position"].get_value()
        assert jaw2 == pytest.approx(jaw1, abs=2e-4)
    assert jaw1 == pytest.approx(0.010, abs=1e-5)
    commands["jaw1_joint/position"].set_value(0.5)
    _cycle(world, [gripper], 500)
    # The URDF limit of 14 mm holds both jaws.
    assert states["jaw1_joint/position"].get_value() == pytest.approx(0.014, abs=1e-6)
    assert states["jaw2_joint/position"].get_value() == pytest.approx(0.014, abs=1e-4)


def test_uncommanded_joints_stay_and_deactivate_stops_driving() -> None:
    world = _world()
    arm = _system(world, 0)
    states, commands = _handles(arm)
    assert math.isnan(commands["joint_1/position"].get_value())
    _cycle(world, [arm], 500)
    assert states["joint_1/position"].get_value() == 0.0
    arm.on_deactivate()
    assert world.hooks(HookStage.BEFORE_STEP) == []


def test_a_joint_missing_from_the_world_fails_configure_with_its_name() -> None:
    world = _world()
    info = parse_control_resources(ARM_URDF)[0]
    component = MujocoSystem(world, parse_joint_limits(ARM_URDF), joint_prefix="other::")
    assert component.on_init(info) is CallbackReturn.SUCCESS
    assert component.on_configure() is CallbackReturn.ERROR
    assert "joint 'joint_1'" in component.last_error and "other::joint_1" in component.last_error
    assert GAZEBO_SIM_SYSTEM == "gz_ros2_control/GazeboSimSystem"


EFFORT_URDF = ARM_URDF.replace(
    """<ros2_control name="gripper" type="system">""",
    """<ros2_control name="pusher" type="system">
  <hardware><plugin>gz_ros2_control/GazeboSimSystem</plugin></hardware>
  <joint name="joint_1"><command_interface name="effort"/>
    <state_interface name="position"/><state_interface name="effort"/></joint>
</ros2_control>
<ros2_control name="gripper" type="system">""")


def test_effort_command_is_a_generalised_force() -> None:
    world = _world()
    info = parse_control_resources(EFFORT_URDF)[1]
    assert info.name == "pusher"
    system = MujocoSystem(world, parse_joint_limits(EFFORT_URDF), "arm::")
    assert system.on_init(info) is CallbackReturn.SUCCESS
    assert system.on_configure() is CallbackReturn.SUCCESS
    assert system.on_activate() is CallbackReturn.SUCCESS
    states, commands = _handles(system)
    commands["joint_1/effort"].set_value(0.01)
    _cycle(world, [system], 100)
    # A constant torque turns the free joint ever faster; the effort state reports it.
    assert states["joint_1/position"].get_value() > 0.0
    assert states["joint_1/effort"].get_value() == pytest.approx(0.01)


def test_an_interface_the_simulation_lacks_is_refused() -> None:
    world = _world()
    info = parse_control_resources(
        ARM_URDF.replace('<command_interface name="velocity"/>',
                         '<command_interface name="acceleration"/>', 1))[0]
    system = MujocoSystem(world, parse_joint_limits(ARM_URDF), "arm::")
    assert system.on_init(info) is CallbackReturn.ERROR
    assert "command interface 'acceleration' is not simulated" in system.last_error
    assert "valid: position, velocity, effort" in system.last_error


def test_a_system_takes_only_its_own_entries_of_the_world_arrays_wherever_they_lie() -> None:
    import numpy as np

    from ar4sim.sim.hardware import _take

    states = [StateInterface(f"j{i}", "position") for i in range(3)]
    world_array = np.arange(100.0) * 10.0
    # Next to each other (one arm's joints): a slice, a view of the world's array.
    take, reads = _take([(states[0], 40), (states[1], 41), (states[2], 43)])
    assert isinstance(take, slice)
    values = world_array[take].tolist()
    assert [values[k] for _, k in reads] == [400.0, 410.0, 430.0]
    # Far apart: the indices themselves.
    take, reads = _take([(states[0], 3), (states[1], 90), (states[2], 50)])
    assert isinstance(take, np.ndarray)
    values = world_array[take].tolist()
    assert [values[k] for _, k in reads] == [30.0, 900.0, 500.0]
    assert _take([]) == (slice(0, 0), [])
