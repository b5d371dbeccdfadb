"""The v3.0 writer and the checker, without a running system: synthetic episodes in, files checked.

One dataset of three episodes (two tasks, one camera whose frames change colour with the frame
number) serves the module; each check of the checker spoils a copy of it in one way and expects
that problem, and only that kind, to be reported.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from ar4sim.recording.dataset.episodes import EpisodeBuffer
from ar4sim.recording.dataset.layout import Camera, DatasetError, Features, names_for_arm
from ar4sim.recording.dataset.stats import STAT_NAMES
from ar4sim.recording.dataset.validate import problems
from ar4sim.recording.dataset.writer import DatasetWriter

FPS = 30
LENGTHS = [30, 45, 20]
TASKS = ["wave", "pick the cube", "wave"]
H, W = 48, 64
NAMES = names_for_arm([f"joint_{i}" for i in range(1, 7)])
FEATURES = Features(NAMES, NAMES, (Camera("top", H, W),))


def _frame(episode: int, k: int) -> np.ndarray:
    """Return frame k of an episode: red counts frames, green tells the episodes apart."""
    image = np.zeros((H, W, 3), np.uint8)
    image[:, :, 0] = (8 * k) % 256
    image[:, :, 1] = 80 * episode
    return image


def _state(episode: int, k: int) -> np.ndarray:
    return np.array([episode + 0.01 * k * (j + 1) for j in range(7)], np.float32)


def write_dataset(root: Path, **limits: float) -> None:
    """Write the module's three episodes into `root`."""
    with DatasetWriter(root, FEATURES, FPS, "ar4", **limits) as writer:
        for e, (length, task) in enumerate(zip(LENGTHS, TASKS, strict=True)):
            episode = EpisodeBuffer(FEATURES, task)
            for k in range(length):
                episode.add(_state(e, k), _state(e, k + 1), {"top": _frame(e, k)})
            assert writer.save(episode) == e


@pytest.fixture(scope="module")
def dataset(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("writer") / "ds"
    write_dataset(root)
    return root


def test_the_written_dataset_passes_the_checker(dataset: Path) -> None:
    assert problems(dataset) == []
    info = json.loads((dataset / "meta/info.json").read_text())
    assert (info["codebase_version"], info["total_episodes"], info["total_frames"],
            info["total_tasks"], info["splits"]) == ("v3.0", 3, sum(LENGTHS), 2, {"train": "0:3"})
    video = info["features"]["observation.images.top"]
    assert video["shape"] == [H, W, 3] and video["info"]["video.codec"] == "h264"


def test_data_rows_hold_every_frame_with_its_indices(dataset: Path) -> None:
    table = pq.read_table(dataset / "data/chunk-000/file-000.parquet")
    schema = table.schema
    assert schema.field("observation.state").type == pa.list_(pa.float32(), 7)
    assert schema.field("timestamp").type == pa.float32()
    assert table.column("index").to_pylist() == list(range(sum(LENGTHS)))
    frame_index = np.concatenate([np.arange(n) for n in LENGTHS])
    assert table.column("frame_index").to_pylist() == frame_index.tolist()
    assert np.allclose(table.column("timestamp").to_numpy(), frame_index / FPS, atol=1e-6)
    assert table.column("task_index").to_pylist() == [0] * 30 + [1] * 45 + [0] * 20
    states = np.array(table.column("observation.state").to_pylist())
    assert np.allclose(states[31], _state(1, 1))  # episode 1, frame 1
    actions = np.array(table.column("action").to_pylist())
    assert np.allclose(actions[0], _state(0, 1))


def test_episodes_lie_back_to_back_in_the_video(dataset: Path) -> None:
    rows = pq.read_table(dataset / "meta/episodes/chunk-000/file-000.parquet").to_pylist()
    assert [r["length"] for r in rows] == LENGTHS
    assert [r["tasks"] for r in rows] == [[t] for t in TASKS]
    assert [(r["dataset_from_index"], r["dataset_to_index"]) for r in rows] == [
        (0, 30), (30, 75), (75, 95)]
    key = "videos/observation.images.top"
    spans = [(r[f"{key}/from_timestamp"], r[f"{key}/to_timestamp"]) for r in rows]
    assert np.allclose(spans, [(0.0, 1.0), (1.0, 2.5), (2.5, 95 / 30)])
    probe = subprocess.run(
        ["ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
         "stream=pix_fmt,avg_frame_rate:frame=pts_time", "-of", "json",
         str(dataset / "videos/observation.images.top/chunk-000/file-000.mp4")],
        capture_output=True, text=True, check=True)
    found = json.loads(probe.stdout)
    assert found["streams"][0]["pix_fmt"] == "yuv420p"
    assert found["streams"][0]["avg_frame_rate"] == "30/1"
    pts = [float(f["pts_time"]) for f in found["frames"]]
    assert np.allclose(pts, np.arange(95) / FPS, atol=1e-4)
    assert all(r["stats/observation.state/count"] == [r["length"]] for r in rows)


def test_decoded_frames_are_the_frames_written(dataset: Path) -> None:
    from ar4sim.recording.dataset.writer import ffmpeg_executable

    raw = subprocess.run(
        [ffmpeg_executable(), "-v", "error", "-i",
         str(dataset / "videos/observation.images.top/chunk-000/file-000.mp4"),
         "-f", "rawvideo", "-pix_fmt", "rgb24", "-"], capture_output=True, check=True).stdout
    frames = np.frombuffer(raw, np.uint8).reshape(-1, H, W, 3)
    assert len(frames) == 95
    # Frame 40 of the file is frame 10 of episode 1; lossy coding moves a flat colour little.
    assert np.abs(frames[40].astype(int) - _frame(1, 10)).mean() < 4


def test_stats_cover_every_feature_and_agree_with_the_data(dataset: Path) -> None:
    stats = json.loads((dataset / "meta/stats.json").read_text())
    info = json.loads((dataset / "meta/info.json").read_text())
    assert set(stats) == set(info["features"])
    for feature in stats.values():
        assert set(feature) == set(STAT_NAMES)
    states = np.array(pq.read_table(dataset / "data/chunk-000/file-000.parquet")
                      .column("observation.state").to_pylist())
    state = stats["observation.state"]
    assert np.allclose(state["min"], states.min(axis=0))
    assert np.allclose(state["max"], states.max(axis=0))
    assert np.allclose(state["mean"], states.mean(axis=0), atol=1e-6)
    assert np.allclose(state["std"], states.std(axis=0), atol=1e-6)
    assert state["count"] == [95]
    image = stats["observation.images.top"]
    assert np.shape(image["mean"]) == (3, 1, 1) and image["count"] == [95]
    # Blue is never lit; green is 0, 80/255 or 160/255 by episode, weighted by length.
    assert image["max"][2] == [[0.0]]
    assert image["mean"][1][0][0] == pytest.approx((45 * 80 + 20 * 160) / 95 / 255)
    assert stats["episode_index"]["max"] == [2.0]


def test_tasks_keep_their_text_as_the_pandas_index(dataset: Path) -> None:
    table = pq.read_table(dataset / "meta/tasks.parquet")
    assert json.loads(table.schema.metadata[b"pandas"])["index_columns"] == ["task"]
    assert table.to_pylist() == [{"task_index": 0, "task": "wave"},
                                 {"task_index": 1, "task": "pick the cube"}]


def test_small_file_limits_spread_episodes_over_files(tmp_path: Path) -> None:
    root = tmp_path / "ds"
    write_dataset(root, data_file_mb=0.001, video_file_mb=0)
    assert problems(root) == []
    assert len(list((root / "data/chunk-000").glob("file-*.parquet"))) == 3
    rows = pq.read_table(root / "meta/episodes/chunk-000/file-000.parquet").to_pylist()
    assert [r["videos/observation.images.top/file_index"] for r in rows] == [0, 1, 2]
    assert [r["videos/observation.images.top/from_timestamp"] for r in rows] == [0.0] * 3
    assert [r["data/file_index"] for r in rows] == [0, 1, 2]


def _spoilt(dataset: Path, tmp_path: Path, spoil: Callable[[Path], None]) -> list[str]:
    copy = tmp_path / "copy"
    shutil.copytree(dataset, copy)
    spoil(copy)
    return problems(copy)


def _edit_info(key: str, value: object) -> Callable[[Path], None]:
    def edit(root: Path) -> None:
        path = root / "meta/info.json"
        info = json.loads(path.read_text())
        info[key] = value
        path.write_text(json.dumps(info))

    return edit


def _strip_pandas(root: Path) -> None:
    path = root / "meta/tasks.parquet"
    pq.write_table(pq.read_table(path).replace_schema_metadata(None), path)


def _shift_video(root: Path) -> None:
    path = root / "meta/episodes/chunk-000/file-000.parquet"
    rows = pq.read_table(path).to_pylist()
    rows[1]["videos/observation.images.top/from_timestamp"] += 0.5 / FPS
    rows[1]["videos/observation.images.top/to_timestamp"] += 0.5 / FPS
    pq.write_table(pa.Table.from_pylist(rows), path)


def _drop_stat(root: Path) -> None:
    path = root / "meta/stats.json"
    stats = json.loads(path.read_text())
    del stats["action"]["q99"]
    path.write_text(json.dumps(stats))


def _skew_timestamps(root: Path) -> None:
    path = root / "data/chunk-000/file-000.parquet"
    table = pq.read_table(path)
    stamps = table.column("timestamp").to_numpy() * np.float32(1.01)
    table = table.set_column(table.schema.get_field_index("timestamp"), "timestamp",
                             pa.array(stamps, pa.float32()))
    pq.write_table(table, path)


@pytest.mark.parametrize(("spoil", "expected"), [
    (_edit_info("codebase_version", "v2.1"), "codebase_version is 'v2.1'"),
    (_edit_info("fps", 25), "avg_frame_rate 30/1, the dataset is 25 fps"),
    (_edit_info("total_frames", 96), "total_frames is 96, the data has 95 rows"),
    (_strip_pandas, "does not keep 'task' as its pandas index"),
    (_shift_video, "episode 1 observation.images.top: 45 frames have no video frame"),
    (_drop_stat, "'action' lacks ['q99']"),
    (_skew_timestamps, "timestamp is off frame_index/fps"),
    (lambda root: (root / "videos/observation.images.top/chunk-000/file-000.mp4").unlink(),
     "video file-000.mp4 is missing"),
], ids=["version", "fps", "totals", "tasks-index", "video-times", "stats", "timestamps",
        "no-video"])
def test_the_checker_names_what_is_wrong(dataset: Path, tmp_path: Path,
                                         spoil: Callable[[Path], None], expected: str) -> None:
    found = _spoilt(dataset, tmp_path, spoil)
    assert any(expected in line for line in found), found


def test_validate_command_reports_good_and_bad(dataset: Path, tmp_path: Path) -> None:
    from ar4sim.cli.main import main

    assert main(["dataset", "validate", str(dataset)]) == 0
    assert main(["dataset", "validate", str(tmp_path)]) == 1


def test_bad_input_is_refused_with_what_is_valid(tmp_path: Path) -> None:
    with pytest.raises(DatasetError, match="even width and height"):
        Camera("top", 47, 64)
    with pytest.raises(DatasetError, match="hold no '/'"):
        Camera("left/wrist", 48, 64)
    episode = EpisodeBuffer(FEATURES, "wave")
    with pytest.raises(DatasetError, match="observation.state has 6 entries; the dataset "
                                           "declares 7"):
        episode.add(np.zeros(6), np.zeros(7), {"top": _frame(0, 0)})
    with pytest.raises(DatasetError, match=r"uint8 \(48, 64, 3\)"):
        episode.add(np.zeros(7), np.zeros(7), {"top": np.zeros((64, 48, 3), np.uint8)})
    with pytest.raises(DatasetError, match="non-finite"):
        episode.add(np.full(7, np.nan), np.zeros(7), {"top": _frame(0, 0)})
    (tmp_path / "taken").mkdir()
    (tmp_path / "taken" / "x").write_text("")
    with pytest.raises(DatasetError, match="already exists"):
        DatasetWriter(tmp_path / "taken", FEATURES, FPS)
    with DatasetWriter(tmp_path / "new", FEATURES, FPS) as writer, \
            pytest.raises(DatasetError, match="no frames"):
        writer.save(episode)
