"""The AR4 in MuJoCo: inertials, ranges, servos, mimic, excludes, two arms holding still."""

from __future__ import annotations

import math
import struct
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np
import pytest

from ar4sim.description.errors import DescriptionFileError, InvalidModelError
from ar4sim.description.mjspec import add_robot_to_spec, attach_robot, robot_spec
from ar4sim.description.urdf import parse_urdf

from .ar4_files import expand, gazebo_urdf, srdf
from .mujoco_rig import At, empty_world_gravity_z, set_joint, two_arms, world_spec

ARM = [f"joint_{i}" for i in range(1, 7)]
UPRIGHT = {"joint_1": 0.3, "joint_2": -0.087, "joint_3": -1.4, "joint_4": 0.5, "joint_5": 0.4,
           "joint_6": 0.2}


def test_inertials_are_taken_exactly() -> None:
    urdf = parse_urdf(gazebo_urdf("mk3"))
    m = robot_spec(urdf).compile()
    for name, link in urdf.links.items():
        if link.inertial is None:
            continue
        body = m.body(name)
        assert body.mass[0] == pytest.approx(link.inertial.mass, rel=1e-12)
        assert np.allclose(body.ipos, link.inertial.origin.xyz, atol=1e-12)
        i = link.inertial.inertia
        tensor = np.array([[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]])
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, body.iquat)
        rot = rot.reshape(3, 3)
        rebuilt = rot @ np.diag(body.inertia) @ rot.T
        assert np.allclose(rebuilt, tensor, rtol=1e-9, atol=1e-15), name


def test_ranges_actuators_and_mimic() -> None:
    urdf = parse_urdf(gazebo_urdf("mk1"))
    m = robot_spec(urdf, srdf("mk1")).compile()
    for name in ARM + ["gripper_jaw1_joint", "gripper_jaw2_joint"]:
        limit = urdf.joints[name].limit
        assert limit is not None
        assert tuple(m.joint(name).range) == (limit.lower, limit.upper)
    assert m.njnt == 8 and m.nu == m.nactuator == 7
    assert {m.actuator(i).name for i in range(m.nu)} == set(ARM) | {"gripper_jaw1_joint"}
    assert m.neq == 1
    assert m.eq_type[0] == mujoco.mjtEq.mjEQ_JOINT
    assert m.joint(m.eq_obj1id[0]).name == "gripper_jaw2_joint"
    assert m.joint(m.eq_obj2id[0]).name == "gripper_jaw1_joint"
    assert list(m.eq_data[0][:2]) == [0.0, 1.0]
    assert m.nexclude == 14


def test_an_srdf_for_other_names_is_refused() -> None:
    with pytest.raises(InvalidModelError, match="'left_joint_1'"):
        robot_spec(gazebo_urdf("mk3"), srdf("mk3", tf_prefix="left_"))


def test_velocity_only_joint_gets_a_velocity_servo() -> None:
    urdf = parse_urdf(gazebo_urdf("mk3"))
    arm = urdf.ros2_control[0]
    joint_1 = arm.joints[0]
    only_velocity = replace(joint_1, command_interfaces=joint_1.command_interfaces[1:])
    changed = replace(urdf, ros2_control=(replace(arm, joints=(only_velocity, *arm.joints[1:])),
                                          urdf.ros2_control[1]))
    m = robot_spec(changed).compile()
    a = m.actuator("joint_1")
    assert m.actuator_gaintype[a.id] == mujoco.mjtGain.mjGAIN_FIXED
    assert m.actuator_biastype[a.id] == mujoco.mjtBias.mjBIAS_AFFINE
    assert m.actuator_biasprm[a.id][1] == 0.0 and m.actuator_biasprm[a.id][2] < 0
    assert tuple(m.actuator_ctrlrange[a.id]) == (-1.0472, 1.0472)


def test_two_arms_in_the_empty_world_stay_put_for_a_minute() -> None:
    gravity_z = empty_world_gravity_z()
    assert gravity_z == 0.0
    _, m, d, left, right = two_arms(gravity_z)
    assert left.root_body == "left/base_link" and right.root_body == "right/base_link"
    mujoco.mj_forward(m, d)
    assert d.ncon == 0, "the arms touch themselves or each other at home"
    assert np.allclose(d.body("left/base_link").xpos, [-0.5, 0, 0])
    assert np.allclose(d.body("right/base_link").xpos, [0.5, 0, 0])
    start = d.qpos.copy()
    for _ in range(60):
        mujoco.mj_step(m, d, nstep=1000)
    assert d.time == pytest.approx(60.0)
    assert np.abs(d.qpos - start).max() < 1e-9
    assert d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number == 0


def test_two_arms_under_gravity_are_held_by_their_servos() -> None:
    _, m, d, _, _ = two_arms(gravity_z=-9.81)
    for prefix in ("left/", "right/"):
        for name, value in UPRIGHT.items():
            set_joint(m, d, prefix + name, value)
    worst = 0.0
    for _ in range(200):
        mujoco.mj_step(m, d, nstep=50)
        for prefix in ("left/", "right/"):
            for name, value in UPRIGHT.items():
                worst = max(worst, abs(float(d.joint(prefix + name).qpos[0]) - value))
    assert worst < 1e-3, f"sagged {worst} rad"
    assert d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number == 0


def test_servo_respects_the_velocity_limit_and_reaches_the_target() -> None:
    _, m, d, _, _ = two_arms(gravity_z=-9.81)
    d.actuator("left/joint_2").ctrl = 1.2
    fastest = 0.0
    for _ in range(2500):
        mujoco.mj_step(m, d)
        fastest = max(fastest, abs(float(d.joint("left/joint_2").qvel[0])))
    assert 1.0 < fastest <= 1.0472 * 1.01
    assert d.joint("left/joint_2").qpos[0] == pytest.approx(1.2, abs=1e-3)
    assert abs(d.joint("right/joint_2").qpos[0]) < 1e-3


def test_mimic_jaw_follows() -> None:
    _, m, d, _, _ = two_arms()
    d.actuator("right/gripper_jaw1_joint").ctrl = 0.014
    mujoco.mj_step(m, d, nstep=500)
    jaw1 = float(d.joint("right/gripper_jaw1_joint").qpos[0])
    jaw2 = float(d.joint("right/gripper_jaw2_joint").qpos[0])
    assert jaw1 == pytest.approx(0.014, abs=1e-4)
    assert jaw2 == pytest.approx(jaw1, abs=1e-4)
    gap = np.linalg.norm(d.body("right/gripper_jaw1_link").xpos - d.body(
        "right/gripper_jaw2_link").xpos)
    assert gap == pytest.approx(2 * jaw1, abs=2e-4)
    assert d.joint("left/gripper_jaw2_joint").qpos[0] == pytest.approx(0.0, abs=1e-6)


def test_add_robot_to_spec_returns_the_root_body_under_the_name() -> None:
    spec = world_spec(0.0)
    root = add_robot_to_spec(spec, gazebo_urdf("mk2"), name="/left_arm", pose=At((0, 1, 0)))
    assert root == "/left_arm/base_link"
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert np.allclose(d.body(root).xpos, [0, 1, 0])
    with pytest.raises(InvalidModelError, match="already has bodies named /left_arm/base_link"):
        add_robot_to_spec(spec, gazebo_urdf("mk2"), name="/left_arm")


def test_a_turned_mount_pose_turns_the_arm() -> None:
    spec = world_spec(0.0)
    half = math.sqrt(0.5)
    placed = attach_robot(spec, gazebo_urdf("mk3"), "r/", At((0, 0, 1), (half, 0, 0, half)))
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    # The shoulder sits at -y of the base (joint_1 turns link_1 over); a quarter turn about z
    # carries -y onto the world's +x.
    shoulder = d.body(placed.bodies["link_2"]).xpos
    assert shoulder[0] == pytest.approx(0.0642, abs=1e-4)
    assert shoulder[1] == pytest.approx(0.0, abs=1e-4)
    assert shoulder[2] == pytest.approx(1.16977, abs=1e-4)


def write_box_stl(path: Path, half: float) -> None:
    """Write a binary STL cube of half-size `half` (m)."""
    corners = np.array([[x, y, z] for x in (-half, half) for y in (-half, half)
                        for z in (-half, half)])
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    data = bytearray(80) + struct.pack("<I", len(faces))
    for a, b, c in faces:
        data += struct.pack("<3f", 0, 0, 0)
        for i in (a, b, c):
            data += struct.pack("<3f", *corners[i])
        data += struct.pack("<H", 0)
    path.write_bytes(bytes(data))


def test_user_meshes_replace_the_primitives(tmp_path: Path) -> None:
    links = ["base_link"] + [f"link_{i}" for i in range(1, 7)] + [
        "gripper_base_link", "gripper_jaw1_link", "gripper_jaw2_link"]
    for name in links:
        write_box_stl(tmp_path / f"{name}.stl", 0.01)
    urdf = parse_urdf(gazebo_urdf_with_meshes(tmp_path))
    shapes = [s for link in urdf.links.values() for s in link.visuals + link.collisions]
    assert shapes and {s.geometry.kind for s in shapes} == {"mesh"}
    m = robot_spec(urdf).compile()
    assert m.nmesh == 2 * len(links)
    assert m.body("link_2").mass[0] == 0.57738


def test_a_missing_user_mesh_names_the_file(tmp_path: Path) -> None:
    urdf = parse_urdf(gazebo_urdf_with_meshes(tmp_path))
    with pytest.raises(DescriptionFileError, match=r"mesh file not found: .*base_link\.stl"):
        robot_spec(urdf)


def gazebo_urdf_with_meshes(folder: Path) -> str:
    return expand("ar_gazebo.urdf.xacro", (("ar_model", "mk3"), ("mesh_dir", str(folder))))


def test_a_moving_link_without_inertial_is_refused() -> None:
    text = gazebo_urdf("mk3")
    start = text.index('<link name="link_3">')
    inertial_end = text.index("</inertial>", start) + len("</inertial>")
    inertial_start = text.index("<inertial>", start)
    stripped = text[:inertial_start] + text[inertial_end:]
    with pytest.raises(InvalidModelError, match="link 'link_3' moved by joint 'joint_3'"):
        robot_spec(parse_urdf(stripped))
