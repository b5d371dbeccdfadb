"""Write a LeRobot v3.0 dataset episode by episode: parquet with pyarrow, mp4 with ffmpeg.

Each saved episode rewrites the metadata (info, tasks, episodes, stats) and the data file it
went into, atomically, so those always describe the saved episodes. Each camera has one ffmpeg
process encoding its current mp4, episodes back to back at a constant frame rate; the mp4 is
complete once `close` ends the process (or the file grows past the size limit and the next
file starts). Frame k of an episode sits at `from_timestamp + k / fps` in its video.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from types import TracebackType
from typing import IO, Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ar4sim.recording.dataset import stats as stats_mod
from ar4sim.recording.dataset.episodes import EpisodeBuffer
from ar4sim.recording.dataset.layout import (
    ACTION,
    DATA_FILES_SIZE_IN_MB,
    INFO_PATH,
    STATE,
    STATS_PATH,
    TASKS_PATH,
    VIDEO_CRF,
    VIDEO_ENCODER,
    VIDEO_FILES_SIZE_IN_MB,
    VIDEO_GOP,
    VIDEO_PIX_FMT,
    VIDEO_PRESET,
    Camera,
    DatasetError,
    Features,
    FileIndex,
    data_path,
    episodes_path,
    info_json,
    video_path,
    write_json,
)

MB = 1024 * 1024


def ffmpeg_executable() -> str:
    """Return the ffmpeg to encode with: imageio-ffmpeg's (IMAGEIO_FFMPEG_EXE picks another)."""
    try:
        import imageio_ffmpeg

        exe: str = imageio_ffmpeg.get_ffmpeg_exe()
        return exe
    except (ImportError, RuntimeError):
        found = shutil.which("ffmpeg")
        if found is None:
            raise DatasetError(
                "no ffmpeg found: install imageio-ffmpeg (a dependency of ar4sim) or ffmpeg"
            ) from None
        return found


class _Mp4:
    """One mp4 being encoded by an ffmpeg process fed raw RGB frames on its stdin."""

    def __init__(self, path: Path, camera: Camera, fps: int, ffmpeg: str) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self.path = path
        self.frames = 0
        self._log: IO[bytes] = tempfile.TemporaryFile()
        command = [
            ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
            "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{camera.width}x{camera.height}",
            "-framerate", str(fps), "-i", "-",
            "-c:v", VIDEO_ENCODER, "-pix_fmt", VIDEO_PIX_FMT, "-g", str(VIDEO_GOP),
            "-crf", str(VIDEO_CRF), "-preset", VIDEO_PRESET,
            # The moov atom first, so a reader need not seek to the end before the first frame.
            "-movflags", "+faststart", str(path),
        ]  # fmt: skip
        try:
            self._proc = subprocess.Popen(command, stdin=subprocess.PIPE,
                                          stdout=subprocess.DEVNULL, stderr=self._log)
        except OSError as exc:
            raise DatasetError(f"cannot start ffmpeg ({ffmpeg}): {exc}") from exc

    def write(self, frame: np.ndarray) -> None:
        """Encode one frame."""
        assert self._proc.stdin is not None
        try:
            self._proc.stdin.write(np.ascontiguousarray(frame).tobytes())
        except BrokenPipeError:
            self.close()  # raises with ffmpeg's own words
            raise DatasetError(f"ffmpeg stopped while encoding {self.path}") from None
        self.frames += 1

    def size_bytes(self) -> int:
        """Return how much of the file is on disk so far."""
        try:
            return self.path.stat().st_size
        except FileNotFoundError:
            return 0

    def close(self) -> None:
        """Finish the file; DatasetError with ffmpeg's message if it failed."""
        if self._proc.stdin is not None and not self._proc.stdin.closed:
            try:
                self._proc.stdin.close()
            except BrokenPipeError:
                pass
        code = self._proc.wait()
        self._log.seek(0)
        message = self._log.read().decode(errors="replace").strip()
        self._log.close()
        if code != 0:
            raise DatasetError(f"ffmpeg failed on {self.path} (exit {code}): {message}")


class _CameraVideos:
    """One camera's mp4 files: episodes appended to the current one, a new one past the limit."""

    def __init__(self, root: Path, camera: Camera, fps: int, ffmpeg: str,
                 limit_bytes: int) -> None:
        self.root, self.camera, self.fps, self.ffmpeg = root, camera, fps, ffmpeg
        self.limit_bytes = limit_bytes
        self.index = FileIndex()
        self._mp4: _Mp4 | None = None

    def append(self, episode: EpisodeBuffer) -> tuple[FileIndex, float, float]:
        """Encode the episode's frames; return its file and its time range in that file."""
        if self._mp4 is not None and self._mp4.size_bytes() >= self.limit_bytes:
            self._mp4.close()
            self._mp4 = None
            self.index = self.index.next()
        if self._mp4 is None:
            path = self.root / video_path(self.camera.key, self.index)
            self._mp4 = _Mp4(path, self.camera, self.fps, self.ffmpeg)
        start = self._mp4.frames
        for frame in episode.frames(self.camera.name):
            self._mp4.write(frame)
        return self.index, start / self.fps, self._mp4.frames / self.fps

    def close(self) -> None:
        """Finish the current file."""
        if self._mp4 is not None:
            mp4, self._mp4 = self._mp4, None
            mp4.close()


def _vector_type(size: int) -> pa.DataType:
    return pa.list_(pa.float32(), size)


class DatasetWriter:
    """Writes episodes into a new dataset at `root` (refuses a directory that holds anything)."""

    def __init__(self, root: Path, features: Features, fps: int, robot_type: str | None = None,
                 *, ffmpeg: str | None = None, data_file_mb: float = DATA_FILES_SIZE_IN_MB,
                 video_file_mb: float = VIDEO_FILES_SIZE_IN_MB) -> None:
        if not isinstance(fps, int) or fps <= 0:
            raise DatasetError(f"fps must be a whole number above 0, not {fps!r}")
        root = Path(root)
        if root.exists() and (not root.is_dir() or any(root.iterdir())):
            raise DatasetError(
                f"{root} already exists and is not an empty directory; give -o a new directory"
            )
        root.mkdir(parents=True, exist_ok=True)
        self.root, self.features, self.fps, self.robot_type = root, features, fps, robot_type
        self._data_limit = int(data_file_mb * MB)
        ffmpeg = ffmpeg or (ffmpeg_executable() if features.cameras else "")
        self._videos = {
            c.name: _CameraVideos(root, c, fps, ffmpeg, int(video_file_mb * MB))
            for c in features.cameras
        }
        self._tasks: dict[str, int] = {}
        self._episodes: list[dict[str, Any]] = []
        self._episode_stats: list[dict[str, stats_mod.Stats]] = []
        self._data_index = FileIndex()
        self._data_tables: list[pa.Table] = []
        self._total_frames = 0
        self._closed = False

    @property
    def total_episodes(self) -> int:
        """Return the number of saved episodes."""
        return len(self._episodes)

    @property
    def total_frames(self) -> int:
        """Return the number of saved frames."""
        return self._total_frames

    def save(self, episode: EpisodeBuffer) -> int:
        """Write `episode` into the dataset and return its index; the buffer is then closed."""
        if self._closed:
            raise DatasetError("the dataset writer is closed")
        if episode.features != self.features:
            raise DatasetError("the episode's features differ from the dataset's")
        length = episode.length
        if length == 0:
            raise DatasetError("an episode with no frames cannot be saved")
        try:
            index = len(self._episodes)
            task_index = self._tasks.setdefault(episode.task, len(self._tasks))
            table = self._frames_table(episode, index, task_index)
            row: dict[str, Any] = {"episode_index": index, "tasks": [episode.task],
                                   "length": length}
            data_file = self._add_data(table)
            row["data/chunk_index"] = data_file.chunk_index
            row["data/file_index"] = data_file.file_index
            row["dataset_from_index"] = self._total_frames
            row["dataset_to_index"] = self._total_frames + length
            for camera in self.features.cameras:
                file, start_s, end_s = self._videos[camera.name].append(episode)
                prefix = f"videos/{camera.key}"
                row[f"{prefix}/chunk_index"] = file.chunk_index
                row[f"{prefix}/file_index"] = file.file_index
                row[f"{prefix}/from_timestamp"] = start_s
                row[f"{prefix}/to_timestamp"] = end_s
            row["meta/episodes/chunk_index"] = 0
            row["meta/episodes/file_index"] = 0
            ep_stats = self._stats_of(episode, table)
            for feature, values in ep_stats.items():
                for name in stats_mod.STAT_NAMES:
                    row[f"stats/{feature}/{name}"] = np.asarray(values[name]).tolist()
        finally:
            episode.close()
        self._episodes.append(row)
        self._episode_stats.append(ep_stats)
        self._total_frames += length
        self._write_meta()
        return index

    def _frames_table(self, episode: EpisodeBuffer, index: int, task_index: int) -> pa.Table:
        length = episode.length
        frame_index = np.arange(length, dtype=np.int64)
        nstate, naction = len(self.features.state_names), len(self.features.action_names)
        return pa.table({
            STATE: pa.FixedSizeListArray.from_arrays(
                pa.array(episode.states().reshape(-1), pa.float32()), nstate),
            ACTION: pa.FixedSizeListArray.from_arrays(
                pa.array(episode.actions().reshape(-1), pa.float32()), naction),
            # float32, as lerobot stores it; frame k is at exactly k / fps before rounding.
            "timestamp": pa.array((frame_index / self.fps).astype(np.float32)),
            "frame_index": pa.array(frame_index),
            "episode_index": pa.array(np.full(length, index, np.int64)),
            "index": pa.array(self._total_frames + frame_index),
            "task_index": pa.array(np.full(length, task_index, np.int64)),
        })  # fmt: skip

    def _add_data(self, table: pa.Table) -> FileIndex:
        held = sum(t.nbytes for t in self._data_tables)
        if self._data_tables and held + table.nbytes > self._data_limit:
            self._data_index = self._data_index.next()
            self._data_tables = []
        self._data_tables.append(table)
        self._write_parquet(data_path(self._data_index), pa.concat_tables(self._data_tables))
        return self._data_index

    def _stats_of(self, episode: EpisodeBuffer, table: pa.Table) -> dict[str, stats_mod.Stats]:
        result = {STATE: stats_mod.vector_stats(episode.states()),
                  ACTION: stats_mod.vector_stats(episode.actions())}
        for name in ("timestamp", "frame_index", "episode_index", "index", "task_index"):
            result[name] = stats_mod.vector_stats(table.column(name).to_numpy())
        for camera in self.features.cameras:
            sample = (episode.frame(camera.name, k)
                      for k in stats_mod.sample_indices(episode.length))
            result[camera.key] = stats_mod.image_stats(sample, episode.length)
        return result

    def _write_parquet(self, relative: str, table: pa.Table) -> None:
        path = self.root / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.tmp")
        pq.write_table(table, tmp)
        os.replace(tmp, path)

    def _write_meta(self) -> None:
        self._write_parquet(episodes_path(FileIndex()), pa.Table.from_pylist(self._episodes))
        self._write_parquet(TASKS_PATH, tasks_table(self._tasks))
        merged = {
            feature: stats_mod.merge([s[feature] for s in self._episode_stats])
            for feature in self._episode_stats[0]
        }
        write_json(self.root / STATS_PATH, stats_mod.to_json(merged))
        write_json(self.root / INFO_PATH, info_json(
            self.features, self.fps, self.robot_type, len(self._episodes), self._total_frames,
            len(self._tasks)))

    def close(self) -> None:
        """Finish every video; the dataset is complete afterwards."""
        if self._closed:
            return
        self._closed = True
        errors = []
        for videos in self._videos.values():
            try:
                videos.close()
            except DatasetError as exc:
                errors.append(str(exc))
        if errors:
            raise DatasetError("; ".join(errors))

    def __enter__(self) -> DatasetWriter:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def tasks_table(tasks: dict[str, int]) -> pa.Table:
    """Return `meta/tasks.parquet`'s table: `task_index`, with `task` as the pandas index.

    lerobot reads the file with pandas; without the index metadata every sample's task would
    come back as its number instead of its text. pandas is not needed to write it: the metadata
    is the JSON pandas itself stores.
    """
    ordered = sorted(tasks.items(), key=lambda item: item[1])
    table = pa.table({
        "task_index": pa.array([i for _, i in ordered], pa.int64()),
        "task": pa.array([t for t, _ in ordered], pa.string()),
    })  # fmt: skip
    pandas_meta = {
        "index_columns": ["task"],
        "column_indexes": [{"name": None, "field_name": None, "pandas_type": "unicode",
                            "numpy_type": "object", "metadata": {"encoding": "UTF-8"}}],
        "columns": [
            {"name": "task_index", "field_name": "task_index", "pandas_type": "int64",
             "numpy_type": "int64", "metadata": None},
            {"name": "task", "field_name": "task", "pandas_type": "unicode",
             "numpy_type": "object", "metadata": None},
        ],
        "creator": {"library": "pyarrow", "version": pa.__version__},
        "pandas_version": "2.2.3",
    }
    return table.replace_schema_metadata({"pandas": json.dumps(pandas_meta)})
