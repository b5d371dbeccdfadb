"""An AR4 arm in MuJoCo follows a fast trajectory closely: the servo gets the velocity too."""

from __future__ import annotations

import math

import mujoco
import pytest

from ar4sim.control.controller_manager import STRICT, ControllerManager
from ar4sim.control.controllers.joint_trajectory import (
    JointTrajectoryController,
    TrajectoryGoal,
    TrajectoryGoalHandle,
)
from ar4sim.control.hardware.component_parser import parse_control_resources, parse_joint_limits
from ar4sim.control.parameter_files import read_parameter_file
from ar4sim.control.return_type import CallbackReturn, ReturnType
from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint
from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.control_loop import ControlLoop
from ar4sim.sim.hardware import GAZEBO_SIM_SYSTEM, sim_hardware
from ar4sim.sim.pose import Pose
from ar4sim.sim.world import HookStage, World

JOINTS = [f"joint_{i}" for i in range(1, 7)]
VELOCITY_LIMIT = 1.0472
CONTROLLERS = ["joint_state_broadcaster", "joint_trajectory_controller"]


@pytest.fixture(scope="module")
def ar4_urdf() -> str:
    path = get_package_share_directory("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro"
    return process_xacro(path, {"ar_model": "mk3", "namespace": "/left",
                                "simulation_controllers": "controllers.yaml"})


def _arm(urdf: str) -> tuple[World, JointTrajectoryController]:
    share = get_package_share_directory
    world = World.from_file(share("annin_ar4_gazebo") / "worlds" / "empty.world", environ={})
    world.spawn_urdf("/left_arm", urdf, Pose((-0.5, 0.0, 0.0)))
    config = share("annin_ar4_driver") / "config" / "controllers.yaml"
    params = read_parameter_file(config, "/left/controller_manager")
    for name in CONTROLLERS:
        params[f"{name}.params_file"] = [str(config)]
    cm = ControllerManager(urdf, parameters=params, namespace="/left",
                           hardware=sim_hardware(world, parse_joint_limits(urdf), "left_arm/"))
    for name in CONTROLLERS:
        cm.load_controller(name)
        cm.configure_controller(name)
    assert cm.switch_controllers(CONTROLLERS, [], STRICT).ok
    world.add_hook(HookStage.BEFORE_STEP, ControlLoop(cm.cycle, cm.update_rate), "control")
    jtc = cm.get("joint_trajectory_controller").controller
    assert isinstance(jtc, JointTrajectoryController)
    return world, jtc


def _swing(duration_s: float, peak_fraction: float) -> JointTrajectory:
    """Return q = A·(1 − cos ωt)/2 on every joint, peaking at `peak_fraction` of the limit."""
    w = 2.0 * math.pi / duration_s
    amplitude = 2.0 * peak_fraction * VELOCITY_LIMIT / w
    signs = (1.0, 1.0, -1.0, 1.0, 1.0, 1.0)
    points = []
    for k in range(1, 31):
        t = duration_s * k / 30
        points.append(TrajectoryPoint(
            [s * amplitude * (1.0 - math.cos(w * t)) / 2.0 for s in signs],
            [s * amplitude * w * math.sin(w * t) / 2.0 for s in signs],
            [s * amplitude * w * w * math.cos(w * t) / 2.0 for s in signs], [], t))
    return JointTrajectory(JOINTS, points)


def test_tracking_error_at_80_percent_of_the_velocity_limit_stays_under_5_mrad(
    ar4_urdf: str,
) -> None:
    world, jtc = _arm(ar4_urdf)
    world.step(200)
    handle = TrajectoryGoalHandle(TrajectoryGoal(_swing(3.0, 0.8)))
    assert jtc.check_goal(handle.request) is None
    jtc.accept_goal(handle)
    errors: list[float] = []
    fastest = 0.0
    last_stamp = -1.0
    while handle.is_active and world.time_s < 6.0:
        assert world.step(1).ok
        sample = jtc.state_sample
        if sample is not None and sample.stamp_s != last_stamp and not jtc.is_holding:
            last_stamp = sample.stamp_s
            errors.extend(sample.error.positions)
            fastest = max(fastest, *(abs(v) for v in sample.feedback.velocities))
    assert handle.status.name.lower() == "succeeded"
    assert len(errors) > 6 * 150
    # The arm really moved fast: a servo lagging kv/kp ≈ 10 ms would be ~7 mrad behind.
    assert fastest > 0.75 * VELOCITY_LIMIT
    assert max(abs(e) for e in errors) <= 0.005


def test_set_point_leads_the_position_by_kv_over_kp_times_the_velocity(ar4_urdf: str) -> None:
    world, jtc = _arm(ar4_urdf)
    world.step(50)
    model, data = world.model, world.data
    actuator = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "left_arm/joint_2")
    kp, kv = -model.actuator_biasprm[actuator][1], -model.actuator_biasprm[actuator][2]
    # Moving at 0.5 rad/s through 0.3 rad: the set-point is 0.5·kv/kp ahead of the position.
    jtc.submit_trajectory(JointTrajectory(JOINTS, [
        TrajectoryPoint([0.0, 0.3, 0.0, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0, 0.0, 0.0], [], [],
                        1.0),
        TrajectoryPoint([0.0, 0.8, 0.0, 0.0, 0.0, 0.0], [0.0] * 6, [], [], 2.0),
    ]), world.time_s)
    world.step(1)  # the controller cycle that takes the trajectory runs before this step
    while world.time_s < 1.0:
        world.step(1)
    command = jtc.command_interfaces
    position = next(c for c in command if c.name == "joint_2/position").get_value()
    velocity = next(c for c in command if c.name == "joint_2/velocity").get_value()
    assert velocity > 0.3
    assert data.ctrl[actuator] == pytest.approx(position + kv / kp * velocity, abs=1e-9)


def test_set_point_led_by_a_fast_command_stays_inside_the_limits(ar4_urdf: str) -> None:
    world = World.from_file(
        get_package_share_directory("annin_ar4_gazebo") / "worlds" / "empty.world", environ={})
    world.spawn_urdf("/left_arm", ar4_urdf, Pose((-0.5, 0.0, 0.0)))
    limits = parse_joint_limits(ar4_urdf)
    info = next(i for i in parse_control_resources(ar4_urdf) if i.plugin_name == GAZEBO_SIM_SYSTEM
                and any(j.name == "joint_2" for j in i.joints))
    system = sim_hardware(world, limits, "left_arm/")[GAZEBO_SIM_SYSTEM]()
    assert system.on_init(info) is CallbackReturn.SUCCESS
    assert system.on_activate() is CallbackReturn.SUCCESS
    commands = {c.name: c for c in system.export_command_interfaces()}
    actuator = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_ACTUATOR, "left_arm/joint_2")
    upper = limits["joint_2"].upper
    # Commanded at the limit, still moving towards it, and far past the velocity limit.
    commands["joint_2/position"].set_value(upper - 0.001)
    commands["joint_2/velocity"].set_value(50.0)
    assert system.write(0.0, 0.0) is ReturnType.OK
    assert world.data.ctrl[actuator] == pytest.approx(upper)
    commands["joint_2/position"].set_value(0.2)
    assert system.write(0.0, 0.0) is ReturnType.OK
    kp = -world.model.actuator_biasprm[actuator][1]
    kv = -world.model.actuator_biasprm[actuator][2]
    # The velocity feed is clamped to the URDF velocity limit before it leads the set-point.
    expected = 0.2 + kv / kp * limits["joint_2"].velocity
    assert world.data.ctrl[actuator] == pytest.approx(expected)
