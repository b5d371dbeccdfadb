"""`ar4sim dataset from-bag` and the frame sampler it shares with the recorder.

The bag is written here with rosbags' Writer (MCAP, Jazzy metadata): joint_states and the
trajectory controller's state at 60 Hz along a known straight-line motion, and a camera at
15 Hz, with the header stamps a running system gives. Frames must land on exact times, with
state and action interpolated on that line.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
import pytest

from ar4sim.msgs.store import default_store
from ar4sim.recording.dataset import DatasetError
from ar4sim.recording.dataset.sources import FrameSampler, image_array, parse_cameras
from ar4sim.recording.dataset.validate import problems

JOINTS = [f"joint_{i}" for i in range(1, 7)]
START_S = 12.004  # sim time of the first message: frames count from there
DURATION_S = 1.0
W, H = 32, 24


def _stamp(store: Any, t: float) -> Any:
    sec = int(t)
    return store.new("builtin_interfaces/msg/Time", sec=sec, nanosec=round((t - sec) * 1e9))


def _line(t: float) -> np.ndarray:
    """The arm's joints at time t: each moves at its own constant speed."""
    return np.array([0.1 * (j + 1) * (t - START_S) for j in range(6)])


def write_bag(path: Path, with_reference: bool = True) -> None:
    from rosbags.rosbag2 import StoragePlugin, Writer

    store = default_store()
    typestore = store.rosbags_typestore
    messages: list[tuple[float, str, str, Any]] = []
    for k in range(int(DURATION_S * 60) + 1):
        t = START_S + k / 60
        header = store.new("std_msgs/msg/Header", stamp=_stamp(store, t), frame_id="base_link")
        messages.append((t, "/left/joint_states", "sensor_msgs/msg/JointState", store.new(
            "sensor_msgs/msg/JointState", header=header,
            name=["gripper_jaw1_joint", "gripper_jaw2_joint", *JOINTS],
            position=[0.005 + 0.001 * (t - START_S), 0.0, *_line(t)],
            velocity=[0.0] * 8, effort=[0.0] * 8)))
        if with_reference:
            point = store.new("trajectory_msgs/msg/JointTrajectoryPoint",
                              positions=list(_line(t) + 0.02))
            messages.append((t + 1e-4, "/left/joint_trajectory_controller/controller_state",
                             "control_msgs/msg/JointTrajectoryControllerState", store.new(
                                 "control_msgs/msg/JointTrajectoryControllerState",
                                 header=header, joint_names=JOINTS, reference=point)))
        if k % 4 == 0:
            pixels = np.full((H, W, 3), k, np.uint8)
            messages.append((t + 2e-4, "/scene_camera/image_raw", "sensor_msgs/msg/Image",
                             store.new("sensor_msgs/msg/Image", header=header, height=H,
                                       width=W, encoding="rgb8", step=W * 3,
                                       data=pixels.reshape(-1))))
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connections = {}
        for _, topic, msgtype, _ in messages:
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msgtype, typestore=typestore)
        for t, topic, msgtype, msg in sorted(messages, key=lambda m: m[0]):
            writer.write(connections[topic], int(t * 1e9), store.serialize(msg, msgtype))


def _cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """Run `ar4sim ARGS` in this process (the verb joins no graph); return code and output."""
    from ar4sim.cli.main import main

    code = main(list(args))
    printed = capsys.readouterr()
    return code, printed.out, printed.err


def test_a_bag_becomes_one_episode_on_exact_frame_times(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write_bag(tmp_path / "bag")
    out = tmp_path / "ds"
    code, stdout, stderr = _cli(
        capsys, "dataset", "from-bag", str(tmp_path / "bag"), "--arm", "left", "--fps", "30",
        "--task", "draw a line", "--cameras", "/scene_camera/image_raw", "-o", str(out))
    assert code == 0, stderr
    assert "1 episodes, 31 frames" in stdout
    assert problems(out) == []
    info = json.loads((out / "meta/info.json").read_text())
    assert info["features"]["observation.images.scene_camera"]["shape"] == [H, W, 3]
    table = pq.read_table(out / "data/chunk-000/file-000.parquet")
    state = np.array(table.column("observation.state").to_pylist())
    action = np.array(table.column("action").to_pylist())
    times = START_S + np.arange(31) / 30
    expected = np.stack([_line(t) for t in times])
    assert np.allclose(state[:, :6], expected, atol=1e-5)
    assert np.allclose(action[:, :6], expected + 0.02, atol=1e-5)
    # The gripper entry is jaw 1's opening, in both vectors.
    assert np.allclose(state[:, 6], 0.005 + 0.001 * (times - START_S), atol=1e-6)
    assert np.allclose(action[:, 6], state[:, 6])


def test_a_bag_without_the_controller_state_is_refused_by_name(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write_bag(tmp_path / "bag", with_reference=False)
    code, _, stderr = _cli(capsys, "dataset", "from-bag", str(tmp_path / "bag"), "--task", "x",
                           "-o", str(tmp_path / "ds"))
    assert code == 1
    assert "lacks topics ['/left/joint_trajectory_controller/controller_state']" in stderr
    assert not (tmp_path / "ds").exists()  # nothing is written from a bag that cannot make one
    code, _, stderr = _cli(capsys, "dataset", "from-bag", str(tmp_path / "nothing"), "--task",
                           "x", "-o", str(tmp_path / "ds2"))
    assert code == 1 and "cannot be read as a rosbag2 bag" in stderr


def test_frames_wait_for_both_state_and_action_past_their_time() -> None:
    sampler = FrameSampler(10, [])
    sampler.begin()
    assert sampler.observe_state(1.0, np.zeros(6), 0.0) == []  # no action yet
    assert sampler.missing() == ["action"]
    first = sampler.observe_action(1.0, np.ones(6))
    assert [f.time_s for f in first] == [1.0]
    # The state runs ahead; frames come only once the action passes their times too.
    assert sampler.observe_state(1.25, np.full(6, 2.5), 0.0) == []
    frames = sampler.observe_action(1.3, np.full(6, 4.0))
    assert [round(f.time_s, 6) for f in frames] == [1.1, 1.2]
    assert np.allclose(frames[0].state[:6], 1.0) and np.allclose(frames[1].state[:6], 2.0)
    assert np.allclose(frames[0].action[:6], 2.0) and np.allclose(frames[1].action[:6], 3.0)
    sampler.end()
    assert sampler.observe_state(2.0, np.zeros(6), 0.0) == []


def test_images_of_other_encodings_become_rgb() -> None:
    store = default_store()
    bgr = np.zeros((2, 3, 3), np.uint8)
    bgr[:, :, 0] = 200  # blue
    padded = np.zeros((2, 12), np.uint8)  # a row step of 12 bytes for 9 of pixels
    padded[:, :9] = bgr.reshape(2, 9)
    msg = store.new("sensor_msgs/msg/Image", height=2, width=3, encoding="bgr8", step=12,
                    data=padded.reshape(-1))
    rgb = image_array(msg)
    assert rgb.shape == (2, 3, 3) and (rgb[:, :, 2] == 200).all() and (rgb[:, :, 0] == 0).all()
    mono = store.new("sensor_msgs/msg/Image", height=1, width=2, encoding="mono8", step=2,
                     data=np.array([7, 9], np.uint8))
    assert image_array(mono).tolist() == [[[7, 7, 7], [9, 9, 9]]]
    with pytest.raises(DatasetError, match="'32FC1' is not a colour picture; use one of rgb8"):
        image_array(store.new("sensor_msgs/msg/Image", encoding="32FC1"))


def test_camera_arguments_name_the_features() -> None:
    assert parse_cameras(["/scene_camera/image_raw", "wrist=/left/wrist_camera/image_raw"]) == {
        "scene_camera": "/scene_camera/image_raw", "wrist": "/left/wrist_camera/image_raw"}
    assert parse_cameras(["/left/wrist_camera/image_raw"]) == {
        "left_wrist_camera": "/left/wrist_camera/image_raw"}
    with pytest.raises(DatasetError, match="must be absolute"):
        parse_cameras(["top=scene_camera/image_raw"])
    with pytest.raises(DatasetError, match="given twice"):
        parse_cameras(["a=/x/image_raw", "a=/y/image_raw"])
