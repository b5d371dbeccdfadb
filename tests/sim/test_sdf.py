"""SDF worlds load into MuJoCo with their physics, lights, models and includes."""

from __future__ import annotations

import math
import struct
from pathlib import Path

import mujoco
import numpy as np
import pytest

from ar4sim.sim.errors import SimError, WorldFileError
from ar4sim.sim.sdf import add_model, load_world, parse_world

EMPTY_WORLD = """<?xml version="1.0"?>
<sdf version="1.6">
  <world name="default">
    <physics name="1ms" type="ignored">
      <max_step_size>0.001</max_step_size>
      <real_time_factor>1.0</real_time_factor>
    </physics>
    <gravity>0 0 0</gravity>
    <light type="directional" name="sun">
      <cast_shadows>true</cast_shadows>
      <pose>0 0 10 0 0 0</pose>
      <diffuse>0.8 0.8 0.8 1</diffuse>
      <direction>-0.5 0.1 -0.9</direction>
    </light>
    <scene><background>0.8 0.8 0.8 1</background></scene>
    <gui><camera name="user_camera"><pose>0 -0.8 0.6 0 0.5 1.57</pose></camera></gui>
  </world>
</sdf>
"""


def _world(body: str, header: str = "") -> str:
    return f'<sdf version="1.6"><world name="w">{header}{body}</world></sdf>'


def test_empty_world_settings_reach_the_compiled_model() -> None:
    world = parse_world(EMPTY_WORLD)
    model = world.spec.compile()
    assert world.name == "default"
    assert world.step_size_s == pytest.approx(0.001)
    assert world.real_time_factor == pytest.approx(1.0)
    assert model.opt.timestep == pytest.approx(0.001)
    np.testing.assert_allclose(model.opt.gravity, [0, 0, 0])
    assert model.nlight == 1
    assert model.light_type[0] == mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    assert bool(model.light_castshadow[0])
    direction = np.array([-0.5, 0.1, -0.9]) / np.linalg.norm([-0.5, 0.1, -0.9])
    np.testing.assert_allclose(model.light_dir[0], direction, atol=1e-9)
    np.testing.assert_allclose(model.light_pos[0], [0, 0, 10])
    np.testing.assert_allclose(model.light_diffuse[0], [0.8, 0.8, 0.8])
    assert world.background_rgba == (0.8, 0.8, 0.8, 1.0)
    assert world.warnings == []


def test_gui_camera_looks_where_gazebo_looks() -> None:
    model = parse_world(EMPTY_WORLD).spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    cam = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "gui")
    forward = -data.cam_xmat[cam].reshape(3, 3)[:, 2]
    # Gazebo's camera looks along its +x: yaw 1.57 turns it to +y, pitch 0.5 tilts it down.
    expected = np.array([math.cos(0.5) * math.cos(1.57), math.cos(0.5) * math.sin(1.57),
                         -math.sin(0.5)])
    np.testing.assert_allclose(forward, expected, atol=1e-6)
    np.testing.assert_allclose(data.cam_xpos[cam], [0, -0.8, 0.6])


def test_default_gravity_and_old_physics_gravity() -> None:
    assert parse_world(_world("")).gravity == (0.0, 0.0, -9.8)
    old = _world("<physics><gravity>0 0 -1.6</gravity><max_step_size>0.002</max_step_size>"
                 "<real_time_factor>0</real_time_factor></physics>")
    world = parse_world(old)
    assert world.gravity == (0.0, 0.0, -1.6)
    assert world.step_size_s == 0.002
    assert world.real_time_factor == 0.0


BOX_MODEL = """
<model name="crate">
  <pose>1 2 0.5 0 0 1.5707963267948966</pose>
  <link name="body">
    <inertial><mass>2.0</mass><inertia><ixx>0.1</ixx><iyy>0.2</iyy><izz>0.3</izz></inertia>
    </inertial>
    <collision name="c"><geometry><box><size>0.2 0.4 0.6</size></box></geometry></collision>
    <visual name="v"><geometry><box><size>0.2 0.4 0.6</size></box></geometry>
      <material><diffuse>1 0 0 1</diffuse></material></visual>
  </link>
</model>
"""


def test_dynamic_box_model_falls_and_static_shapes_stay() -> None:
    shapes = """
    <include><uri>model://ground_plane</uri></include>
    <model name="post"><static>true</static><pose>0 0 0.5 0 0 0</pose><link name="l">
      <collision name="c"><geometry><cylinder><radius>0.05</radius><length>1</length></cylinder>
      </geometry></collision>
      <visual name="s"><pose>0 0 0.6 0 0 0</pose><geometry><sphere><radius>0.1</radius></sphere>
      </geometry></visual></link></model>
    """
    world = parse_world(_world(BOX_MODEL + shapes))
    model = world.spec.compile()
    data = mujoco.MjData(model)
    names = [m.name for m in world.models]
    assert names == ["crate", "ground_plane", "post"]
    crate = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "crate::body")
    assert model.body_mass[crate] == pytest.approx(2.0)
    np.testing.assert_allclose(sorted(model.body_inertia[crate]), [0.1, 0.2, 0.3])
    assert model.nq == 7  # only the crate is free
    box = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "crate::body::c")
    np.testing.assert_allclose(model.geom_size[box], [0.1, 0.2, 0.3])
    visual = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "crate::body::v")
    assert model.geom_contype[visual] == 0 and model.geom_conaffinity[visual] == 0
    np.testing.assert_allclose(model.geom_rgba[visual], [1, 0, 0, 1])
    plane = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "ground_plane::link::collision")
    assert model.geom_type[plane] == mujoco.mjtGeom.mjGEOM_PLANE
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.xpos[crate], [1, 2, 0.5], atol=1e-12)
    for _ in range(1500):
        mujoco.mj_step(model, data)
    # Gravity pulls the crate onto the ground plane: it rests with its half-height 0.3 m up.
    assert data.xpos[crate][2] == pytest.approx(0.3, abs=0.01)
    post = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "post::l")
    np.testing.assert_allclose(data.xpos[post], [0, 0, 0.5])


def test_joints_nest_links_and_keep_axis_and_limits() -> None:
    arm = """
    <model name="arm"><link name="base"><pose>0 0 1 0 0 0</pose></link>
      <link name="tip"><pose>0 0 1.5 0 0 0</pose>
        <collision name="c"><geometry><capsule><radius>0.02</radius><length>0.3</length>
        </capsule></geometry></collision></link>
      <joint name="fix" type="fixed"><parent>world</parent><child>base</child></joint>
      <joint name="hinge" type="revolute"><parent>base</parent><child>tip</child>
        <axis><xyz>0 1 0</xyz><limit><lower>-1</lower><upper>2</upper></limit></axis></joint>
    </model>"""
    world = parse_world(_world(arm))
    model = world.spec.compile()
    assert model.njnt == 1
    j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "arm::hinge")
    np.testing.assert_allclose(model.jnt_axis[j], [0, 1, 0])
    np.testing.assert_allclose(model.jnt_range[j], [-1, 2])
    tip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "arm::tip")
    base = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "arm::base")
    assert model.body_parentid[tip] == base
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.xpos[tip], [0, 0, 1.5])


def _write_stl(path: Path) -> None:
    """Write a binary STL tetrahedron of 0.1 m edges."""
    v = [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1)]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    out = bytearray(80) + struct.pack("<I", len(faces))
    for f in faces:
        out += struct.pack("<3f", 0, 0, 0)
        for i in f:
            out += struct.pack("<3f", *v[i])
        out += b"\0\0"
    path.write_bytes(bytes(out))


def test_include_from_resource_path_with_mesh_and_overrides(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    model_dir = tmp_path / "models" / "tetra"
    (model_dir / "meshes").mkdir(parents=True)
    _write_stl(model_dir / "meshes" / "t.stl")
    (model_dir / "model.config").write_text(
        "<model><name>tetra</name><sdf version='1.6'>tetra.sdf</sdf></model>"
    )
    (model_dir / "tetra.sdf").write_text(
        "<sdf version='1.6'><model name='tetra'><link name='l'><collision name='c'><geometry>"
        "<mesh><uri>model://tetra/meshes/t.stl</uri><scale>2 2 2</scale></mesh></geometry>"
        "</collision></link></model></sdf>"
    )
    monkeypatch.setenv("GZ_SIM_RESOURCE_PATH", str(tmp_path / "models"))
    text = _world("<include><uri>model://tetra</uri><name>t1</name><static>true</static>"
                  "<pose>0 0 2 0 0 0</pose></include>"
                  "<include><uri>model://tetra</uri><name>t2</name></include>")
    world_file = tmp_path / "w.world"
    world_file.write_text(text)
    world = load_world(world_file)
    model = world.spec.compile()
    assert [m.name for m in world.models] == ["t1", "t2"]
    assert [m.static for m in world.models] == [True, False]
    assert model.nmesh == 2
    assert model.nq == 7
    # Scale 2 doubles the tetrahedron's longest edge, 0.1·√2 m (MuJoCo re-centres the vertices).
    vert = model.mesh_vert[model.mesh_vertadr[0]: model.mesh_vertadr[0] + model.mesh_vertnum[0]]
    longest = max(np.linalg.norm(a - b) for a in vert for b in vert)
    assert longest == pytest.approx(0.2 * math.sqrt(2), rel=1e-5)
    t1 = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "t1::l")
    np.testing.assert_allclose(model.body_pos[t1], [0, 0, 2])


def test_relative_include_file_and_sun_builtin(tmp_path: Path) -> None:
    (tmp_path / "crate.sdf").write_text(f"<sdf version='1.6'>{BOX_MODEL}</sdf>")
    (tmp_path / "w.sdf").write_text(_world(
        "<include><uri>crate.sdf</uri></include><include><uri>model://sun</uri></include>"
        "<include><uri>https://fuel.gazebosim.org/1.0/OpenRobotics/models/Ground Plane</uri>"
        "</include>"))
    world = load_world(tmp_path / "w.sdf", search_paths=[])
    model = world.spec.compile()
    assert [m.name for m in world.models] == ["crate", "ground_plane"]
    assert model.nlight == 1


def test_add_model_places_a_renamed_copy() -> None:
    world = parse_world(_world(BOX_MODEL))
    from ar4sim.sim.pose import Pose

    info = add_model(world.spec, f"<sdf version='1.6'>{BOX_MODEL}</sdf>", name="crate2",
                     pose=Pose((5.0, 0.0, 1.0)))
    assert info.name == "crate2" and info.canonical_body == "crate2::body"
    model = world.spec.compile()
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "crate2::body")
    np.testing.assert_allclose(model.body_pos[body], [5, 0, 1])
    with pytest.raises(WorldFileError, match="already in the world"):
        add_model(world.spec, BOX_MODEL, name="crate2")


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        ("<sdf version='1.6'>\n<world name='w'>\n<model name='m'>\n</world></sdf>", 4,
         "not well-formed XML"),
        ("<sdf version='1.6'>\n<world name='w'>\n<physics>\n<max_step_size>fast</max_step_size>"
         "</physics></world></sdf>", 4, "needs 1 finite numbers, got 'fast'"),
        ("<sdf><world name='w'>\n<physics><max_step_size>0</max_step_size></physics>"
         "</world></sdf>", 2, "must be > 0"),
        ("<sdf><world name='w'>\n\n<model name='m'><link name='l'><collision name='c'>"
         "<geometry><cone/></geometry></collision></link></model></world></sdf>", 3,
         "geometry <cone> is not one of: box, cylinder"),
        ("<sdf><world name='w'><light type='laser' name='x'/></world></sdf>", 1,
         "light type 'laser' is not one of: directional, point, spot"),
        ("<sdf><world name='w'>\n<include><uri>model://nowhere</uri></include></world></sdf>", 2,
         "model 'nowhere' not found"),
        ("<sdf><world name='w'><model name='m'><link name='l'/>\n<joint name='j' type='screw'>"
         "<parent>world</parent><child>l</child></joint></model></world></sdf>", 2,
         "joint type 'screw' is not one of"),
        ("<sdf><world name='w'><model name='m'><link name='l'><collision name='c'><geometry>\n"
         "<mesh><uri>x.dae</uri></mesh></geometry></collision></link></model></world></sdf>", 2,
         "is not a format MuJoCo reads"),
        ("<robot name='r'/>", 1, "expected <sdf> holding a <world>"),
    ],
)
def test_bad_world_files_name_file_and_line(text: str, line: int, message: str) -> None:
    with pytest.raises(WorldFileError) as info:
        parse_world(text, source="bad.world", search_paths=[])
    assert info.value.source == "bad.world"
    assert info.value.line == line
    assert message in str(info.value)
    assert str(info.value).startswith(f"bad.world:{line}: ")
    assert isinstance(info.value, SimError)


def test_missing_world_file_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(WorldFileError, match="cannot read the world file"):
        load_world(tmp_path / "absent.world")


def test_unknown_world_element_is_a_warning_with_line() -> None:
    world = parse_world(_world("\n<teapot/>"), source="w.sdf")
    assert world.warnings == ["w.sdf:2: <teapot> in <world> is not simulated; it was skipped"]


def test_links_of_one_model_do_not_collide_unless_self_collide() -> None:
    two = """<model name="m"><link name="a"><collision name="c"><geometry><sphere>
    <radius>0.1</radius></sphere></geometry></collision></link><link name="b">
    <collision name="c"><geometry><sphere><radius>0.1</radius></sphere></geometry></collision>
    </link>{extra}</model>"""
    apart = parse_world(_world(two.format(extra="")))
    assert len(apart.spec.excludes) == 1
    together = parse_world(_world(two.format(extra="<self_collide>true</self_collide>")))
    assert len(together.spec.excludes) == 0
    nested = parse_world(_world(two.format(extra="\n<model name='inner'/>")), source="n.sdf")
    assert nested.warnings == [
        "n.sdf:5: <model> inside model 'm' (a nested model) is not simulated; it was skipped"]
