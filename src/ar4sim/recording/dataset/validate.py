"""Check a LeRobot v3.0 dataset the way lerobot's loader would, with pyarrow and ffprobe only.

The checks are those that agreed with lerobot on every variant tried (spec §4.12): version,
keys, totals, contiguous indices, per-episode ranges and timestamps, the tasks table's pandas
index, every mp4's rate, pixel format, size and frame times, and a full `stats.json`.
`problems(root)` lists what is wrong (empty: the dataset is good); `check(root)` raises.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ar4sim.recording.dataset.layout import (
    CODEBASE_VERSION,
    DATA_PATH,
    INDEX_FEATURES,
    STATS_PATH,
    TASKS_PATH,
    TIMESTAMP_TOLERANCE_S,
    VIDEO_PATH,
    VIDEO_PIX_FMT,
    DatasetError,
    read_info,
)
from ar4sim.recording.dataset.stats import STAT_NAMES

MAX_LISTED = 5
"""Problems of one kind listed before the rest are counted."""


class _Problems:
    def __init__(self) -> None:
        self.items: list[str] = []

    def add(self, text: str) -> None:
        self.items.append(text)


def check(root: Path) -> None:
    """Raise DatasetError listing every problem of the dataset at `root`, if it has any."""
    found = problems(root)
    if found:
        raise DatasetError(f"{root} is not a valid LeRobot v3.0 dataset:\n  " +
                           "\n  ".join(found))


def problems(root: Path) -> list[str]:
    """Return what is wrong with the dataset at `root` (empty when nothing is)."""
    root = Path(root)
    out = _Problems()
    try:
        info = read_info(root)
    except DatasetError as exc:
        return [str(exc)]
    _check_info(info, out)
    if out.items:
        return out.items  # the rest is read through info.json; it must be sound first
    fps = int(info["fps"])
    data = _read_all(root, "data", out)
    episodes = _read_all(root, "meta/episodes", out)
    if data is None or episodes is None:
        return out.items
    _check_totals(info, data, episodes, out)
    _check_episodes(root, info, data, episodes, fps, out)
    _check_tasks(root, info, data, out)
    _check_videos(root, info, episodes, fps, out)
    _check_stats(root, info, out)
    return out.items


def _check_info(info: dict[str, Any], out: _Problems) -> None:
    if info.get("codebase_version") != CODEBASE_VERSION:
        out.add(f"info.json codebase_version is {info.get('codebase_version')!r}, "
                f"not {CODEBASE_VERSION!r}")
    fps = info.get("fps")
    if not isinstance(fps, int) or isinstance(fps, bool) or fps <= 0:
        out.add(f"info.json fps is {fps!r}; it must be a whole number above 0")
    features = info.get("features")
    if not isinstance(features, dict):
        out.add("info.json has no 'features' map")
        return
    for key in features:
        if "/" in key:
            out.add(f"feature key {key!r} holds '/', which lerobot uses as a separator")
    for key in INDEX_FEATURES:
        if key not in features:
            out.add(f"info.json features lack {key!r}")
    for key, feature in features.items():
        if not isinstance(feature, dict) or "dtype" not in feature or "shape" not in feature:
            out.add(f"feature {key!r} needs 'dtype' and 'shape'")
    if info.get("data_path") != DATA_PATH:
        out.add(f"info.json data_path is {info.get('data_path')!r}, not {DATA_PATH!r}")
    videos = [k for k, f in features.items() if isinstance(f, dict) and f.get("dtype") == "video"]
    if videos and info.get("video_path") != VIDEO_PATH:
        out.add(f"info.json video_path is {info.get('video_path')!r}, not {VIDEO_PATH!r}")


def _read_all(root: Path, folder: str, out: _Problems) -> pa.Table | None:
    files = sorted((root / folder).glob("chunk-*/file-*.parquet"))
    if not files:
        out.add(f"{folder}/ holds no chunk-*/file-*.parquet")
        return None
    try:
        return pa.concat_tables([pq.read_table(f) for f in files], promote_options="default")
    except (OSError, pa.ArrowException) as exc:
        out.add(f"{folder}/ cannot be read as parquet: {exc}")
        return None


def _column(table: pa.Table, name: str, where: str, out: _Problems) -> np.ndarray | None:
    if name not in table.column_names:
        out.add(f"{where} has no column {name!r}")
        return None
    return np.asarray(table.column(name).to_pylist(), dtype=object)


def _check_totals(info: dict[str, Any], data: pa.Table, episodes: pa.Table,
                  out: _Problems) -> None:
    if info.get("total_frames") != data.num_rows:
        out.add(f"info.json total_frames is {info.get('total_frames')}, the data has "
                f"{data.num_rows} rows")
    if info.get("total_episodes") != episodes.num_rows:
        out.add(f"info.json total_episodes is {info.get('total_episodes')}, meta/episodes has "
                f"{episodes.num_rows} rows")
    index = _column(data, "index", "data", out)
    if index is not None and not np.array_equal(index.astype(np.int64),
                                                np.arange(data.num_rows)):
        out.add("data column 'index' is not 0..N-1 in file order")
    features = info["features"]
    for key, feature in features.items():
        if feature.get("dtype") in ("video", "image") or key not in data.column_names:
            if feature.get("dtype") not in ("video", "image"):
                out.add(f"data has no column for feature {key!r}")
            continue
        kind = data.schema.field(key).type
        shape = list(feature["shape"])
        if pa.types.is_fixed_size_list(kind):
            if [kind.list_size] != shape:
                out.add(f"data column {key!r} holds {kind.list_size} values; info says {shape}")
        elif shape != [1]:
            out.add(f"data column {key!r} is {kind}; info says shape {shape}")


def _check_episodes(root: Path, info: dict[str, Any], data: pa.Table, episodes: pa.Table,
                    fps: int, out: _Problems) -> None:
    needed = ("episode_index", "length", "dataset_from_index", "dataset_to_index",
              "data/chunk_index", "data/file_index", "tasks")
    missing = [c for c in needed if c not in episodes.column_names]
    if missing:
        out.add(f"meta/episodes lacks columns {missing}")
        return
    ep = {c: episodes.column(c).to_pylist() for c in needed}
    if ep["episode_index"] != list(range(episodes.num_rows)):
        out.add(f"meta/episodes episode_index is {ep['episode_index'][:10]}, not 0..E-1")
    columns = {c: data.column(c).to_numpy() for c in ("episode_index", "frame_index", "index",
                                                      "timestamp") if c in data.column_names}
    if len(columns) < 4:
        out.add("data lacks one of episode_index, frame_index, index, timestamp")
        return
    bad = 0
    for row in range(episodes.num_rows):
        e, length = ep["episode_index"][row], ep["length"][row]
        start, end = ep["dataset_from_index"][row], ep["dataset_to_index"][row]
        if end - start != length:
            out.add(f"episode {e}: dataset_to_index - dataset_from_index = {end - start}, "
                    f"length = {length}")
        mask = columns["episode_index"] == e
        frames = columns["frame_index"][mask]
        if len(frames) != length:
            out.add(f"episode {e}: {len(frames)} data rows, length says {length}")
            continue
        if not np.array_equal(frames, np.arange(length)):
            out.add(f"episode {e}: frame_index is not 0..{length - 1}")
        if not np.array_equal(columns["index"][mask], np.arange(start, end)):
            out.add(f"episode {e}: its rows' index is not {start}..{end - 1}")
        drift = np.abs(columns["timestamp"][mask].astype(np.float64) - frames / fps)
        if drift.size and drift.max() > TIMESTAMP_TOLERANCE_S:
            bad += 1
            if bad <= MAX_LISTED:
                out.add(f"episode {e}: timestamp is off frame_index/fps by {drift.max():.6f} s "
                        f"(tolerance {TIMESTAMP_TOLERANCE_S} s)")
        where = DATA_PATH.format(chunk_index=ep["data/chunk_index"][row],
                                 file_index=ep["data/file_index"][row])
        try:
            held = pq.read_table(root / where, columns=["episode_index"]).column(0).to_numpy()
        except (OSError, pa.ArrowException) as exc:
            out.add(f"episode {e}: its data file {where} cannot be read: {exc}")
            continue
        if int((held == e).sum()) != length:
            out.add(f"episode {e}: {where} holds {int((held == e).sum())} of its {length} rows")


def _check_tasks(root: Path, info: dict[str, Any], data: pa.Table, out: _Problems) -> None:
    path = root / TASKS_PATH
    try:
        tasks = pq.read_table(path)
    except (OSError, pa.ArrowException) as exc:
        out.add(f"{TASKS_PATH} cannot be read: {exc}")
        return
    meta = (tasks.schema.metadata or {}).get(b"pandas")
    index_columns = json.loads(meta).get("index_columns") if meta else None
    if index_columns != ["task"]:
        out.add(f"{TASKS_PATH} does not keep 'task' as its pandas index (index_columns "
                f"{index_columns}); lerobot would give every sample its task's number as text")
    if "task_index" not in tasks.column_names or "task" not in tasks.column_names:
        out.add(f"{TASKS_PATH} needs columns task_index and task, has {tasks.column_names}")
        return
    if info.get("total_tasks") != tasks.num_rows:
        out.add(f"info.json total_tasks is {info.get('total_tasks')}, {TASKS_PATH} has "
                f"{tasks.num_rows}")
    known = set(tasks.column("task_index").to_pylist())
    used = set(data.column("task_index").to_pylist()) if "task_index" in data.column_names \
        else set()
    if used - known:
        out.add(f"data uses task_index {sorted(used - known)} that {TASKS_PATH} lacks")


def _ffprobe(path: Path) -> dict[str, Any]:
    exe = shutil.which("ffprobe")
    if exe is None:
        raise DatasetError("ffprobe is not installed, so the videos cannot be checked "
                           "(Debian: apt install ffmpeg)")
    done = subprocess.run(
        [exe, "-v", "error", "-select_streams", "v:0", "-show_entries",
         "stream=codec_name,width,height,pix_fmt,avg_frame_rate:packet=pts_time",
         "-of", "json", str(path)],
        capture_output=True, text=True, timeout=120, check=False,
    )
    if done.returncode != 0:
        raise DatasetError(f"ffprobe cannot read {path}: {done.stderr.strip()}")
    result: dict[str, Any] = json.loads(done.stdout)
    return result


def _check_videos(root: Path, info: dict[str, Any], episodes: pa.Table, fps: int,
                  out: _Problems) -> None:
    for key, feature in info["features"].items():
        if feature.get("dtype") != "video":
            continue
        prefix = f"videos/{key}"
        cols = [f"{prefix}/{n}" for n in ("chunk_index", "file_index", "from_timestamp",
                                          "to_timestamp")]
        if any(c not in episodes.column_names for c in cols):
            out.add(f"meta/episodes lacks the columns {cols}")
            continue
        rows = list(zip(episodes.column("episode_index").to_pylist(),
                        episodes.column("length").to_pylist(),
                        *(episodes.column(c).to_pylist() for c in cols), strict=True))
        probed: dict[str, tuple[dict[str, Any], np.ndarray] | None] = {}
        for episode, length, chunk, file, start_s, end_s in rows:
            where = VIDEO_PATH.format(video_key=key, chunk_index=chunk, file_index=file)
            if where not in probed:
                probed[where] = _probe_file(root / where, key, feature, fps, out)
            found = probed[where]
            if found is None:
                continue
            _, pts = found
            if abs((end_s - start_s) - length / fps) > TIMESTAMP_TOLERANCE_S:
                out.add(f"episode {episode} {key}: from/to_timestamp span {end_s - start_s:.6f}"
                        f" s for {length} frames at {fps} fps")
            wanted = start_s + np.arange(length) / fps
            nearest = np.abs(pts[np.clip(np.searchsorted(pts, wanted), 0, len(pts) - 1)] - wanted)
            before = np.abs(pts[np.clip(np.searchsorted(pts, wanted) - 1, 0, len(pts) - 1)]
                            - wanted)
            miss = np.minimum(nearest, before) > TIMESTAMP_TOLERANCE_S
            if miss.any():
                k = int(np.argmax(miss))
                out.add(f"episode {episode} {key}: {int(miss.sum())} frames have no video frame "
                        f"within {TIMESTAMP_TOLERANCE_S} s (first: frame {k} at "
                        f"{wanted[k]:.4f} s in {where})")


def _probe_file(path: Path, key: str, feature: dict[str, Any], fps: int,
                out: _Problems) -> tuple[dict[str, Any], np.ndarray] | None:
    if not path.is_file():
        out.add(f"{key}: video {path.name} is missing ({path})")
        return None
    try:
        probe = _ffprobe(path)
    except DatasetError as exc:
        out.add(str(exc))
        return None
    streams = probe.get("streams") or []
    if not streams:
        out.add(f"{path}: no video stream")
        return None
    stream = streams[0]
    if stream.get("avg_frame_rate") and Fraction(stream["avg_frame_rate"]) != fps:
        out.add(f"{path}: avg_frame_rate {stream['avg_frame_rate']}, the dataset is {fps} fps")
    if stream.get("pix_fmt") != VIDEO_PIX_FMT:
        out.add(f"{path}: pix_fmt {stream.get('pix_fmt')}, not {VIDEO_PIX_FMT}")
    shape = list(feature.get("shape", []))[:2]
    if [stream.get("height"), stream.get("width")] != shape:
        out.add(f"{path}: {stream.get('width')}x{stream.get('height')} px, info says "
                f"height x width {shape}")
    codec = feature.get("info", {}).get("video.codec")
    if codec is not None and stream.get("codec_name") != codec:
        out.add(f"{path}: codec {stream.get('codec_name')}, info says {codec}")
    pts = np.sort(np.array([float(p["pts_time"]) for p in probe.get("packets", [])
                            if "pts_time" in p]))
    if pts.size == 0:
        out.add(f"{path}: no frames")
        return None
    return stream, pts


def _check_stats(root: Path, info: dict[str, Any], out: _Problems) -> None:
    path = root / STATS_PATH
    try:
        stats = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        out.add(f"{STATS_PATH} cannot be read: {exc} (lerobot-train needs it)")
        return
    for key, feature in info["features"].items():
        if key not in stats:
            out.add(f"{STATS_PATH} has no statistics of {key!r}")
            continue
        missing = [n for n in STAT_NAMES if n not in stats[key]]
        if missing:
            out.add(f"{STATS_PATH} {key!r} lacks {missing}")
            continue
        if feature["dtype"] in ("video", "image"):
            expected: tuple[int, ...] = (3, 1, 1)
        else:
            expected = tuple(feature["shape"])
        for name in STAT_NAMES:
            got = np.shape(stats[key][name])
            if name == "count":
                if got != (1,):
                    out.add(f"{STATS_PATH} {key!r} count has shape {got}, not (1,)")
            elif got != expected:
                out.add(f"{STATS_PATH} {key!r} {name} has shape {got}, not {expected}")
