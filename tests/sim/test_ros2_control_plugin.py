"""gz_ros2_control's plugin: a spawned AR4 gets a controller manager that the world drives."""

from __future__ import annotations

from pathlib import Path

import pytest

from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint
from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.errors import SpawnError
from ar4sim.sim.pose import Pose
from ar4sim.sim.ros2_control_plugin import (
    PluginConfig,
    attach_controller_manager,
    find_plugin,
    manager_parameters,
)
from ar4sim.sim.world import HookStage, World

CONTROLLERS = ("joint_state_broadcaster", "joint_trajectory_controller", "gripper_controller")


def _urdf(namespace: str, controllers: str) -> str:
    path = get_package_share_directory("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro"
    return process_xacro(path, {"ar_model": "mk1", "namespace": namespace,
                                "simulation_controllers": controllers})


def _controllers_yaml() -> str:
    return str(get_package_share_directory("annin_ar4_driver") / "config" / "controllers.yaml")


def test_plugin_block_gives_namespace_and_files() -> None:
    config = find_plugin(_urdf("/left", _controllers_yaml()))
    assert config == PluginConfig("/left", (_controllers_yaml(),))
    assert find_plugin("<robot name='r'><link name='a'/></robot>") is None
    params = manager_parameters(config)
    assert params["update_rate"] == 60
    assert params["joint_trajectory_controller.type"] == (
        "joint_trajectory_controller/JointTrajectoryController")


def test_world_drives_the_manager_at_60_hz_and_the_arm_follows() -> None:
    world = World.from_file(
        get_package_share_directory("annin_ar4_gazebo") / "worlds" / "empty.world", environ={})
    urdf = _urdf("/left", _controllers_yaml())
    model = world.spawn_urdf("/left_arm", urdf, Pose((-0.5, 0.0, 0.0)))
    config = find_plugin(urdf)
    assert config is not None
    robot = attach_controller_manager(world, model, urdf, config)
    assert robot.node_name == "/left/controller_manager"
    assert world.hooks(HookStage.BEFORE_STEP)[-1] == "/left/controller_manager"
    manager = robot.manager
    for name in CONTROLLERS:
        manager.load_controller(name)
        manager.configure_controller(name)
    assert manager.switch_controllers(list(CONTROLLERS), [], 2).ok
    world.step(1000)
    assert robot.loop.cycles == 60
    joints = [f"joint_{i}" for i in range(1, 7)]
    target = [0.2, -0.3, 0.4, -0.5, 0.6, -0.7]
    jtc = manager.get("joint_trajectory_controller").controller
    why = jtc.submit_trajectory(  # type: ignore[attr-defined]
        JointTrajectory(joints, [TrajectoryPoint(target, [0.0] * 6, time_from_start_s=1.5)]),
        world.time_s,
    )
    assert why is None
    assert world.step(2500).ok
    assert list(world.data.qpos[:6]) == pytest.approx(target, abs=2e-3)


def test_bad_parameter_file_is_a_spawn_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("controller_manager: [not, a, mapping\n")
    with pytest.raises(SpawnError, match="gz_ros2_control parameters"):
        manager_parameters(PluginConfig("/left", (str(bad),)))
