"""Offscreen pictures of a MuJoCo world: cameras, PNG bytes, MP4 files, and their errors."""

from __future__ import annotations

import io
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from ar4sim.sim.pose import Pose
from ar4sim.sim.render import (
    CameraPose,
    OffscreenRenderer,
    RenderError,
    VideoWriter,
    encode_png,
    gl_backend,
    write_png,
)
from ar4sim.sim.render_framing import fit_camera, visible_box

from .pictures import yellow_blobs, yellow_mask

# A yellow box at x = +0.5 m, a named camera looking at it from -y, and a GUI camera.
SCENE = """
<mujoco>
  <worldbody>
    <light pos="0 -1 3" dir="0 0.3 -1"/>
    <geom name="box" type="box" pos="0.5 0 0.1" size="0.1 0.1 0.1" rgba="1 1 0 1"/>
    <camera name="front" pos="0.5 -1.5 0.1" xyaxes="1 0 0 0 0 1"/>
    <camera name="gui" pos="0 -1.5 0.1" xyaxes="1 0 0 0 0 1"/>
  </worldbody>
</mujoco>
"""


@pytest.fixture(scope="module")
def scene() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def _centre_column(image: np.ndarray) -> float:
    blobs = yellow_blobs(image, min_pixels=20)
    assert len(blobs) == 1, blobs
    return blobs[0].centre


def _centre_row(image: np.ndarray) -> float:
    rows = np.nonzero(yellow_mask(image).any(axis=1))[0]
    assert rows.size, "no yellow in the picture"
    return float(rows.mean())


def test_cameras_see_the_box_where_it_is(scene: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    model, data = scene
    with OffscreenRenderer(model, 320, 240) as renderer:
        front = renderer.render(data, "front")
        gui = renderer.render(data, "gui")
        # Gazebo's convention: the camera looks along its +x; yaw pi/2 turns it to +y.
        posed = renderer.render(data, CameraPose.from_xyz_rpy(0.5, -1.5, 0.1, 0, 0, math.pi / 2))
        level = renderer.render(data, CameraPose.from_xyz_rpy(0.5, -1.5, 0.4, 0, 0, math.pi / 2))
        # Pitch turns the view down: 0.3 rad is past the box (0.2 rad below the level view).
        pitched = renderer.render(data, CameraPose.from_xyz_rpy(0.5, -1.5, 0.4, 0, 0.3,
                                                                math.pi / 2))
        # Roll about the view axis turns the picture: the box right of the middle goes
        # above or below it.
        rolled = renderer.render(data, CameraPose.from_xyz_rpy(0.0, -1.5, 0.1, math.pi / 2, 0,
                                                               math.pi / 2))
        away = renderer.render(data, CameraPose.from_xyz_rpy(0.5, -1.5, 0.1, 0, 0, -math.pi / 2))
    assert front.shape == (240, 320, 3) and front.dtype == np.uint8
    assert _centre_column(front) == pytest.approx(160, abs=4)
    # From x = 0 the box at x = 0.5 is right of the middle.
    assert _centre_column(gui) > 200
    assert _centre_column(posed) == pytest.approx(_centre_column(front), abs=2)
    assert _centre_row(level) > 120 > _centre_row(pitched)
    assert _centre_column(rolled) == pytest.approx(160, abs=6)
    assert abs(_centre_row(rolled) - 120) > 40
    assert yellow_blobs(away, min_pixels=20) == []


# Two yellow boxes 2 m apart on a ground plane, and a blue one hidden in the collision group.
TWO_BOXES = """
<mujoco>
  <worldbody>
    <light pos="0 -1 3" dir="0 0.3 -1"/>
    <geom name="ground" type="plane" size="0 0 1" rgba="0.3 0.3 0.3 1"/>
    <body pos="-1 0 0.2"><geom type="box" size="0.1 0.1 0.2" rgba="1 1 0 1"/></body>
    <body pos="1 0.3 0.1" euler="0 0 30">
      <geom type="box" size="0.15 0.1 0.1" rgba="1 1 0 1"/>
      <geom type="sphere" pos="0 0 3" size="0.1" group="3" rgba="0 0 1 1"/>
    </body>
  </worldbody>
</mujoco>
"""


def _project(pose: Pose, fovy_deg: float, aspect: float, points: np.ndarray) -> np.ndarray:
    """Return the points' picture coordinates, -1..1 across and up, seen from `pose`."""
    R = pose.rotation()
    relative = points - np.array(pose.position)
    forward, right, up = relative @ R[:, 0], relative @ -R[:, 1], relative @ R[:, 2]
    tan_v = math.tan(math.radians(fovy_deg) / 2)
    return np.stack([right / (forward * tan_v * aspect), up / (forward * tan_v)], axis=1)


@pytest.mark.parametrize("aspect", [16 / 9, 1.0, 0.5])
def test_the_framing_fits_the_box_centred_with_its_margin(aspect: float) -> None:
    lower, upper = np.array([-1.0, -0.4, 0.0]), np.array([1.2, 0.3, 0.9])
    pose = fit_camera(lower, upper, 45.0, aspect, margin=0.1)
    corners = np.array([[x, y, z] for x in (lower[0], upper[0]) for y in (lower[1], upper[1])
                        for z in (lower[2], upper[2])])
    seen = _project(pose, 45.0, aspect, corners)
    reach = np.abs(seen).max(axis=0)
    # Inside 1 - 2 * margin on both axes, touching it on one; centred on both.
    assert reach.max() == pytest.approx(0.8) and (reach <= 0.8 + 1e-9).all()
    assert seen.min(axis=0) == pytest.approx(-seen.max(axis=0))
    # It looks down from the front right, and at the box.
    assert pose.position[0] > upper[0] and pose.position[1] < lower[1]
    assert pose.position[2] > upper[2]


def test_the_default_camera_frames_every_model_but_planes_and_hidden_geoms() -> None:
    model = mujoco.MjModel.from_xml_string(TWO_BOXES)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    lower, upper = visible_box(model, data)
    # The plane and the collision-group sphere (at z = 3) are left out.
    assert lower == pytest.approx([-1.1, -0.1, 0.0], abs=1e-6)
    assert upper[2] == pytest.approx(0.4) and upper[0] > 1.1
    with OffscreenRenderer(model, 320, 180) as renderer:
        picture = renderer.render(data)
        assert renderer.framing(data) == CameraPose(
            fit_camera(lower, upper, float(model.vis.global_.fovy), 320 / 180))
    mask = yellow_mask(picture)
    rows, columns = np.nonzero(mask)
    # Both boxes, whole: clear of every edge.
    assert len(yellow_blobs(picture, min_pixels=20)) == 2
    assert rows.min() > 5 and rows.max() < 175 and columns.min() > 10 and columns.max() < 310


def test_unknown_camera_names_the_cameras(scene: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    model, data = scene
    with OffscreenRenderer(model, 64, 48) as renderer, pytest.raises(
        RenderError, match=r"no camera 'top'.*cameras: front, gui"
    ):
        renderer.render(data, "top")


def test_bad_sizes_and_backends_are_refused(scene: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    with pytest.raises(RenderError, match="outside 1..8192"):
        OffscreenRenderer(scene[0], 0, 10)
    with pytest.raises(RenderError, match="use one of egl, osmesa, glfw"):
        gl_backend({"MUJOCO_GL": "vulkan"})
    assert gl_backend({}) == "egl"


def test_png_round_trip_through_pillow(tmp_path: Path) -> None:
    from PIL import Image

    rng = np.random.default_rng(3)
    rgb = rng.integers(0, 256, (7, 5, 3), dtype=np.uint8)
    rgba = rng.integers(0, 256, (4, 9, 4), dtype=np.uint8)
    np.testing.assert_array_equal(np.asarray(Image.open(io.BytesIO(encode_png(rgb)))), rgb)
    np.testing.assert_array_equal(np.asarray(Image.open(io.BytesIO(encode_png(rgba)))), rgba)
    path = write_png(tmp_path / "x.png", rgb)
    np.testing.assert_array_equal(np.asarray(Image.open(path)), rgb)
    with pytest.raises(RenderError, match=r"\(h, w, 3\) or \(h, w, 4\) uint8"):
        encode_png(np.zeros((4, 4), dtype=np.uint8))
    with pytest.raises(RenderError, match="cannot write"):
        write_png(tmp_path / "missing" / "x.png", rgb)


def test_video_frames_come_back_from_the_file(tmp_path: Path) -> None:
    import imageio_ffmpeg

    out = tmp_path / "v.mp4"
    with VideoWriter(out, 64, 48, fps=12) as video:
        for level in range(12):
            video.append(np.full((48, 64, 3), level * 20, dtype=np.uint8))
        with pytest.raises(RenderError, match="does not match"):
            video.append(np.zeros((10, 10, 3), dtype=np.uint8))
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == 12 and seconds == pytest.approx(1.0, abs=0.1)
    reader = imageio_ffmpeg.read_frames(str(out))
    next(reader)
    levels = [np.frombuffer(f, np.uint8).mean() for f in reader]
    assert levels == sorted(levels) and levels[-1] - levels[0] > 150


def test_the_world_files_background_fills_what_no_geom_covers() -> None:
    from ar4sim.sim.sdf import parse_world

    world = parse_world(
        "<sdf version='1.6'><world name='w'><scene><background>0.2 0.4 0.6 1</background>"
        "</scene></world></sdf>",
        source="inline.world",
    )
    model = world.spec.compile()
    with OffscreenRenderer(model, 64, 48) as renderer:
        image = renderer.render(mujoco.MjData(model))
    assert np.allclose(image[24, 32], [51, 102, 153], atol=2)
