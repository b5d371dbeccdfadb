"""Turn rosbag2 bags into a dataset: each bag one episode, sampled as the live recorder does.

The bag is read with rosbags' AnyReader (MCAP or sqlite3, Jazzy metadata); frames come from the
same topics and the same `FrameSampler` as `dataset record`, timed by the messages' header
stamps, so a bag recorded during teleoperation gives the dataset the recorder would have made.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ar4sim.recording.dataset.episodes import EpisodeBuffer
from ar4sim.recording.dataset.layout import Camera, DatasetError, Features
from ar4sim.recording.dataset.sources import (
    ARM_JOINTS,
    CONTROLLER_STATE,
    GRIPPER_JOINT,
    IMAGE,
    JOINT_STATES,
    VECTOR_NAMES,
    ArmTopics,
    FrameSampler,
    image_array,
    joint_vector,
    reference_vector,
    stamp_s,
)
from ar4sim.recording.dataset.writer import DatasetWriter


def convert_bags(bags: Sequence[Path], topics: ArmTopics, fps: int, task: str, output: Path,
                 robot_type: str = "ar4", report: Callable[[str], None] | None = None) -> int:
    """Write one episode per bag into a new dataset at `output`; return the frames written."""
    if not bags:
        raise DatasetError("no bag given")
    report = report or (lambda text: None)
    writer: DatasetWriter | None = None
    features: Features | None = None
    try:
        for bag in bags:
            episode = _episode_of(Path(bag), topics, fps, task, features)
            features = episode.features
            if writer is None:
                writer = DatasetWriter(output, features, fps, robot_type)
            length = episode.length
            index = writer.save(episode)
            report(f"{bag}: episode {index}, {length} frames")
        assert writer is not None
        return writer.total_frames
    finally:
        if writer is not None:
            writer.close()


def _episode_of(bag: Path, topics: ArmTopics, fps: int, task: str,
                features: Features | None) -> EpisodeBuffer:
    from rosbags.highlevel import AnyReader, AnyReaderError

    from ar4sim.msgs.store import default_store

    wanted = {topics.joint_states: JOINT_STATES, topics.controller_state: CONTROLLER_STATE}
    wanted.update({topic: IMAGE for topic in topics.cameras.values()})
    camera_of = {topic: name for name, topic in topics.cameras.items()}
    sampler = FrameSampler(fps, topics.cameras)
    episode: EpisodeBuffer | None = None
    try:
        reader_cm = AnyReader([bag], default_typestore=default_store().rosbags_typestore)
        reader = reader_cm.__enter__()
    except (AnyReaderError, OSError, ValueError) as exc:
        raise DatasetError(f"{bag} cannot be read as a rosbag2 bag: {exc}") from exc
    try:
        present = {c.topic: c.msgtype for c in reader.connections}
        absent = [t for t in wanted if t not in present]
        if absent:
            raise DatasetError(f"{bag} lacks topics {absent}; it has {sorted(present)}")
        for topic, msgtype in wanted.items():
            if present[topic] != msgtype:
                raise DatasetError(f"{bag}: {topic} holds {present[topic]}, not {msgtype}")
        connections = [c for c in reader.connections if c.topic in wanted]
        for connection, _, raw in reader.messages(connections=connections):
            msg: Any = reader.deserialize(raw, connection.msgtype)
            t = stamp_s(msg.header.stamp)
            if connection.topic == topics.joint_states:
                if episode is None and not sampler.missing():
                    features = features or _features(sampler, topics)
                    episode = EpisodeBuffer(features, task)
                    sampler.begin()
                frames = sampler.observe_state(t, joint_vector(msg, ARM_JOINTS),
                                               float(joint_vector(msg, [GRIPPER_JOINT])[0]))
            elif connection.topic == topics.controller_state:
                frames = sampler.observe_action(t, reference_vector(msg))
            else:
                sampler.observe_image(camera_of[connection.topic], t, image_array(msg))
                continue
            for frame in frames:
                assert episode is not None
                episode.add(frame.state, frame.action, frame.images)
    except BaseException:
        if episode is not None:
            episode.close()
        raise
    finally:
        reader_cm.__exit__(None, None, None)
    if episode is None or episode.length == 0:
        missing = sampler.missing()
        raise DatasetError(f"{bag} gave no frame" + (
            f": nothing of {missing} in it" if missing else ""))
    return episode


def _features(sampler: FrameSampler, topics: ArmTopics) -> Features:
    cameras = []
    for name in topics.cameras:
        image = sampler.latest_image(name)
        cameras.append(Camera(name, int(image.shape[0]), int(image.shape[1])))
    return Features(VECTOR_NAMES, VECTOR_NAMES, tuple(cameras))
