"""Drive an arm through a recorded episode and measure how closely it follows the recording.

The arm first moves (in `APPROACH` time) to the episode's first commanded pose and gripper
opening. Then one FollowJointTrajectory goal holds every frame's `action` joints at the frame's
timestamp, stamped to start `LEAD_S` after the latest joint_states sample; the gripper gets a
GripperCommand goal at the start of each of its recorded moves. joint_states during the replay,
interpolated at each frame's time, are compared with `observation.state`.

`LEAD_S` is a whole number of controller cycles at 60 Hz in 1 ms steps (the cycle times repeat
every 50 ms), so the replay's frames fall at the same phase of the control loop as the
recording's and both sample the same responses of the servos.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pyarrow.parquet as pq

from ar4sim.recording.dataset.layout import (
    ACTION,
    DATA_PATH,
    STATE,
    DatasetError,
    read_info,
)
from ar4sim.recording.dataset.sources import (
    ARM_JOINTS,
    GRIPPER_JOINT,
    JOINT_STATES,
    VECTOR_NAMES,
    joint_vector,
    stamp_s,
)

if TYPE_CHECKING:
    from ar4sim.graph import Node

FJT = "control_msgs/action/FollowJointTrajectory"
GRIPPER = "control_msgs/action/GripperCommand"
LEAD_S = 0.5
APPROACH_SPEED_RAD_S = 0.5
APPROACH_MIN_S = 1.0
GRIPPER_MOVE_M = 2e-4
"""A frame-to-frame jaw change above this counts as the gripper moving."""
GRIPPER_EFFORT_N = 10.0
JAW_RANGE_M = (0.0, 0.014)
"""The AR4 jaw's URDF range: the gripper controller refuses a goal outside it, and a measured
opening can overshoot it by a few µm."""
DEFAULT_TOLERANCE_RAD = 0.01


@dataclass(frozen=True)
class RecordedEpisode:
    """One episode's frames: timestamps (s from its start), states and actions."""

    index: int
    fps: int
    timestamps: np.ndarray
    states: np.ndarray
    actions: np.ndarray

    def gripper_goals(self) -> list[tuple[float, float]]:
        """Return (time s, jaw target m): at each move's first frame, the opening it ends at."""
        jaw = self.actions[:, -1].astype(np.float64)
        moving = np.abs(np.diff(jaw)) > GRIPPER_MOVE_M
        goals = []
        k = 0
        while k < len(moving):
            if not moving[k]:
                k += 1
                continue
            end = k
            while end < len(moving) and moving[end]:
                end += 1
            goals.append((float(self.timestamps[k]), float(np.clip(jaw[end], *JAW_RANGE_M))))
            k = end
        return goals


def load_episode(root: Path, episode: int) -> RecordedEpisode:
    """Return episode `episode` of the dataset at `root`; DatasetError naming the valid ones."""
    info = read_info(root)
    total = int(info.get("total_episodes", 0))
    if not 0 <= episode < total:
        raise DatasetError(f"episode {episode} is not in {root}: it holds episodes 0..{total - 1}"
                           if total else f"{root} holds no episode")
    names = info["features"].get(STATE, {}).get("names")
    if names != list(VECTOR_NAMES) or info["features"].get(ACTION, {}).get("names") != names:
        raise DatasetError(f"{root} does not hold AR4 arm vectors ({list(VECTOR_NAMES)}) in "
                           f"{STATE} and {ACTION}; its state names are {names}")
    episodes = pq.read_table(next((root / "meta/episodes").glob("chunk-*/file-*.parquet")))
    row = episodes.filter(pq_equal(episodes, "episode_index", episode)).to_pylist()[0]
    path = root / DATA_PATH.format(chunk_index=row["data/chunk_index"],
                                   file_index=row["data/file_index"])
    table = pq.read_table(path)
    table = table.filter(pq_equal(table, "episode_index", episode))
    return RecordedEpisode(
        episode,
        int(info["fps"]),
        table.column("timestamp").to_numpy().astype(np.float64),
        np.array(table.column(STATE).to_pylist(), dtype=np.float64),
        np.array(table.column(ACTION).to_pylist(), dtype=np.float64),
    )


def pq_equal(table: Any, column: str, value: int) -> Any:
    """Return the mask of `table`'s rows whose `column` equals `value`."""
    import pyarrow.compute as pc

    return pc.equal(table.column(column), value)


@dataclass(frozen=True)
class ReplayResult:
    """How the replayed path compares with the recorded one."""

    joint_errors_rad: np.ndarray
    """Largest |replayed - recorded| per joint (joint_1..joint_6), over all frames."""
    gripper_error_m: float
    frames: int

    @property
    def max_error_rad(self) -> float:
        """Return the largest joint error."""
        return float(self.joint_errors_rad.max())


class Replayer:
    """Replays episodes on the arm of `namespace` through its controllers."""

    def __init__(self, node: Node, namespace: str) -> None:
        from ar4sim.graph import ActionClient

        self.node = node
        self.namespace = namespace
        self.store = node.context.store
        self.trajectory = ActionClient(
            node, FJT, f"{namespace}/joint_trajectory_controller/follow_joint_trajectory")
        self.gripper = ActionClient(node, GRIPPER, f"{namespace}/gripper_controller/gripper_cmd")
        self._lock = threading.Lock()
        self._samples: list[tuple[float, np.ndarray]] = []
        self._recording = False
        self._pending: list[tuple[float, float]] = []
        self._latest = threading.Event()
        self._last_stamp = 0.0
        self._current: np.ndarray | None = None
        node.create_subscription(JOINT_STATES, f"{namespace}/joint_states", self._on_joints, 50,
                                 direct=True)

    def _on_joints(self, msg: Any) -> None:
        t = stamp_s(msg.header.stamp)
        try:
            state = np.concatenate([joint_vector(msg, ARM_JOINTS),
                                    joint_vector(msg, [GRIPPER_JOINT])])
        except DatasetError:
            return
        due = []
        with self._lock:
            self._last_stamp = t
            self._current = state
            if self._recording:
                self._samples.append((t, state))
            while self._pending and self._pending[0][0] <= t:
                due.append(self._pending.pop(0)[1])
        self._latest.set()
        for position in due:
            self.gripper.send_goal_async(self._gripper_goal(position))

    def wait_ready(self, timeout_s: float) -> None:
        """Wait for the arm's joint_states and both action servers; DatasetError if absent."""
        if not self._latest.wait(timeout_s):
            raise DatasetError(f"no {self.namespace}/joint_states within {timeout_s:g} s: is the "
                               "system running (ar4sim launch annin_ar4_multi_arm "
                               "gazebo.launch.py) on this ROS_DOMAIN_ID?")
        for client in (self.trajectory, self.gripper):
            if not client.wait_for_server(timeout_s):
                raise DatasetError(f"no action server {client.action_name} within "
                                   f"{timeout_s:g} s")

    def _gripper_goal(self, position: float) -> Any:
        store = self.store
        command = store.new("control_msgs/msg/GripperCommand", position=float(position),
                            max_effort=GRIPPER_EFFORT_N)
        return store.new(f"{GRIPPER}_Goal", command=command)

    def _trajectory_goal(self, points: list[tuple[float, np.ndarray]], start_s: float) -> Any:
        store = self.store

        def duration(t: float, kind: str) -> Any:
            sec = int(np.floor(t))
            return store.new(kind, sec=sec, nanosec=min(int(round((t - sec) * 1e9)), 999999999))

        messages = [store.new("trajectory_msgs/msg/JointTrajectoryPoint",
                              positions=[float(p) for p in positions],
                              time_from_start=duration(t, "builtin_interfaces/msg/Duration"))
                    for t, positions in points]
        header = store.new("std_msgs/msg/Header",
                           stamp=duration(start_s, "builtin_interfaces/msg/Time"))
        trajectory = store.new("trajectory_msgs/msg/JointTrajectory", header=header,
                               joint_names=list(ARM_JOINTS), points=messages)
        return store.new(f"{FJT}_Goal", trajectory=trajectory)

    def _run_goal(self, goal: Any, timeout_s: float, what: str) -> None:
        from ar4sim.graph import ActionError

        try:
            result = self.trajectory.send_goal(goal, timeout_s=timeout_s)
        except ActionError as exc:
            raise DatasetError(f"{what}: {exc}") from exc
        code = getattr(result.result, "error_code", 0)
        if code != 0:
            raise DatasetError(f"{what} failed: error_code {code} "
                               f"({getattr(result.result, 'error_string', '')})")

    def replay(self, episode: RecordedEpisode, timeout_s: float = 60.0) -> ReplayResult:
        """Move to the start, replay the episode, and return how closely it followed."""
        with self._lock:
            current = self._current
        first = episode.actions[0]
        distance = float(np.abs(first[:6] - current[:6]).max()) if current is not None else 1.0
        approach_s = max(APPROACH_MIN_S, distance / APPROACH_SPEED_RAD_S)
        self.gripper.send_goal_async(self._gripper_goal(float(np.clip(first[6], *JAW_RANGE_M))))
        self._run_goal(self._trajectory_goal([(approach_s, first[:6])], 0.0),
                       approach_s + timeout_s, "moving to the episode's first pose")
        with self._lock:
            now = self._last_stamp
            start_s = now + LEAD_S
            self._pending = [(start_s + t, p) for t, p in episode.gripper_goals()]
            self._samples = []
            self._recording = True
        points = [(float(t), a[:6]) for t, a in zip(episode.timestamps, episode.actions,
                                                   strict=True)]
        try:
            self._run_goal(self._trajectory_goal(points, start_s),
                           LEAD_S + points[-1][0] + timeout_s, "replaying the episode")
            end_s = start_s + float(episode.timestamps[-1])
            deadline = threading.Event()
            while not deadline.wait(0.02):
                with self._lock:
                    if self._last_stamp >= end_s:
                        break
        finally:
            with self._lock:
                self._recording = False
                samples = list(self._samples)
                self._pending = []
        return compare(episode, samples, start_s)


def compare(episode: RecordedEpisode, samples: list[tuple[float, np.ndarray]],
            start_s: float) -> ReplayResult:
    """Return the largest differences of `samples` (time, state) from the recorded states."""
    if len(samples) < 2:
        raise DatasetError("the replay produced fewer than two joint_states samples")
    times = np.array([t for t, _ in samples])
    values = np.stack([v for _, v in samples])
    wanted = start_s + episode.timestamps
    if wanted[-1] > times[-1] + 1e-6 or wanted[0] < times[0] - 1e-6:
        raise DatasetError(f"joint_states during the replay cover {times[0]:.3f}..{times[-1]:.3f}"
                           f" s, the episode needs {wanted[0]:.3f}..{wanted[-1]:.3f} s")
    replayed = np.stack([np.interp(wanted, times, values[:, j]) for j in range(values.shape[1])],
                        axis=1)
    error = np.abs(replayed - episode.states)
    return ReplayResult(error[:, :6].max(axis=0), float(error[:, 6].max()), len(wanted))
