"""What move_group takes from the world: the other arms placed in this arm's frame, and the
world's own models as collision objects."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import pytest

from ar4sim.description.xacro import process_xacro
from ar4sim.nodes.moveit_ros_move_group.world_feed import WorldIndex, other_arms, own_model_name
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.pose import Pose
from ar4sim.sim.world import World

JOINTS = [f"joint_{i}" for i in range(1, 7)]
# A table between the arms (a box top on a cylinder leg) and a capsule on a free body.
TABLE = """<sdf version="1.6"><model name="table"><static>true</static><link name="top">
<collision name="slab"><pose>0 0 0.2 0 0 0</pose><geometry><box><size>0.4 0.3 0.02</size>
</box></geometry></collision>
<collision name="leg"><pose>0 0 0.1 0 0 0</pose><geometry><cylinder><radius>0.03</radius>
<length>0.2</length></cylinder></geometry></collision>
<visual name="v"><geometry><box><size>0.4 0.3 0.02</size></box></geometry></visual>
</link></model></sdf>"""
CAN = """<sdf version="1.6"><model name="can"><link name="body"><inertial><mass>0.1</mass>
</inertial><collision name="c"><geometry><capsule><radius>0.02</radius><length>0.1</length>
</capsule></geometry></collision></link></model></sdf>"""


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
    w.spawn_sdf("table", TABLE, Pose((0.0, 0.4, 0.0)))
    w.spawn_sdf("can", CAN, Pose((0.0, -0.4, 0.5)))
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


def test_the_worlds_models_become_collision_objects_in_this_arms_frame(
    world: World, tmp_path: Path,
) -> None:
    data = mujoco.MjData(world.model)
    mujoco.mj_kinematics(world.model, data)
    index = WorldIndex(world.model, own_model_name("/left"), JOINTS, tmp_path)
    models = {m.id: m for m in index.world_models(data)}
    # Arms are robots, not world models; the ground plane is left out.
    assert set(models) == {"table::top", "can::body"}
    table = models["table::top"]
    assert table.pose.position == pytest.approx((0.5, 0.4, 0.0), abs=1e-9)  # /left at x = -0.5
    kinds = sorted((s.kind, s.dimensions) for s in table.shapes)
    assert kinds == [("box", pytest.approx((0.4, 0.3, 0.02))),
                     ("cylinder", pytest.approx((0.2, 0.03)))]
    slab = next(s for s in table.shapes if s.kind == "box")
    assert slab.pose.position == pytest.approx((0.0, 0.0, 0.2), abs=1e-9)
    # A capsule is planned around as the cylinder that encloses it.
    (can,) = models["can::body"].shapes
    assert (can.kind, can.dimensions) == ("cylinder", pytest.approx((0.14, 0.02)))
    assert models["can::body"].pose.position == pytest.approx((0.5, -0.4, 0.5), abs=1e-9)
    # Seen from /right (turned a quarter about z at (0.5, 0.2)) the table is elsewhere.
    seen = {m.id: m for m in WorldIndex(world.model, own_model_name("/right"), JOINTS,
                                        tmp_path).world_models(data)}
    assert seen["table::top"].pose.position == pytest.approx((0.2, 0.5, 0.0), abs=1e-9)


def test_a_plan_through_a_world_model_is_refused_and_clients_cannot_remove_it(
    world: World, tmp_path: Path,
) -> None:
    from ar4sim.planning.objects import CollisionObject, PlanningSceneError, Shape
    from ar4sim.planning.scene import PlanningScene

    share = get_package_share_directory
    urdf = process_xacro(share("annin_ar4_description") / "urdf" / "ar.urdf.xacro",
                         {"ar_model": "mk3"})
    srdf = process_xacro(share("annin_ar4_moveit_config") / "srdf" / "ar.srdf.xacro",
                         {"name": "mk3"})
    scene = PlanningScene(urdf, srdf, "ar_manipulator")
    reach = [0.0, 1.2, -0.6, 0.0, 0.0, 0.0]  # the wrist low in front (the AR4 faces −y)
    assert scene.is_state_valid(reach).valid
    post = CollisionObject("post::link", (Shape.box(0.1, 0.1, 0.6),), Pose((0.0, -0.56, 0.3)))
    scene.set_world_models([post])
    validity = scene.is_state_valid(reach)
    assert not validity.valid
    assert any("post::link" in (c.first, c.second) for c in validity.contacts)
    scene.clear_objects()
    assert not scene.is_state_valid(reach).valid  # clearing the client's objects keeps it
    assert scene.objects() == {} and set(scene.world_models()) == {"post::link"}
    with pytest.raises(PlanningSceneError, match="model of the running world"):
        scene.remove_object("post::link")
    with pytest.raises(PlanningSceneError, match="reserved"):
        scene.add_object(CollisionObject("post::link", (Shape.sphere(0.1),)))
    # The world moved it away: the same state is free again, without a rebuild of shapes.
    scene.set_world_models([CollisionObject("post::link", post.shapes, Pose((0.0, 0.8, 0.3)))])
    assert scene.is_state_valid(reach).valid


def test_an_arm_alone_in_the_world_is_this_arm_whatever_its_model_is_called(
    tmp_path: Path,
) -> None:
    share = get_package_share_directory
    urdf = process_xacro(share("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
                         {"ar_model": "mk3", "simulation_controllers": "controllers.yaml"})
    w = World.from_file(share("annin_ar4_gazebo") / "worlds" / "empty.world", environ={})
    w.spawn_urdf("mk3", urdf, Pose((0.0, 0.0, 0.0)))
    w.spawn_sdf("table", TABLE, Pose((0.0, -0.5, 0.0)))
    data = mujoco.MjData(w.model)
    mujoco.mj_kinematics(w.model, data)
    index = WorldIndex(w.model, own_model_name("/"), JOINTS, tmp_path)
    assert index.other_arms(data) == []
    (table,) = index.world_models(data)
    assert table.pose.position == pytest.approx((0.0, -0.5, 0.0), abs=1e-9)
