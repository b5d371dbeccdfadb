"""Where a LeRobot v3.0 dataset keeps what, and what `meta/info.json` says about its features.

Paths, size limits and feature keys follow lerobot 0.6 (`CODEBASE_VERSION = "v3.0"`); the
values are the ones lerobot itself writes, so a dataset from here and one from lerobot differ
only in content.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

CODEBASE_VERSION = "v3.0"
CHUNKS_SIZE = 1000
"""Files per chunk directory before the chunk index goes up."""
DATA_FILES_SIZE_IN_MB = 100
VIDEO_FILES_SIZE_IN_MB = 200

INFO_PATH = "meta/info.json"
STATS_PATH = "meta/stats.json"
TASKS_PATH = "meta/tasks.parquet"
EPISODES_PATH = "meta/episodes/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
DATA_PATH = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
VIDEO_PATH = "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4"

STATE = "observation.state"
ACTION = "action"
IMAGE_PREFIX = "observation.images."
# The columns every frame has besides the features; lerobot adds them to every dataset.
INDEX_FEATURES = ("timestamp", "frame_index", "episode_index", "index", "task_index")

TIMESTAMP_TOLERANCE_S = 1e-4
"""How far a frame's time may be from a decoded video frame (lerobot's `tolerance_s`)."""

# How the videos are encoded: H.264 plays everywhere and decodes fast; a GOP of 2 keeps random
# access cheap for training, as lerobot's own default does.
VIDEO_CODEC = "h264"
VIDEO_ENCODER = "libx264"
VIDEO_PIX_FMT = "yuv420p"
VIDEO_GOP = 2
VIDEO_CRF = 23
VIDEO_PRESET = "veryfast"


class DatasetError(Exception):
    """A dataset cannot be written, read or replayed as asked; the message says why."""


@dataclass(frozen=True)
class FileIndex:
    """Which file of a kind (data, one camera's video, episodes) is being filled."""

    chunk_index: int = 0
    file_index: int = 0

    def next(self) -> FileIndex:
        """Return the index of the file after this one (a new chunk after CHUNKS_SIZE files)."""
        if self.file_index + 1 >= CHUNKS_SIZE:
            return FileIndex(self.chunk_index + 1, 0)
        return FileIndex(self.chunk_index, self.file_index + 1)


def data_path(index: FileIndex) -> str:
    """Return the data parquet's path relative to the dataset root."""
    return DATA_PATH.format(chunk_index=index.chunk_index, file_index=index.file_index)


def video_path(video_key: str, index: FileIndex) -> str:
    """Return one camera's mp4 path relative to the dataset root."""
    return VIDEO_PATH.format(
        video_key=video_key, chunk_index=index.chunk_index, file_index=index.file_index
    )


def episodes_path(index: FileIndex) -> str:
    """Return the episodes parquet's path relative to the dataset root."""
    return EPISODES_PATH.format(chunk_index=index.chunk_index, file_index=index.file_index)


@dataclass(frozen=True)
class Camera:
    """One camera's video feature: `observation.images.<name>`, frames `height` x `width` RGB."""

    name: str
    height: int
    width: int

    def __post_init__(self) -> None:
        check_key(self.name, "camera name")
        if self.height <= 0 or self.width <= 0:
            raise DatasetError(f"camera '{self.name}': size {self.width}x{self.height} is empty")
        # libx264 with 4:2:0 chroma halves both dimensions, so it refuses odd ones.
        if self.height % 2 or self.width % 2:
            raise DatasetError(
                f"camera '{self.name}' is {self.width}x{self.height}; H.264 yuv420p video needs "
                "an even width and height (crop or scale the camera by one pixel)"
            )

    @property
    def key(self) -> str:
        """Return the feature key, `observation.images.<name>`."""
        return IMAGE_PREFIX + self.name


def check_key(key: str, what: str) -> None:
    """Refuse a feature key lerobot cannot take: empty, or with '/' (its column separator)."""
    if not key or "/" in key:
        raise DatasetError(
            f"{what} {key!r} is not valid: it must be non-empty and hold no '/' "
            "(lerobot joins episode columns with '/')"
        )


@dataclass(frozen=True)
class Features:
    """What each frame holds: a state vector, an action vector (named entries) and cameras."""

    state_names: tuple[str, ...]
    action_names: tuple[str, ...]
    cameras: tuple[Camera, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        if not self.state_names or not self.action_names:
            raise DatasetError("a dataset needs at least one state and one action entry")
        names = [c.name for c in self.cameras]
        if len(set(names)) != len(names):
            raise DatasetError(f"camera names repeat: {names}")

    @property
    def video_keys(self) -> list[str]:
        """Return the cameras' feature keys, in the order given."""
        return [c.key for c in self.cameras]

    def info_features(self, fps: int) -> dict[str, Any]:
        """Return `info.json`'s `features` map, the index columns included."""
        features: dict[str, Any] = {
            STATE: {"dtype": "float32", "shape": [len(self.state_names)],
                    "names": list(self.state_names)},
            ACTION: {"dtype": "float32", "shape": [len(self.action_names)],
                     "names": list(self.action_names)},
        }
        for camera in self.cameras:
            features[camera.key] = {
                "dtype": "video",
                "shape": [camera.height, camera.width, 3],
                "names": ["height", "width", "channels"],
                "info": video_info(camera, fps),
            }
        features["timestamp"] = {"dtype": "float32", "shape": [1], "names": None}
        for name in INDEX_FEATURES[1:]:
            features[name] = {"dtype": "int64", "shape": [1], "names": None}
        return features


def video_info(camera: Camera, fps: int) -> dict[str, Any]:
    """Return the `info` block lerobot writes for a video feature encoded as here."""
    return {
        "video.height": camera.height,
        "video.width": camera.width,
        "video.codec": VIDEO_CODEC,
        "video.pix_fmt": VIDEO_PIX_FMT,
        "video.is_depth_map": False,
        "video.fps": fps,
        "video.channels": 3,
        "video.g": VIDEO_GOP,
        "video.crf": VIDEO_CRF,
        "video.preset": VIDEO_PRESET,
        "video.fast_decode": 0,
        "video.video_backend": "pyav",
        "video.extra_options": {},
        "has_audio": False,
    }


def info_json(features: Features, fps: int, robot_type: str | None, total_episodes: int,
              total_frames: int, total_tasks: int) -> dict[str, Any]:
    """Return `meta/info.json` for a dataset of these features and totals."""
    return {
        "codebase_version": CODEBASE_VERSION,
        "robot_type": robot_type,
        "total_episodes": total_episodes,
        "total_frames": total_frames,
        "total_tasks": total_tasks,
        "chunks_size": CHUNKS_SIZE,
        "data_files_size_in_mb": DATA_FILES_SIZE_IN_MB,
        "video_files_size_in_mb": VIDEO_FILES_SIZE_IN_MB,
        "fps": fps,
        "splits": {"train": f"0:{total_episodes}"},
        "data_path": DATA_PATH,
        "video_path": VIDEO_PATH if features.cameras else None,
        "features": features.info_features(fps),
    }


def read_info(root: Path) -> dict[str, Any]:
    """Return a dataset's `meta/info.json`; DatasetError if it is missing or not JSON."""
    path = root / INFO_PATH
    try:
        info: dict[str, Any] = json.loads(path.read_text())
    except FileNotFoundError:
        raise DatasetError(f"{root} is not a dataset: it has no {INFO_PATH}") from None
    except (OSError, ValueError) as exc:
        raise DatasetError(f"{path} cannot be read as JSON: {exc}") from exc
    return info


def features_of(info: Mapping[str, Any]) -> Features:
    """Return the Features an `info.json` declares (what replay and appending need)."""
    feats = info.get("features", {})
    try:
        cameras = tuple(
            Camera(key[len(IMAGE_PREFIX):], int(f["shape"][0]), int(f["shape"][1]))
            for key, f in feats.items() if f.get("dtype") == "video"
        )
        return Features(tuple(feats[STATE]["names"]), tuple(feats[ACTION]["names"]), cameras)
    except (KeyError, TypeError, IndexError) as exc:
        raise DatasetError(f"info.json lacks a usable '{STATE}' or '{ACTION}' feature: "
                           f"{exc!r}") from exc


def write_atomically(path: Path, data: bytes) -> None:
    """Write `data` to `path` through a temporary file, so a reader never sees half of it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json(path: Path, value: Any) -> None:
    """Write `value` as indented JSON, atomically."""
    write_atomically(path, (json.dumps(value, indent=4) + "\n").encode())


def names_for_arm(joints: Sequence[str], gripper: str = "gripper") -> tuple[str, ...]:
    """Return the entry names of one arm's vector: `<joint>.pos` per joint, then the gripper's."""
    return tuple(f"{j}.pos" for j in joints) + (f"{gripper}.pos",)
