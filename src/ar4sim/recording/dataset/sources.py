"""What one arm's frames are made of, and how messages become frames at a fixed rate.

A frame's `observation.state` is the arm's six joints and jaw 1 (m) from `<ns>/joint_states`;
its `action` is what the trajectory controller is told: the reference it samples each cycle
(`<ns>/joint_trajectory_controller/controller_state`, `reference.positions`), whether the
command came as a FollowJointTrajectory goal, a trajectory topic or MoveIt Servo's stream. The
gripper controller publishes no command, so the action's gripper entry is jaw 1's measured
position. Cameras are `sensor_msgs/msg/Image` topics.

`FrameSampler` turns timestamped messages (sim time, from their headers) into frames at exact
times t0 + k / fps: vectors are interpolated between the two messages around each time, images
are the latest one. The live recorder and the bag converter feed it alike.
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ar4sim.msgs.images import ImageError, rgb_of
from ar4sim.recording.dataset.layout import DatasetError, check_key, names_for_arm

ARM_JOINTS = tuple(f"joint_{i}" for i in range(1, 7))
GRIPPER_JOINT = "gripper_jaw1_joint"
VECTOR_NAMES = names_for_arm(ARM_JOINTS)
ARMS = ("left", "right")

JOINT_STATES = "sensor_msgs/msg/JointState"
CONTROLLER_STATE = "control_msgs/msg/JointTrajectoryControllerState"
IMAGE = "sensor_msgs/msg/Image"
JOY = "sensor_msgs/msg/Joy"

STATE_KEY = "state"
ACTION_KEY = "action"
GRIPPER_KEY = "gripper"


def arm_namespace(arm: str) -> str:
    """Return the namespace of `arm` ('left' or 'right'); DatasetError naming the arms."""
    if arm not in ARMS:
        raise DatasetError(f"unknown arm {arm!r}; the arms are {', '.join(ARMS)}")
    return f"/{arm}"


@dataclass(frozen=True)
class ArmTopics:
    """The topics one arm's frames come from."""

    namespace: str
    cameras: dict[str, str] = field(default_factory=dict)

    @property
    def joint_states(self) -> str:
        """Return `<ns>/joint_states`."""
        return f"{self.namespace}/joint_states"

    @property
    def controller_state(self) -> str:
        """Return the trajectory controller's state topic."""
        return f"{self.namespace}/joint_trajectory_controller/controller_state"


def camera_name(topic: str) -> str:
    """Return a camera's feature name from its topic: `/left/wrist_camera/image_raw` → `left_wrist_camera`."""  # noqa: E501
    parts = [p for p in topic.split("/") if p]
    if parts and parts[-1] in ("image_raw", "image", "image_rect", "image_color"):
        parts = parts[:-1]
    if not parts:
        raise DatasetError(f"camera topic {topic!r} names no camera")
    return "_".join(parts)


def parse_cameras(specs: Iterable[str]) -> dict[str, str]:
    """Return {name: topic} from `NAME=TOPIC` or `TOPIC` words (name from the topic)."""
    cameras: dict[str, str] = {}
    for spec in specs:
        name, sep, topic = spec.partition("=")
        if not sep:
            name, topic = camera_name(spec), spec
        if not topic.startswith("/"):
            raise DatasetError(f"camera {spec!r}: the topic must be absolute, e.g. "
                               "/scene_camera/image_raw (NAME=TOPIC names it)")
        check_key(name, "camera name")
        if name in cameras:
            raise DatasetError(f"camera name {name!r} is given twice; name them NAME=TOPIC")
        cameras[name] = topic
    return cameras


def stamp_s(stamp: Any) -> float:
    """Return a builtin_interfaces/Time in seconds."""
    return float(stamp.sec) + float(stamp.nanosec) * 1e-9


def joint_vector(msg: Any, names: Sequence[str]) -> np.ndarray:
    """Return the positions of `names` in a JointState; DatasetError naming a missing joint."""
    by_name = dict(zip(msg.name, msg.position, strict=False))
    try:
        return np.array([by_name[n] for n in names], dtype=np.float64)
    except KeyError as exc:
        raise DatasetError(f"joint_states lacks joint {exc.args[0]!r}; it has {list(msg.name)}"
                           ) from None


def reference_vector(msg: Any) -> np.ndarray:
    """Return a controller_state's reference positions of joint_1..joint_6."""
    by_name = dict(zip(msg.joint_names, msg.reference.positions, strict=False))
    try:
        return np.array([by_name[n] for n in ARM_JOINTS], dtype=np.float64)
    except KeyError as exc:
        raise DatasetError(f"controller_state lacks joint {exc.args[0]!r}; it has "
                           f"{list(msg.joint_names)}") from None


def image_array(msg: Any) -> np.ndarray:
    """Return a colour sensor_msgs/Image as H x W x 3 uint8 RGB; DatasetError for others."""
    try:
        return rgb_of(msg)
    except ImageError as exc:
        raise DatasetError(str(exc)) from None


TRACK_DEPTH = 64
"""Samples a vector input keeps: enough that one input may run a second ahead of another at
60 Hz (the deliveries of two topics are not ordered) and a frame still finds the pair around it."""
IMAGE_TRACK_DEPTH = 8
"""Images a camera keeps: a few, since a frame takes the latest one before its time."""


@dataclass
class _Track:
    """The recent samples of one input, oldest first."""

    depth: int = TRACK_DEPTH
    times: list[float] = field(default_factory=list)
    values: list[Any] = field(default_factory=list)

    def add(self, t: float, value: Any) -> None:
        if self.times and t < self.times[-1]:
            return  # late: what came after it stands
        if self.times and t == self.times[-1]:
            self.values[-1] = value  # the same instant again: the newer message wins
            return
        self.times.append(t)
        self.values.append(value)
        if len(self.times) > self.depth:
            del self.times[0], self.values[0]

    def at(self, t: float, interpolate: bool) -> Any:
        """Return the value at `t`: interpolated around it, else the latest sample before it."""
        after = bisect.bisect_left(self.times, t)
        if after >= len(self.times):
            return self.values[-1]
        if self.times[after] == t or after == 0:
            return self.values[after]
        if not interpolate:
            return self.values[after - 1]
        t0, t1 = self.times[after - 1], self.times[after]
        w = (t - t0) / (t1 - t0)
        return (1.0 - w) * self.values[after - 1] + w * self.values[after]


@dataclass(frozen=True)
class Frame:
    """One sampled frame: its time (s), the state, the action and each camera's image."""

    time_s: float
    state: np.ndarray
    action: np.ndarray
    images: dict[str, np.ndarray]


class FrameSampler:
    """Frames at t0 + k / fps from timestamped state, action, gripper and image messages.

    A frame at t is due once both the state and the action have a message stamped at or after
    t, so that both are interpolated between messages around t (the controller's state of a
    cycle may arrive after the joint_states of the same cycle); images are the latest one.
    """

    def __init__(self, fps: int, cameras: Iterable[str]) -> None:
        self.fps = fps
        self.cameras = tuple(cameras)
        self._vectors = {STATE_KEY: _Track(), ACTION_KEY: _Track(), GRIPPER_KEY: _Track()}
        self._images = {name: _Track(IMAGE_TRACK_DEPTH) for name in self.cameras}
        self._start_s: float | None = None
        self._count = -1  # no frames before `begin`

    def missing(self) -> list[str]:
        """Return the inputs that have not been seen yet (a frame needs all of them)."""
        tracks = {**self._vectors, **self._images}
        return [key for key, track in tracks.items() if not track.values]

    def observe_state(self, t: float, joints: np.ndarray, gripper: float) -> list[Frame]:
        """Take a joint_states sample; return the frames it makes due."""
        self._vectors[STATE_KEY].add(t, joints)
        self._vectors[GRIPPER_KEY].add(t, np.array([gripper]))
        return self._due()

    def observe_action(self, t: float, reference: np.ndarray) -> list[Frame]:
        """Take a controller_state reference; return the frames it makes due."""
        self._vectors[ACTION_KEY].add(t, reference)
        return self._due()

    def observe_image(self, name: str, t: float, image: np.ndarray) -> None:
        """Take a camera image."""
        self._images[name].add(t, image)

    def latest_image(self, name: str) -> np.ndarray:
        """Return camera `name`'s latest image (a camera's size comes from it)."""
        image: np.ndarray = self._images[name].values[-1]
        return image

    def begin(self, start_s: float | None = None) -> None:
        """Start a new run of frames: the first at `start_s` (None: the next state's stamp)."""
        self._start_s = start_s
        self._count = 0

    def end(self) -> None:
        """Stop making frames until the next `begin`."""
        self._start_s = None
        self._count = -1

    def _due(self) -> list[Frame]:
        if self._count < 0 or self.missing():
            return []
        now = min(self._vectors[STATE_KEY].times[-1], self._vectors[ACTION_KEY].times[-1])
        if self._start_s is None:
            self._start_s = now
        frames: list[Frame] = []
        while True:
            t = self._start_s + self._count / self.fps
            if t > now + 1e-9:
                return frames
            state = self._vectors[STATE_KEY].at(t, True)
            gripper = self._vectors[GRIPPER_KEY].at(t, True)
            action = self._vectors[ACTION_KEY].at(t, True)
            frames.append(Frame(
                t,
                np.concatenate([state, gripper]),
                np.concatenate([action, gripper]),
                {name: self._images[name].at(t, False) for name in self.cameras},
            ))
            self._count += 1
