"""`ar4sim snapshot` and `record-video` against a running world in another process."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from .pictures import yellow_blobs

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


def test_snapshot_shows_both_arms_from_the_gui_camera(world: WorldProcess, tmp_path: Path) -> None:
    out = tmp_path / "x.png"
    done = _ar4sim("snapshot", "-o", str(out))
    assert done.returncode == 0, done.stderr
    assert "world 'default'" in done.stdout
    picture = _read_png(out)
    assert picture.shape == (720, 1280, 3)
    blobs = yellow_blobs(picture)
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


def test_record_video_writes_a_playable_mp4(world: WorldProcess, tmp_path: Path) -> None:
    import imageio_ffmpeg

    out = tmp_path / "out.mp4"
    done = _ar4sim("record-video", "--duration", "1", "--fps", "10", "--width", "320",
                   "--height", "240", "-o", str(out))
    assert done.returncode == 0, done.stderr
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == 10
    assert seconds == pytest.approx(1.0, abs=0.15)
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    assert meta["size"] == (320, 240)
    first = np.frombuffer(next(reader), dtype=np.uint8).reshape(240, 320, 3)
    assert yellow_blobs(first, min_pixels=50), "the video's first frame shows no arm"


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
