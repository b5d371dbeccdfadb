"""The planning scene: the AR4's self-collision, two arms as the dual-arm launch places them,
world and attached objects, the allowed collision matrix, paths and joint bounds."""

from __future__ import annotations

import ast
import math
import struct
from pathlib import Path

import numpy as np
import pytest

from ar4sim.packages.index import get_package_share_directory
from ar4sim.planning.collision import AllowedCollisionMatrix
from ar4sim.planning.objects import CollisionObject, PlanningSceneError, Shape
from ar4sim.planning.scene import PlanningScene
from ar4sim.sim.pose import Pose
from description.ar4_files import gazebo_urdf, moveit_parameters, srdf

HOME = [0.0] * 6
FOLDED = [0.0, 1.5, 0.9, 0.0, 0.0, 0.0]  # the forearm swung back onto the upper arm
# Joint 1 at -90° turns the arm towards +x; shoulder forward, elbow back: a low, long reach.
REACH_RIGHT = [-math.pi / 2, 0.9, -1.0, 0.0, 0.0, 0.0]
DOWN_RIGHT = [-math.pi / 2, 1.2, -0.2, 0.0, 0.0, 0.0]  # the wrist low over the table at x ≈ 0.49


def launch_placements() -> dict[str, float]:
    """Return each arm's spawn x (m) as the dual-arm gazebo.launch.py passes it to `create`."""
    path = get_package_share_directory("annin_ar4_multi_arm") / "launch" / "gazebo.launch.py"
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "ARMS":
            return {k: float(v) for k, v in ast.literal_eval(node.value).items()}
    raise AssertionError(f"no ARMS placements in {path}")


@pytest.fixture
def scene() -> PlanningScene:
    x = launch_placements()
    s = PlanningScene(gazebo_urdf("mk3", "/left"), srdf("mk3"), placement=Pose((x["/left"], 0, 0)))
    s.add_robot("right", gazebo_urdf("mk3", "/right"), Pose((x["/right"], 0.0, 0.0)))
    return s


def box(object_id: str, x: float, y: float, z: float, size: float) -> CollisionObject:
    return CollisionObject(object_id, (Shape.box(size, size, size),), Pose((x, y, z)))


def test_named_states_of_the_srdf_are_valid(scene: PlanningScene) -> None:
    for name in ("home", "upright"):
        state = scene.semantic.state("ar_manipulator", name).values
        validity = scene.is_state_valid(scene.group_positions(state))
        assert validity.valid, (name, validity)
        assert validity.contacts == ()


def test_folding_the_arm_into_itself_is_invalid_and_names_the_contact(
    scene: PlanningScene,
) -> None:
    validity = scene.is_state_valid(FOLDED)
    assert not validity.valid
    assert validity.pairs() == {frozenset(("link_2", "link_4"))}
    assert validity.contacts[0].depth_m > 0.001


def test_the_acm_holds_srdf_pairs_adjacent_links_and_what_the_user_allows(
    scene: PlanningScene,
) -> None:
    acm = scene.allowed_collision_matrix()
    assert acm.is_allowed("link_5", "gripper_base_link")  # SRDF, "Never"
    assert acm.is_allowed("ee_link", "link_6")  # parent and child in the URDF
    assert not acm.is_allowed("link_2", "link_4")
    scene.allow_collision("link_2", "link_4")
    assert scene.is_state_valid(FOLDED).valid
    # The copy handed out is not the scene's: editing it changes nothing until it is set.
    acm.set_entry("link_2", "link_4", True)
    scene.set_allowed_collision_matrix(AllowedCollisionMatrix())
    assert not scene.is_state_valid(HOME).valid  # without the SRDF pairs the arm touches itself


def test_two_arms_placed_as_in_the_dual_arm_world_collide_when_they_reach_for_each_other(
    scene: PlanningScene,
) -> None:
    assert launch_placements() == {"/left": -0.5, "/right": 0.5}
    # The other arm stands 1 m away along x in this arm's frame.
    assert scene.pose_of("right/base_link").position == pytest.approx((1.0, 0.0, 0.0))
    assert scene.is_state_valid(REACH_RIGHT).valid  # the right arm, at home, is out of reach
    toward_left = dict(zip(scene.group_joints, REACH_RIGHT, strict=True))
    toward_left["joint_1"] = math.pi / 2
    scene.set_robot_positions("right", toward_left)
    assert scene.is_state_valid(HOME).valid
    validity = scene.is_state_valid(REACH_RIGHT)
    assert not validity.valid
    names = {n for c in validity.contacts for n in (c.first, c.second)}
    assert any(n.startswith("right/") for n in names)
    assert any(n in scene.arm.links for n in names)
    # The other arm's own links never count against each other.
    assert all(not (c.first.startswith("right/") and c.second.startswith("right/"))
               for c in validity.contacts)


def test_no_allowed_collision_matrix_lets_this_arm_through_the_other(
    scene: PlanningScene,
) -> None:
    toward_left = dict(zip(scene.group_joints, REACH_RIGHT, strict=True))
    toward_left["joint_1"] = math.pi / 2
    scene.set_robot_positions("right", toward_left)
    acm = scene.allowed_collision_matrix()
    for link in scene.arm.links:  # a client's matrix allowing this arm's links everything
        acm.set_default(link, True)
    scene.set_allowed_collision_matrix(acm)
    validity = scene.is_state_valid(REACH_RIGHT)
    assert not validity.valid
    assert all("right/" in c.first or "right/" in c.second for c in validity.contacts)


def test_a_box_on_the_table_blocks_a_reach_until_it_is_removed(scene: PlanningScene) -> None:
    assert scene.is_state_valid(DOWN_RIGHT).valid
    scene.add_object(box("box", 0.49, 0.0, 0.05, 0.1))
    validity = scene.is_state_valid(DOWN_RIGHT)
    assert not validity.valid
    assert all("box" in (c.first, c.second) for c in validity.contacts)
    assert scene.is_state_valid(HOME).valid
    scene.move_object("box", Pose((0.49, 0.4, 0.05)))
    assert scene.is_state_valid(DOWN_RIGHT).valid
    scene.move_object("box", Pose((0.49, 0.0, 0.05)))
    assert not scene.is_state_valid(DOWN_RIGHT).valid
    scene.remove_object("box")
    assert scene.objects() == {}
    assert scene.is_state_valid(DOWN_RIGHT).valid


def write_cube_stl(path: Path, half: float) -> None:
    corners = [(x, y, z) for x in (-half, half) for y in (-half, half) for z in (-half, half)]
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    data = bytearray(80) + struct.pack("<I", len(faces))
    for face in faces:
        data += struct.pack("<3f", 0, 0, 0)
        for i in face:
            data += struct.pack("<3f", *corners[i])
        data += struct.pack("<H", 0)
    path.write_bytes(bytes(data))


def test_spheres_cylinders_and_meshes_are_obstacles(scene: PlanningScene, tmp_path: Path) -> None:
    write_cube_stl(tmp_path / "cube.stl", 0.05)
    where = Pose((0.49, 0.0, 0.05))
    for shape in (Shape.sphere(0.05), Shape.cylinder(0.1, 0.05), Shape.mesh(tmp_path / "cube.stl")):
        scene.add_object(CollisionObject("thing", (shape,), where))  # ADD replaces by id
        assert scene.is_state_valid(HOME).valid, shape.kind
        assert not scene.is_state_valid(DOWN_RIGHT).valid, shape.kind
    assert list(scene.objects()) == ["thing"]


def test_clearing_the_objects_keeps_the_other_arm(scene: PlanningScene) -> None:
    scene.add_object(box("a", 0.49, 0.0, 0.05, 0.1))
    scene.add_object(box("b", 0.0, 0.5, 0.05, 0.1))
    scene.allow_collision("a", "link_6")
    scene.clear_objects()
    assert scene.objects() == {}
    assert "a" not in scene.allowed_collision_matrix().names()
    assert scene.robots() == ["right"]
    assert scene.is_state_valid(DOWN_RIGHT).valid
    scene.set_robot_positions("right", {"joint_1": math.pi / 2, "joint_2": 0.9, "joint_3": -1.0})
    assert not scene.is_state_valid(REACH_RIGHT).valid


def test_an_attached_box_moves_with_the_gripper(scene: PlanningScene) -> None:
    jaws = ("gripper_jaw1_link", "gripper_jaw2_link")
    # Held between the jaws: it overlaps them and the gripper base, which it may touch, and
    # sticks out 8 cm along the fingers.
    scene.attach_object("held", "gripper_base_link", touch_links=jaws,
                        shapes=[Shape.box(0.03, 0.08, 0.03)], pose=Pose((0.0, -0.04, 0.0)))
    assert scene.is_state_valid(HOME).valid
    for state in (HOME, DOWN_RIGHT, [0.5, 0.3, -0.4, 1.0, 0.5, -0.7]):
        gripper, held = scene.pose_of("gripper_base_link", state), scene.pose_of("held", state)
        offset = gripper.inverse().compose(held)
        assert offset.position == pytest.approx((0.0, -0.04, 0.0), abs=1e-9)
    assert scene.pose_of("held", HOME).position != pytest.approx(
        scene.pose_of("held", DOWN_RIGHT).position, abs=0.1)
    # A box just beyond the fingertips: the carried object reaches it, the jaws do not.
    gripper = scene.pose_of("gripper_base_link", DOWN_RIGHT)
    beyond = gripper.compose(Pose((0.0, -0.095, 0.0)))
    scene.add_object(CollisionObject("table_box", (Shape.box(0.04, 0.04, 0.04),), beyond))
    validity = scene.is_state_valid(DOWN_RIGHT)
    assert validity.pairs() == {frozenset(("held", "table_box"))}
    scene.set_positions(dict(zip(scene.group_joints, DOWN_RIGHT, strict=True)))
    scene.detach_object("held")
    assert scene.attached_objects() == {}
    assert scene.objects()["held"].pose.position == pytest.approx(
        gripper.compose(Pose((0.0, -0.04, 0.0))).position, abs=1e-9)
    # Back in the world it is an obstacle to the gripper it sat in, never to another object.
    pairs = scene.is_state_valid(DOWN_RIGHT).pairs()
    assert frozenset(("gripper_base_link", "held")) in pairs
    assert frozenset(("held", "table_box")) not in pairs


def test_a_world_object_attached_without_shapes_keeps_its_pose(scene: PlanningScene) -> None:
    scene.add_object(box("cup", 0.0, 0.02, 0.02, 0.04), frame="gripper_base_link")
    before = scene.pose_of("cup")
    scene.attach_object("cup", "gripper_base_link", touch_links=["gripper_jaw1_link"])
    assert "cup" not in scene.objects()
    assert scene.pose_of("cup").position == pytest.approx(before.position, abs=1e-9)
    with pytest.raises(PlanningSceneError, match="not links of the planning arm; valid: "):
        scene.attach_object("pen", "right/link_6", shapes=[Shape.sphere(0.01)])


def test_a_path_is_checked_between_its_waypoints(scene: PlanningScene) -> None:
    start, end = list(DOWN_RIGHT), list(DOWN_RIGHT)
    end[0] = 0.0  # swing the low reach from +x round to -y, through a box at -45°
    scene.add_object(box("post", 0.49 * math.cos(-math.pi / 4), 0.49 * math.sin(-math.pi / 4),
                         0.05, 0.08))
    assert scene.is_state_valid(start).valid and scene.is_state_valid(end).valid
    fine = scene.path_is_valid([start, end], resolution=0.01)
    assert not fine.valid and fine.segment == 0
    assert -math.pi / 2 < fine.state[0] < 0.0
    assert fine.validity.pairs() and all("post" in p for p in fine.validity.pairs())
    coarse = scene.path_is_valid([start, end], resolution=2.0)
    assert coarse.valid and coarse.states_checked == 2
    back = scene.path_is_valid([end, HOME, end], resolution=0.05)
    assert back.valid and back.states_checked == 1 + 2 * math.ceil(1.2 / 0.05)


def test_the_hot_check_returns_a_status_for_bad_input(scene: PlanningScene) -> None:
    assert "expected 6 finite positions" in scene.is_state_valid([0.0] * 5).reason
    assert not scene.is_state_valid([math.nan] * 6).valid
    assert not scene.path_is_valid([HOME], resolution=0.0).valid


def test_a_validity_checker_is_a_snapshot_of_the_scene(scene: PlanningScene) -> None:
    checker = scene.validity_checker()
    scene.add_object(box("box", 0.49, 0.0, 0.05, 0.1))
    assert checker.check(DOWN_RIGHT).valid
    assert not scene.validity_checker().check(DOWN_RIGHT).valid


def test_group_bounds_come_from_the_urdf_narrowed_by_joint_limits_yaml() -> None:
    limits = moveit_parameters("joint_limits.yaml")["robot_description_planning"]
    s = PlanningScene(gazebo_urdf(), srdf(), joint_limits=limits)
    assert s.group_joints == tuple(f"joint_{i}" for i in range(1, 7))
    joint_2 = s.bounds[1]
    assert (joint_2.lower, joint_2.upper) == pytest.approx((math.radians(-42), math.radians(90)))
    assert {b.max_velocity for b in s.bounds} == {1.0472}
    assert {b.max_acceleration for b in s.bounds} == {0.5236}
    assert PlanningScene(gazebo_urdf(), srdf()).bounds[0].max_acceleration is None
    gripper = PlanningScene(gazebo_urdf(), srdf(), group="ar_gripper", joint_limits=limits)
    assert gripper.group_joints == ("gripper_jaw1_joint",)
    assert gripper.bounds[0].max_velocity == 0.05  # narrower than the URDF's 1.0 m/s
    assert np.allclose(gripper.group_positions(), [0.0])


def test_bad_configuration_is_refused_with_what_is_valid() -> None:
    with pytest.raises(PlanningSceneError, match="no planning group 'arm'.*ar_manipulator"):
        PlanningScene(gazebo_urdf(), srdf(), group="arm")
    bad = {"joint_limits": {"joint_1": {"has_velocity_limits": True, "max_velocity": "fast"}}}
    with pytest.raises(PlanningSceneError, match=r"joint_limits\.joint_1\.max_velocity"):
        PlanningScene(gazebo_urdf(), srdf(), joint_limits=bad)
    s = PlanningScene(gazebo_urdf(), srdf())
    with pytest.raises(PlanningSceneError, match="unknown joints of the planning arm: joint_9"):
        s.set_positions({"joint_9": 0.0})
    with pytest.raises(PlanningSceneError, match="reserved"):
        s.add_object(box("link_3", 0, 0, 0, 0.1))
    with pytest.raises(PlanningSceneError, match="cylinder shape needs 2 dimensions"):
        Shape("cylinder", (0.1,))
    with pytest.raises(PlanningSceneError, match="no robot 'right'"):
        s.set_robot_positions("right", {"joint_1": 0.0})
