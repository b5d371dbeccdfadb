"""Adding an arm to a world that is simulating keeps the state of the arm already there."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from ar4sim.description.errors import DescriptionError
from ar4sim.description.mjspec import attach_robot, robot_names
from ar4sim.description.running import add_robot_to_running, copy_state_by_name

from .ar4_files import gazebo_urdf, srdf
from .mujoco_rig import At, world_spec


def test_adding_a_robot_keeps_the_other_robots_state() -> None:
    spec = world_spec(-9.81)
    attach_robot(spec, gazebo_urdf("mk3", "/left"), "left/", At((-0.5, 0, 0)), srdf("mk3"))
    m = spec.compile()
    d = mujoco.MjData(m)
    d.actuator("left/joint_2").ctrl = 0.6
    d.actuator("left/gripper_jaw1_joint").ctrl = 0.01
    mujoco.mj_step(m, d, nstep=300)  # mid-motion: the set-point is still slewing
    before = {
        name: (d.joint(name).qpos.copy(), d.joint(name).qvel.copy())
        for name in (m.joint(i).name for i in range(m.njnt))
    }
    act_before = {m.actuator(i).name: d.act[m.actuator_actadr[i]] for i in range(m.nu)}
    ctrl_before = d.ctrl.copy()
    assert abs(before["left/joint_2"][1][0]) > 0.5

    m2, d2 = add_robot_to_running(
        m, d, spec, gazebo_urdf("mk3", "/right"), "right/", At((0.5, 0, 0)), srdf("mk3")
    )
    assert m2.njnt == 2 * m.njnt and m2.nu == 2 * m.nu
    right = robot_names(gazebo_urdf("mk3", "/right"), "right/")
    assert m2.joint(right.joints["joint_1"]).name == "right/joint_1"
    assert m2.actuator(right.actuators["gripper_jaw1_joint"]).name == "right/gripper_jaw1_joint"
    assert d2.time == d.time
    for name, (qpos, qvel) in before.items():
        assert np.array_equal(d2.joint(name).qpos, qpos), name
        assert np.array_equal(d2.joint(name).qvel, qvel), name
    for name, act in act_before.items():
        assert d2.act[m2.actuator_actadr[m2.actuator(name).id]] == act
        assert d2.actuator(name).ctrl[0] == ctrl_before[m.actuator(name).id]
    assert d2.joint("right/joint_2").qpos[0] == 0.0
    # And the motion goes on where it was.
    mujoco.mj_step(m2, d2, nstep=1500)
    assert d2.joint("left/joint_2").qpos[0] == pytest.approx(0.6, abs=1e-3)
    assert abs(d2.joint("right/joint_2").qpos[0]) < 1e-3


def test_copy_skips_names_the_new_model_lacks() -> None:
    a = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body><joint name="j"/><geom size="0.1"/></body>'
        '<body pos="1 0 0"><joint name="k" type="slide"/><geom size="0.1"/></body>'
        "</worldbody></mujoco>"
    )
    b = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body pos="1 0 0"><joint name="k" type="slide"/>'
        '<geom size="0.1"/></body></worldbody></mujoco>'
    )
    da, db = mujoco.MjData(a), mujoco.MjData(b)
    da.qpos[:] = [0.3, 0.7]
    da.qvel[:] = [1.0, 2.0]
    assert copy_state_by_name(a, da, b, db) == ["k"]
    assert db.qpos[0] == 0.7 and db.qvel[0] == 2.0


def test_a_robot_that_cannot_be_added_leaves_the_world_as_it_was() -> None:
    spec = world_spec(0.0)
    m = spec.compile()
    d = mujoco.MjData(m)
    broken = gazebo_urdf("mk3").replace('<mass value="0.88065"/>', '<mass value="-1"/>')
    with pytest.raises(DescriptionError, match="mass >= 0"):
        add_robot_to_running(m, d, spec, broken, "x/")
    assert len(spec.bodies) == 1
    assert spec.compile().nbody == 1


def test_a_robot_that_does_not_compile_is_taken_out_again() -> None:
    spec = world_spec(0.0)
    attach_robot(spec, gazebo_urdf("mk3"), "left/", At((-0.5, 0, 0)), srdf("mk3"))
    m = spec.compile()
    d = mujoco.MjData(m)
    d.qpos[0] = 0.25
    # Principal moments that break the triangle inequality: not a rigid body.
    broken = gazebo_urdf("mk3").replace(
        'ixx="0.0034" ixy="0.00042296" ixz="-0.00089231" iyy="0.0041778" iyz="0.0010848" '
        'izz="0.0027077"',
        'ixx="1" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"',
    )
    assert broken != gazebo_urdf("mk3")
    with pytest.raises(DescriptionError, match="does not compile with robot 'right/'"):
        add_robot_to_running(m, d, spec, broken, "right/", At((0.5, 0, 0)), srdf("mk3"))
    again = spec.compile()
    assert (again.nbody, again.njnt, again.nu, again.neq, again.nexclude) == (
        m.nbody, m.njnt, m.nu, m.neq, m.nexclude
    )
    assert d.qpos[0] == 0.25
