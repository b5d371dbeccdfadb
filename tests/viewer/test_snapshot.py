"""`ar4sim snapshot` and `record-video` against a running world in another process."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from .pictures import blob_rows, yellow_blobs, yellow_mask

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
AR4SIM = [sys.executable, "-m", "ar4sim"]

pytestmark = pytest.mark.timeout(120)


class WorldProcess:
    def __init__(self) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, str(HERE / "world_peer.py")], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=REPO,
            env=dict(os.environ),
        )

    def expect(self, word: str) -> None:
        assert self.proc.stdout is not None
        seen = []
        for line in self.proc.stdout:
            seen.append(line)
            if line.strip() == word:
                return
        raise AssertionError(f"the world process ended before '{word}': {''.join(seen)[-2000:]}")

    def send(self, line: str) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()

    def close(self) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


@pytest.fixture(scope="module")
def world() -> Iterator[WorldProcess]:
    process = WorldProcess()
    try:
        process.expect("ready")
        yield process
    finally:
        process.close()


def _ar4sim(*args: str, timeout_s: float = 60.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*AR4SIM, *args], capture_output=True, text=True, timeout=timeout_s,
                          cwd=REPO, env=dict(os.environ))


def _read_png(path: Path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"))


def test_the_default_snapshot_shows_both_arms_whole(world: WorldProcess, tmp_path: Path) -> None:
    out = tmp_path / "x.png"
    done = _ar4sim("snapshot", "-o", str(out))
    assert done.returncode == 0, done.stderr
    assert "world 'default'" in done.stdout
    picture = _read_png(out)
    assert picture.shape == (720, 1280, 3)
    height, width = picture.shape[:2]
    # Nothing yellow within 3 % of any edge: no arm is cut by the picture's border.
    rows, columns = round(0.03 * height), round(0.03 * width)
    mask = yellow_mask(picture)
    assert not mask[:rows].any() and not mask[-rows:].any()
    assert not mask[:, :columns].any() and not mask[:, -columns:].any()
    blobs = yellow_blobs(picture)
    assert len(blobs) == 2, blobs
    for blob in blobs:
        top, bottom = blob_rows(picture, blob)
        assert columns <= blob.first and blob.last < width - columns, blob
        assert rows <= top and bottom < height - rows, (blob, top, bottom)
        # A whole arm, not a sliver: a good share of the picture, base to gripper.
        assert blob.pixels > 0.01 * height * width, blob
        assert bottom - top > 0.2 * height and blob.last - blob.first > 0.1 * width, blob


def test_snapshot_from_the_world_files_gui_camera(world: WorldProcess, tmp_path: Path) -> None:
    out = tmp_path / "x.png"
    done = _ar4sim("snapshot", "--camera", "gui", "-o", str(out))
    assert done.returncode == 0, done.stderr
    blobs = yellow_blobs(_read_png(out))
    assert len(blobs) == 2, blobs
    assert blobs[0].last < 640 < blobs[1].first


def test_snapshot_from_a_pose_and_the_arm_turning(world: WorldProcess, tmp_path: Path) -> None:
    # From behind the arms, high up, looking down the +y axis at them.
    pose = ["0", "-2.2", "1.2", "0", "0.45", "1.5708"]
    before, after = tmp_path / "before.png", tmp_path / "after.png"
    done = _ar4sim("snapshot", "--pose", *pose, "--width", "640", "--height", "480", "-o",
                   str(before))
    assert done.returncode == 0, done.stderr
    world.send("turn")
    world.expect("turned")
    done = _ar4sim("snapshot", "--pose", *pose, "--width", "640", "--height", "480", "-o",
                   str(after))
    assert done.returncode == 0, done.stderr
    first, second = yellow_blobs(_read_png(before)), yellow_blobs(_read_png(after))
    assert len(first) == 2 and len(second) == 2, (first, second)
    # The left arm turned; the right one did not.
    assert (first[0].first, first[0].last) != (second[0].first, second[0].last)
    assert abs(first[1].first - second[1].first) <= 1 and abs(first[1].last - second[1].last) <= 1


def test_snapshot_errors_name_what_is_valid(world: WorldProcess, tmp_path: Path) -> None:
    done = _ar4sim("snapshot", "--camera", "nope", "-o", str(tmp_path / "x.png"))
    assert done.returncode != 0
    assert "no camera 'nope'" in done.stderr and "gui" in done.stderr
    done = _ar4sim("snapshot", "--world", "elsewhere", "--timeout", "0.5", "-o",
                   str(tmp_path / "x.png"))
    assert done.returncode != 0
    assert "world 'elsewhere'" in done.stderr and "default" in done.stderr


WROTE_VIDEO = re.compile(
    r"\((\d+) frames at (\S+) fps, \d+x\d+: (\S+) s of world 'default', t=(\S+) to (\S+) s, "
    r"drawn (\d+) times in (\S+) s of wall time\)"
)


def test_record_video_plays_as_long_as_the_world_ran(world: WorldProcess, tmp_path: Path) -> None:
    import imageio_ffmpeg

    out = tmp_path / "out.mp4"
    world.send("run")
    world.expect("running")
    try:
        done = _ar4sim("record-video", "--duration", "3", "--width", "320", "--height", "240",
                       "-o", str(out))
    finally:
        world.send("pause")
        world.expect("paused")
    assert done.returncode == 0, done.stderr
    match = WROTE_VIDEO.search(done.stdout)
    assert match, done.stdout
    frames, fps, world_s, start_s, end_s, drawn, wall_s = (
        float(value) for value in match.groups())
    assert (frames, fps) == (90, 30)
    assert world_s == pytest.approx(3.0, abs=1 / 30)
    assert end_s - start_s == pytest.approx(3.0, abs=1 / 30)
    # The world runs at real time here: recording 3 s of it takes about 3 s, however many
    # pictures were drawn in that time.
    assert wall_s == pytest.approx(3.0, abs=0.5) and drawn >= 2
    # The file plays for 3 s, one frame either way.
    counted, seconds = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert counted == 90
    assert seconds == pytest.approx(3.0, abs=1 / 30)
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    assert meta["size"] == (320, 240) and meta["fps"] == pytest.approx(30)
    first = np.frombuffer(next(reader), dtype=np.uint8).reshape(240, 320, 3)
    assert len(yellow_blobs(first, min_pixels=50)) == 2, "the video's first frame shows no arms"


def test_record_video_of_a_paused_world_says_so(world: WorldProcess, tmp_path: Path) -> None:
    out = tmp_path / "out.mp4"
    done = _ar4sim("record-video", "--duration", "1", "--timeout", "1", "-o", str(out))
    assert done.returncode != 0
    assert "stood still" in done.stderr and "pause: false" in done.stderr, done.stderr
    assert not out.exists()


def test_the_viewer_draws_the_world_models_from_the_scene_service(
    world: WorldProcess, free_port: int
) -> None:
    import time

    from ar4sim.graph import Context
    from ar4sim.viewer.app import Viewer, ViewerOptions

    context = Context()
    viewer = Viewer(context, ViewerOptions(port=free_port))
    try:
        drawing = viewer.world_models
        deadline = time.monotonic() + 20
        while "crate::link" not in drawing.names.values() and time.monotonic() < deadline:
            time.sleep(0.1)
        bodies = {name: body for body, name in drawing.names.items()}
        assert "crate::link" in bodies, drawing.names
        deadline = time.monotonic() + 10
        frame = drawing.bodies[bodies["crate::link"]]
        while tuple(frame.position) == (0.0, 0.0, 0.0) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert tuple(frame.position) == pytest.approx((0.0, 0.6, 0.1))
        # This world's arms publish no robot_description: they are drawn from the world too.
        assert "left_arm/link_3" in bodies and "right_arm/base_link" in bodies
    finally:
        viewer.close()
        context.close()
