"""One episode being recorded: its frames, held until it is saved or discarded.

States and actions stay in memory (a few floats a frame); camera frames go to a raw scratch
file per camera, since a minute of VGA at 30 fps is 1.6 GB. Nothing reaches the dataset
until the writer takes the episode, so a discarded episode leaves no trace in it.
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import BinaryIO

import numpy as np

from ar4sim.recording.dataset.layout import Camera, DatasetError, Features


class EpisodeBuffer:
    """The frames of one episode of `task`, in the shape `features` declares."""

    def __init__(self, features: Features, task: str, scratch_dir: Path | None = None) -> None:
        if not task.strip():
            raise DatasetError("an episode needs a task: a sentence saying what is done")
        self.features = features
        self.task = task
        self._states: list[np.ndarray] = []
        self._actions: list[np.ndarray] = []
        self._dir = tempfile.TemporaryDirectory(prefix="ar4sim-episode-", dir=scratch_dir)
        self._files: dict[str, BinaryIO] = {
            c.name: open(Path(self._dir.name) / f"{c.name}.rgb", "w+b")  # noqa: SIM115
            for c in features.cameras
        }

    @property
    def length(self) -> int:
        """Return the number of frames so far."""
        return len(self._states)

    def add(self, state: Sequence[float] | np.ndarray, action: Sequence[float] | np.ndarray,
            images: Mapping[str, np.ndarray] | None = None) -> None:
        """Append one frame; DatasetError if a vector or an image has the wrong shape."""
        state_v = _vector(state, len(self.features.state_names), "observation.state")
        action_v = _vector(action, len(self.features.action_names), "action")
        images = images or {}
        for camera in self.features.cameras:
            if camera.name not in images:
                raise DatasetError(f"frame {self.length} has no image of camera '{camera.name}'")
            image = np.asarray(images[camera.name])
            if image.shape != (camera.height, camera.width, 3) or image.dtype != np.uint8:
                raise DatasetError(
                    f"camera '{camera.name}' gave a {image.dtype} image of shape {image.shape};"
                    f" the dataset holds uint8 ({camera.height}, {camera.width}, 3)"
                )
        for camera in self.features.cameras:
            self._files[camera.name].write(np.ascontiguousarray(images[camera.name]).tobytes())
        self._states.append(state_v)
        self._actions.append(action_v)

    def states(self) -> np.ndarray:
        """Return the states, frames x entries (float32)."""
        return np.stack(self._states) if self._states else np.zeros((0, 0), np.float32)

    def actions(self) -> np.ndarray:
        """Return the actions, frames x entries (float32)."""
        return np.stack(self._actions) if self._actions else np.zeros((0, 0), np.float32)

    def _camera(self, name: str) -> Camera:
        for camera in self.features.cameras:
            if camera.name == name:
                return camera
        raise DatasetError(f"no camera '{name}'; the episode has "
                           f"{[c.name for c in self.features.cameras]}")

    def frames(self, name: str) -> Iterator[np.ndarray]:
        """Yield camera `name`'s frames in order."""
        for k in range(self.length):
            yield self.frame(name, k)

    def frame(self, name: str, index: int) -> np.ndarray:
        """Return frame `index` of camera `name` (H x W x 3 uint8)."""
        camera = self._camera(name)
        size = camera.height * camera.width * 3
        stream = self._files[name]
        stream.flush()
        stream.seek(index * size)
        data = stream.read(size)
        stream.seek(0, 2)  # further frames are appended
        return np.frombuffer(data, np.uint8).reshape(camera.height, camera.width, 3)

    def close(self) -> None:
        """Drop the scratch files."""
        for stream in self._files.values():
            stream.close()
        self._dir.cleanup()


def _vector(values: Sequence[float] | np.ndarray, size: int, what: str) -> np.ndarray:
    vector = np.asarray(values, dtype=np.float32)
    if vector.shape != (size,):
        raise DatasetError(f"{what} has {vector.size} entries; the dataset declares {size}")
    if not np.all(np.isfinite(vector)):
        raise DatasetError(f"{what} holds a non-finite value: {vector.tolist()}")
    return vector
