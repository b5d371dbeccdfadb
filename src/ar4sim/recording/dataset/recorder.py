"""The `dataset_recorder` node: samples one arm into episodes while someone teleoperates it.

Episodes are started, stopped (saved) and discarded through three std_srvs/Trigger services
(`~/start_episode`, `~/stop_episode`, `~/discard_episode`), from the pad on `/joy` (D-pad up,
D-pad down, Guide: controls the servo's pad mapping leaves free) or by calling the methods,
which the command's keyboard does. `~/status` (std_msgs/String, latched) says what it is doing.

Threads: messages arrive in the delivering thread (`direct`), and only append to the sampler
and the open episode under one lock; saving encodes the videos outside it, under the writer's
own lock, so sampling goes on while an episode is written.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ar4sim.recording.dataset.episodes import EpisodeBuffer
from ar4sim.recording.dataset.layout import Camera, DatasetError, Features
from ar4sim.recording.dataset.sources import (
    ARM_JOINTS,
    CONTROLLER_STATE,
    GRIPPER_JOINT,
    IMAGE,
    JOINT_STATES,
    JOY,
    VECTOR_NAMES,
    ArmTopics,
    Frame,
    FrameSampler,
    image_array,
    joint_vector,
    reference_vector,
    stamp_s,
)
from ar4sim.recording.dataset.writer import DatasetWriter

if TYPE_CHECKING:
    from ar4sim.graph import Node

NODE_NAME = "dataset_recorder"
START_SERVICE = "start_episode"
STOP_SERVICE = "stop_episode"
DISCARD_SERVICE = "discard_episode"
STATUS_TOPIC = "status"
TRIGGER = "std_srvs/srv/Trigger"
JOY_TOPIC = "/joy"

# The pad (joy_node's Xbox order): buttons 0-7 and the sticks and triggers drive the servo
# (docs/teleop.md); the D-pad and Guide are free.
DPAD_Y_AXIS = 7  # up +1, down -1
GUIDE_BUTTON = 8


@dataclass(frozen=True)
class RecorderOptions:
    """What to record: the arm's topics, the rate (frames per s of sim time), the task text."""

    topics: ArmTopics
    fps: int
    task: str
    output: Path
    robot_type: str = "ar4"
    max_episodes: int | None = None
    scratch_dir: Path | None = None

    def __post_init__(self) -> None:
        if self.fps <= 0:
            raise DatasetError(f"fps must be above 0, not {self.fps}")
        if not self.task.strip():
            raise DatasetError("--task must say what the episodes show, e.g. 'wave the arm'")
        out = Path(self.output)
        if out.exists() and (not out.is_dir() or any(out.iterdir())):
            raise DatasetError(f"{out} already exists and is not empty; give a new directory")


@dataclass
class _PadEdges:
    """The pad's controls as last seen, so that a press acts once."""

    dpad_y: float = 0.0
    guide: int = 0


class DatasetRecorder:
    """Records episodes of one arm into a new dataset; `close` finishes it."""

    def __init__(self, node: Node, options: RecorderOptions,
                 report: Callable[[str], None] | None = None) -> None:
        self.node = node
        self.options = options
        self._report = report or (lambda text: node.get_logger().info(text))
        topics = options.topics
        self.sampler = FrameSampler(options.fps, topics.cameras)
        self._lock = threading.Lock()
        self._writer_lock = threading.Lock()
        self._episode: EpisodeBuffer | None = None
        self._writer: DatasetWriter | None = None
        self._features: Features | None = None
        self._pad = _PadEdges()
        self.saved = 0
        self.done = threading.Event()  # set once max_episodes are saved
        self.errors: list[str] = []
        store = node.context.store
        self._store = store
        from ar4sim.graph import DurabilityPolicy, QoSProfile, qos_profile_sensor_data

        self._status = node.create_publisher(
            "std_msgs/msg/String", f"~/{STATUS_TOPIC}",
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        node.create_subscription(JOINT_STATES, topics.joint_states, self._on_joints, 20,
                                 direct=True)
        node.create_subscription(CONTROLLER_STATE, topics.controller_state, self._on_reference,
                                 20, direct=True)
        for name, topic in topics.cameras.items():
            node.create_subscription(IMAGE, topic, self._image_callback(name),
                                     qos_profile_sensor_data, direct=True)
        node.create_subscription(JOY, JOY_TOPIC, self._on_joy, 10)
        for service, action in ((START_SERVICE, self.start_episode),
                                (STOP_SERVICE, self.stop_episode),
                                (DISCARD_SERVICE, self.discard_episode)):
            node.create_service(TRIGGER, f"~/{service}", self._trigger(action))
        self._publish_status("idle: no episode yet")

    # -- inputs ---------------------------------------------------------------------------------
    def _on_joints(self, msg: Any) -> None:
        try:
            joints = joint_vector(msg, ARM_JOINTS)
            gripper = float(joint_vector(msg, [GRIPPER_JOINT])[0])
        except DatasetError as exc:
            self._warn(str(exc))
            return
        with self._lock:
            frames = self.sampler.observe_state(stamp_s(msg.header.stamp), joints, gripper)
            if self._episode is not None:
                for frame in frames:
                    self._add(frame)

    def _add(self, frame: Frame) -> None:
        assert self._episode is not None
        try:
            self._episode.add(frame.state, frame.action, frame.images)
        except DatasetError as exc:
            self._warn(f"frame dropped: {exc}")

    def _on_reference(self, msg: Any) -> None:
        try:
            reference = reference_vector(msg)
        except DatasetError as exc:
            self._warn(str(exc))
            return
        with self._lock:
            frames = self.sampler.observe_action(stamp_s(msg.header.stamp), reference)
            if self._episode is not None:
                for frame in frames:
                    self._add(frame)

    def _image_callback(self, name: str) -> Callable[[Any], None]:
        def on_image(msg: Any) -> None:
            try:
                image = image_array(msg)
            except DatasetError as exc:
                self._warn(f"camera {name}: {exc}")
                return
            with self._lock:
                self.sampler.observe_image(name, stamp_s(msg.header.stamp), image)

        return on_image

    def _on_joy(self, msg: Any) -> None:
        axes, buttons = list(msg.axes), list(msg.buttons)
        dpad = float(axes[DPAD_Y_AXIS]) if len(axes) > DPAD_Y_AXIS else 0.0
        guide = int(buttons[GUIDE_BUTTON]) if len(buttons) > GUIDE_BUTTON else 0
        pad = self._pad
        if dpad > 0.5 >= pad.dpad_y:
            self.start_episode()
        elif dpad < -0.5 <= pad.dpad_y:
            self.stop_episode()
        if guide and not pad.guide:
            self.discard_episode()
        pad.dpad_y, pad.guide = dpad, guide

    def _trigger(self, action: Callable[[], tuple[bool, str]]) -> Callable[[Any, Any], Any]:
        def answer(request: Any, response: Any) -> Any:
            response.success, response.message = action()
            return response

        return answer

    # -- episodes -------------------------------------------------------------------------------
    def start_episode(self) -> tuple[bool, str]:
        """Begin an episode at the next joint_states sample; (ok, what happened)."""
        with self._lock:
            if self._episode is not None:
                return False, f"episode {self.saved} is already being recorded"
            if self.done.is_set():
                return False, f"{self.saved} episodes are saved, as many as asked"
            missing = self.sampler.missing()
            if missing:
                return False, "not recording yet: nothing received of " + ", ".join(
                    self._topic_of(key) for key in missing)
            try:
                features = self._features_now()
                self._episode = EpisodeBuffer(features, self.options.task,
                                              self.options.scratch_dir)
            except DatasetError as exc:
                return False, str(exc)
            self.sampler.begin()
        text = f"recording episode {self.saved} ({self.options.task})"
        self._publish_status(text)
        return True, text

    def stop_episode(self) -> tuple[bool, str]:
        """End the episode and save it into the dataset; (ok, what happened)."""
        with self._lock:
            episode, self._episode = self._episode, None
            self.sampler.end()
        if episode is None:
            return False, "no episode is being recorded"
        if episode.length == 0:
            episode.close()
            return False, "the episode had no frames yet; nothing saved"
        with self._writer_lock:
            try:
                writer = self._writer_for(episode.features)
                index = writer.save(episode)
            except DatasetError as exc:
                self.errors.append(str(exc))
                return False, f"the episode could not be saved: {exc}"
            self.saved = writer.total_episodes
            text = (f"saved episode {index}: {writer.total_frames} frames in "
                    f"{self.saved} episodes")
            if self.options.max_episodes is not None and self.saved >= self.options.max_episodes:
                self.done.set()
        self._publish_status(text)
        return True, text

    def discard_episode(self) -> tuple[bool, str]:
        """Drop the episode being recorded; (ok, what happened)."""
        with self._lock:
            episode, self._episode = self._episode, None
            self.sampler.end()
        if episode is None:
            return False, "no episode is being recorded"
        frames = episode.length
        episode.close()
        text = f"discarded the episode ({frames} frames); {self.saved} saved"
        self._publish_status(text)
        return True, text

    @property
    def recording(self) -> bool:
        """Return whether an episode is open."""
        return self._episode is not None

    def _features_now(self) -> Features:
        """Return the dataset's features, fixed by the first episode (cameras' sizes)."""
        if self._features is None:
            cameras = []
            for name in self.options.topics.cameras:
                image = self.sampler.latest_image(name)
                cameras.append(Camera(name, int(image.shape[0]), int(image.shape[1])))
            self._features = Features(VECTOR_NAMES, VECTOR_NAMES, tuple(cameras))
        return self._features

    def _writer_for(self, features: Features) -> DatasetWriter:
        if self._writer is None:
            self._writer = DatasetWriter(self.options.output, features, self.options.fps,
                                         self.options.robot_type)
        return self._writer

    def _topic_of(self, key: str) -> str:
        topics = self.options.topics
        return {"state": topics.joint_states, "gripper": topics.joint_states,
                "action": topics.controller_state}.get(key, topics.cameras.get(key, key))

    def _publish_status(self, text: str) -> None:
        self._report(text)
        self._status.publish(self._store.new("std_msgs/msg/String", data=text))

    def _warn(self, text: str) -> None:
        self.node.get_logger().warning(text, throttle_duration_sec=5.0)

    def close(self) -> str:
        """Discard an open episode, finish the videos; return what the dataset holds."""
        with self._lock:
            episode, self._episode = self._episode, None
            self.sampler.end()
        note = ""
        if episode is not None:
            note = f" (the open episode of {episode.length} frames was discarded)"
            episode.close()
        with self._writer_lock:
            if self._writer is None:
                return f"no episode saved, nothing written to {self.options.output}{note}"
            self._writer.close()
            return (f"{self._writer.total_episodes} episodes, {self._writer.total_frames} frames"
                    f" in {self.options.output}{note}")
