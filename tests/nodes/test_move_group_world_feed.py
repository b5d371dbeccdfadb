"""The other arms as move_group takes them from the world: placed in this arm's frame."""

from __future__ import annotations

import math

import mujoco
import pytest

from ar4sim.description.xacro import process_xacro
from ar4sim.nodes.moveit_ros_move_group.world_feed import other_arms, own_model_name
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.pose import Pose
from ar4sim.sim.world import World

JOINTS = [f"joint_{i}" for i in range(1, 7)]


@pytest.fixture(scope="module")
def world() -> World:
    share = get_package_share_directory
    urdf = process_xacro(share("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
                         {"ar_model": "mk3", "namespace": "/left",
                          "simulation_controllers": "controllers.yaml"})
    w = World.from_file(share("annin_ar4_gazebo") / "worlds" / "empty.world", environ={})
    # As the dual-arm launch spawns them; the right arm also turned a quarter about z.
    w.spawn_urdf("/left_arm", urdf, Pose((-0.5, 0.0, 0.0)))
    w.spawn_urdf("/right_arm", urdf, Pose.from_xyz_rpy(0.5, 0.2, 0.0, yaw=math.pi / 2))
    return w


def test_the_other_arm_is_placed_in_this_arms_frame_with_its_joint_state(world: World) -> None:
    model = world.model
    data = mujoco.MjData(model)
    right_j2 = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "right_arm/joint_2")
    data.qpos[model.jnt_qposadr[right_j2]] = 0.4
    mujoco.mj_kinematics(model, data)
    (arm,) = other_arms(model, data, own_model_name("/left"), JOINTS)
    assert arm.robot_id == "right_arm"
    assert arm.placement.position == pytest.approx((1.0, 0.2, 0.0), abs=1e-9)
    w, x, y, z = arm.placement.quaternion
    assert 2 * math.atan2(z, w) == pytest.approx(math.pi / 2, abs=1e-9) and x == y == 0.0
    assert arm.positions["joint_2"] == pytest.approx(0.4)
    assert set(arm.positions) == set(JOINTS)
    (seen_from_right,) = other_arms(model, data, own_model_name("/right"), JOINTS)
    assert seen_from_right.robot_id == "left_arm"
    assert seen_from_right.placement.position == pytest.approx((-0.2, 1.0, 0.0), abs=1e-9)


def test_without_this_arm_in_the_world_nobody_can_be_placed(world: World) -> None:
    data = mujoco.MjData(world.model)
    mujoco.mj_kinematics(world.model, data)
    assert other_arms(world.model, data, own_model_name("/middle"), JOINTS) == []
