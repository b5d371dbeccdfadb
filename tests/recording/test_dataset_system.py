"""`ar4sim dataset record` and `replay` against the running dual-arm system.

One system serves the module: the test's node publishes a camera (sensor_msgs/Image, rgb8,
stamped in sim time) and drives the left arm with FollowJointTrajectory goals while
`ar4sim dataset record` runs as a user runs it; its episodes are started, saved and discarded
through the recorder's Trigger services. The dataset is then checked file by file, and
`ar4sim dataset replay` must follow episode 1 within 0.01 rad.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pyarrow.parquet as pq
import pytest

from nodes.moveit_rig import JOINTS, GraphPeer
from system.rig import REPO, PrintedLines, System, start_system

CAMERA_TOPIC = "/test_camera/image_raw"
WIDTH, HEIGHT = 64, 48
FPS = 30
TASK = "wave the left arm"
POSE_A = [0.4, 0.3, -0.3, 0.0, 0.5, 0.0]
POSE_B = [-0.3, 0.1, 0.2, 0.3, 0.8, -0.4]
HALF_WAY = [0.2, 0.15, -0.15, 0.0, 0.25, 0.0]
HOME = [0.0] * 6
FJT = "control_msgs/action/FollowJointTrajectory"
GRIPPER = "control_msgs/action/GripperCommand"
TRIGGER = "std_srvs/srv/Trigger"


class Peer(GraphPeer):
    """The test's node: a camera publisher stamped with the arm's sim time, and goals."""

    def __init__(self, env: dict[str, str]) -> None:
        from ar4sim.graph import ActionClient

        super().__init__(env, "dataset_checker")
        self.stamp: Any = None
        self.joints: list[float] = []
        self.node.create_subscription("sensor_msgs/msg/JointState", "/left/joint_states",
                                      self._on_joints, 10)
        self.camera = self.node.create_publisher("sensor_msgs/msg/Image", CAMERA_TOPIC, 5)
        self.node.create_timer(0.05, self._publish_image)
        self.fjt = ActionClient(self.node, FJT,
                                "/left/joint_trajectory_controller/follow_joint_trajectory")
        self.gripper = ActionClient(self.node, GRIPPER, "/left/gripper_controller/gripper_cmd")
        self.triggers: dict[str, Any] = {}
        self.status = ""
        self.node.create_subscription("std_msgs/msg/String", "/dataset_recorder/status",
                                      self._on_status, 10)
        self.joy = self.node.create_publisher("sensor_msgs/msg/Joy", "/joy", 10)

    def _on_status(self, msg: Any) -> None:
        self.status = msg.data

    def press_dpad_up(self) -> None:
        """Press and release the pad's D-pad up (axis 7 to +1), as joy_node reports it."""
        for dpad in (1.0, 0.0):
            self.joy.publish(self.store.new("sensor_msgs/msg/Joy", axes=[0, 0, 1, 0, 0, 1, 0, dpad],
                                            buttons=[0] * 11))
            time.sleep(0.1)

    def wait_status(self, text: str) -> None:
        """Wait until the recorder's status holds `text`."""
        deadline = time.monotonic() + 10.0
        while text not in self.status:
            assert time.monotonic() < deadline, f"status is {self.status!r}, not {text!r}"
            time.sleep(0.05)

    def _on_joints(self, msg: Any) -> None:
        by_name = dict(zip(msg.name, msg.position, strict=True))
        self.joints = [float(by_name[j]) for j in JOINTS]
        self.stamp = msg.header.stamp

    def _publish_image(self) -> None:
        if self.stamp is None or not self.joints:
            return
        # The picture follows joint_1, so the video changes as the arm moves.
        shade = int(np.clip(128 + 120 * self.joints[0], 0, 255))
        pixels = np.zeros((HEIGHT, WIDTH, 3), np.uint8)
        pixels[:, :, 0] = shade
        pixels[:, : WIDTH // 2, 1] = 255 - shade
        header = self.store.new("std_msgs/msg/Header", stamp=self.stamp, frame_id="camera")
        self.camera.publish(self.store.new(
            "sensor_msgs/msg/Image", header=header, height=HEIGHT, width=WIDTH,
            encoding="rgb8", is_bigendian=0, step=WIDTH * 3, data=pixels.reshape(-1)))

    def move(self, positions: list[float], seconds: float) -> None:
        """Run one FollowJointTrajectory goal to `positions` in `seconds` and wait for it."""
        store = self.store
        sec = int(seconds)
        # A zero end velocity makes the controller ease in and out (a cubic), as a hand
        # on a pad does, instead of starting at full speed in one cycle.
        point = store.new("trajectory_msgs/msg/JointTrajectoryPoint", positions=positions,
                          velocities=[0.0] * 6,
                          time_from_start=store.new("builtin_interfaces/msg/Duration", sec=sec,
                                                    nanosec=int((seconds - sec) * 1e9)))
        goal = store.new(f"{FJT}_Goal", trajectory=store.new(
            "trajectory_msgs/msg/JointTrajectory", joint_names=JOINTS, points=[point]))
        assert self.fjt.wait_for_server(10.0)
        result = self.fjt.send_goal(goal, timeout_s=30.0)
        assert result.result.error_code == 0, result
        # Hold still a moment of sim time, as a user does before saving: the recorder makes a
        # frame once the messages after its time have come, so the last ones trail a little.
        until = self.stamp.sec + self.stamp.nanosec * 1e-9 + 0.2
        while self.stamp.sec + self.stamp.nanosec * 1e-9 < until:
            time.sleep(0.02)

    def open_gripper(self, position: float) -> None:
        """Send a GripperCommand goal without waiting for it."""
        store = self.store
        goal = store.new(f"{GRIPPER}_Goal", command=store.new(
            "control_msgs/msg/GripperCommand", position=position, max_effort=10.0))
        assert self.gripper.wait_for_server(10.0)
        self.gripper.send_goal_async(goal)

    def trigger(self, service: str) -> Any:
        """Call one of the recorder's Trigger services and return the response."""
        client = self.triggers.get(service)
        if client is None:
            client = self.triggers[service] = self.node.create_client(
                TRIGGER, f"/dataset_recorder/{service}")
            assert client.wait_for_service(timeout_s=10.0), f"no service {service}"
        return client.call(client.new_request(), timeout_s=20.0)


def _start_when_ready(peer: Peer) -> None:
    deadline = time.monotonic() + 20.0
    while True:
        answer = peer.trigger("start_episode")
        if answer.success:
            return
        assert time.monotonic() < deadline, answer.message
        time.sleep(0.2)


def _press_panel_start(peer: Peer) -> tuple[str, str]:
    """Press "start episode" in a viewer page's dataset folder; return its answer and status."""
    import socket

    import viser

    from ar4sim.viewer.dataset_panel import DatasetPanel

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = viser.ViserServer(host="127.0.0.1", port=port, verbose=False)
    panel = DatasetPanel(server.gui, peer.node)
    try:
        panel.press("start_episode")
        deadline = time.monotonic() + 10.0
        while "recording episode 2" not in panel.status_md.content \
                or "…" in panel.answer_md.content:
            assert time.monotonic() < deadline, (panel.answer_md.content,
                                                 panel.status_md.content)
            time.sleep(0.05)
        return panel.answer_md.content, panel.status_md.content
    finally:
        panel.close()
        server.stop()


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, Any]]:
    """Record three episodes (and one discarded) and yield what the test saw."""
    out = tmp_path_factory.mktemp("dataset") / "ds"
    system = start_system(["annin_ar4_multi_arm", "gazebo.launch.py"])
    peer = Peer(system.env)
    recorder: subprocess.Popen[str] | None = None
    try:
        peer.spin()
        recorder = subprocess.Popen(
            [sys.executable, "-m", "ar4sim", "dataset", "record", "--arm", "left", "--fps",
             str(FPS), "--task", TASK, "--cameras", f"test={CAMERA_TOPIC}", "-o", str(out),
             "--num-episodes", "3"],
            env=system.env, cwd=REPO, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True)
        printed = PrintedLines(recorder, "dataset record")
        printed.wait_for_line("recording /left", 20.0)
        idle = peer.trigger("stop_episode")

        _start_when_ready(peer)                  # episode 0: home → A
        peer.move(POSE_A, 1.0)
        assert peer.trigger("stop_episode").success
        peer.press_dpad_up()                     # discarded: A → half way, started by the pad
        peer.wait_status("recording episode 1")
        peer.move(HALF_WAY, 0.5)
        discarded = peer.trigger("discard_episode")
        _start_when_ready(peer)                  # episode 1: → B, the gripper opening
        peer.open_gripper(0.014)
        peer.move(POSE_B, 1.2)
        assert peer.trigger("stop_episode").success
        # Episode 2 is started from the viewer's dataset folder: B → home.
        answer, status = _press_panel_start(peer)
        peer.move(HOME, 1.0)
        assert peer.trigger("stop_episode").success
        code = recorder.wait(30.0)
        printed.join()
        yield {"out": out, "system": system, "idle": idle, "discarded": discarded,
               "code": code, "printed": printed.output(), "panel": (answer, status)}
    finally:
        if recorder is not None and recorder.poll() is None:
            recorder.kill()
            recorder.wait(5)
        peer.close()
        system.close()


def test_record_ends_after_three_episodes_with_a_valid_dataset(recorded: dict[str, Any]) -> None:
    from ar4sim.recording.dataset.validate import problems

    assert recorded["code"] == 0, recorded["printed"]
    assert "3 episodes" in recorded["printed"].splitlines()[-1], recorded["printed"]
    assert not recorded["idle"].success and "no episode" in recorded["idle"].message
    assert recorded["discarded"].success and "discarded" in recorded["discarded"].message
    assert problems(recorded["out"]) == []
    info = json.loads((recorded["out"] / "meta/info.json").read_text())
    assert (info["codebase_version"], info["fps"], info["total_episodes"], info["total_tasks"]) \
        == ("v3.0", FPS, 3, 1)
    assert info["features"]["observation.images.test"]["shape"] == [HEIGHT, WIDTH, 3]
    assert info["features"]["observation.state"]["names"][-1] == "gripper.pos"


def test_the_viewer_folder_starts_an_episode(recorded: dict[str, Any]) -> None:
    answer, status = recorded["panel"]
    assert answer == f"recording episode 2 ({TASK})"
    assert status == f"recorder: recording episode 2 ({TASK})"


def test_frames_hold_the_arms_path(recorded: dict[str, Any]) -> None:
    out = recorded["out"]
    data = pq.read_table(out / "data/chunk-000/file-000.parquet")
    episodes = pq.read_table(out / "meta/episodes/chunk-000/file-000.parquet").to_pylist()
    assert [e["tasks"] for e in episodes] == [[TASK]] * 3
    state = np.array(data.column("observation.state").to_pylist())
    action = np.array(data.column("action").to_pylist())
    ep = data.column("episode_index").to_numpy()
    ends = {0: POSE_A, 1: POSE_B, 2: HOME}
    for index, target in ends.items():
        rows = np.flatnonzero(ep == index)
        # At least the goal's duration was recorded, at 30 frames a second of sim time.
        assert len(rows) >= FPS * 0.9, len(rows)
        assert np.allclose(state[rows[-1], :6], target, atol=2e-3), state[rows[-1]]
        assert np.allclose(action[rows[-1], :6], target, atol=1e-3), action[rows[-1]]
    first_b = np.flatnonzero(ep == 1)[0]
    # Episode 1 starts where the discarded one left the arm: that one moved it, unrecorded.
    assert np.allclose(state[first_b, :6], HALF_WAY, atol=2e-3), state[first_b]
    assert state[np.flatnonzero(ep == 1)[-1], 6] > 0.01  # the gripper opened during episode 1


def test_videos_have_one_frame_per_row(recorded: dict[str, Any]) -> None:
    out = recorded["out"]
    video = out / "videos/observation.images.test/chunk-000/file-000.mp4"
    probe = subprocess.run(
        ["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
         "stream=codec_name,pix_fmt,width,height,avg_frame_rate,nb_read_frames", "-of", "json",
         str(video)], capture_output=True, text=True, check=True)
    stream = json.loads(probe.stdout)["streams"][0]
    total = json.loads((out / "meta/info.json").read_text())["total_frames"]
    assert (stream["codec_name"], stream["pix_fmt"], stream["width"], stream["height"],
            stream["avg_frame_rate"], int(stream["nb_read_frames"])) == (
        "h264", "yuv420p", WIDTH, HEIGHT, f"{FPS}/1", total)


def test_replay_follows_episode_1_within_a_hundredth_of_a_radian(
        recorded: dict[str, Any]) -> None:
    system: System = recorded["system"]
    done = system.cli("dataset", "replay", str(recorded["out"]), "--episode", "1",
                      timeout_s=60.0)
    assert done.returncode == 0, done.explain()
    worst = re.search(r"recorded path: ([0-9.]+) rad", done.stdout)
    assert worst is not None and float(worst.group(1)) <= 0.01, done.stdout
    joints = system.echo_once("/left/joint_states")
    by_name = dict(zip(joints["name"], joints["position"], strict=True))
    assert np.allclose([by_name[j] for j in JOINTS], POSE_B, atol=2e-3)


def test_replay_of_a_missing_episode_says_which_there_are(recorded: dict[str, Any]) -> None:
    done = recorded["system"].cli("dataset", "replay", str(recorded["out"]), "--episode", "7")
    assert done.returncode == 1
    assert "episode 7 is not in" in done.stderr and "0..2" in done.stderr

