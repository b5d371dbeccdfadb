"""The store cache: read while current, rebuilt when an input changes or the file is damaged."""

from __future__ import annotations

import dataclasses
import pickle
from pathlib import Path

import pytest

from ar4sim.msgs import TypeStore
from ar4sim.msgs.cache import CACHE_DIR_ENV, STATS, StoreCache, cache_folder
from ar4sim.msgs.definitions import INTERFACES_DIR

STRING_HASH = "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"


@pytest.fixture
def cache_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv(CACHE_DIR_ENV, str(folder))
    return folder


@pytest.fixture
def user_interfaces(tmp_path: Path) -> Path:
    folder = tmp_path / "interfaces"
    (folder / "my_msgs" / "msg").mkdir(parents=True)
    (folder / "my_msgs" / "msg" / "Reading.msg").write_text("float64 value\n")
    return folder


def _counts() -> tuple[int, int, int]:
    return STATS.hits, STATS.misses, STATS.writes


def _since(before: tuple[int, int, int]) -> tuple[int, int, int]:
    """Return (hits, misses, writes) since `before`."""
    hits, misses, writes = _counts()
    return hits - before[0], misses - before[1], writes - before[2]


def _cache_file(folder: Path) -> Path:
    (path,) = folder.glob("store-*.pickle")
    return path


def test_a_second_build_reads_what_the_first_wrote(cache_dir: Path) -> None:
    before = _counts()
    first = TypeStore()
    assert _since(before) == (0, 1, 1)
    path = _cache_file(cache_dir)
    written = path.stat().st_mtime_ns

    before = _counts()
    second = TypeStore()
    assert _since(before) == (1, 0, 0)
    assert path.stat().st_mtime_ns == written
    assert second.type_hash("std_msgs/msg/String") == first.type_hash("std_msgs/msg/String")
    assert second.type_hash("std_msgs/msg/String") == STRING_HASH
    assert not list(cache_dir.glob(".store-*")), "no temporary file is left behind"


def test_a_changed_interface_file_is_parsed_again(cache_dir: Path, user_interfaces: Path) -> None:
    reading = user_interfaces / "my_msgs" / "msg" / "Reading.msg"
    first = TypeStore([user_interfaces])
    assert [name for name, _ in first.fields("my_msgs/msg/Reading")] == ["value"]

    # Same length as before: only the content tells the two apart.
    reading.write_text("float32 value\n")
    before = _counts()
    second = TypeStore([user_interfaces])
    assert _since(before) == (0, 1, 1)
    assert second.fields("my_msgs/msg/Reading")[0][1][1][0] == "float32"
    assert second.type_hash("my_msgs/msg/Reading") != first.type_hash("my_msgs/msg/Reading")

    (user_interfaces / "my_msgs" / "srv").mkdir()
    (user_interfaces / "my_msgs" / "srv" / "Calibrate.srv").write_text("float64 offset\n---\n")
    third = TypeStore([user_interfaces])
    assert "my_msgs/srv/Calibrate" in third
    assert "my_msgs/srv/Calibrate" not in second

    before = _counts()
    fourth = TypeStore([user_interfaces])
    assert _since(before) == (1, 0, 0)
    assert fourth.type_hash("my_msgs/srv/Calibrate") == third.type_hash("my_msgs/srv/Calibrate")
    assert fourth.service("my_msgs/srv/Calibrate") == third.service("my_msgs/srv/Calibrate")


def test_each_set_of_folders_has_a_file_of_its_own(cache_dir: Path, user_interfaces: Path) -> None:
    bundled = StoreCache([INTERFACES_DIR]).path
    with_user = StoreCache([INTERFACES_DIR, user_interfaces]).path
    assert bundled is not None and with_user is not None
    assert bundled != with_user and bundled.parent == with_user.parent == cache_dir


def test_a_damaged_file_is_ignored_and_written_anew(cache_dir: Path) -> None:
    TypeStore()
    path = _cache_file(cache_dir)
    good = path.read_bytes()
    damaged = {
        "garbage": b"\x00not a pickle at all",
        "truncated": good[: len(good) // 2],
        "empty": b"",
        "another shape": pickle.dumps(("a", "tuple")),
        "a stale fingerprint": pickle.dumps((1, "0" * 64, None)),
    }
    for what, content in damaged.items():
        path.write_bytes(content)
        before = _counts()
        store = TypeStore()
        assert _since(before) == (0, 1, 1), what
        assert store.type_hash("std_msgs/msg/String") == STRING_HASH, what
        assert len(path.read_bytes()) == len(good), what


def test_a_cache_folder_that_cannot_be_written_is_no_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("a file where the folder would go")
    monkeypatch.setenv(CACHE_DIR_ENV, str(blocker / "cache"))
    before = _counts()
    store = TypeStore()
    assert _since(before) == (0, 1, 0)
    assert store.type_hash("std_msgs/msg/String") == STRING_HASH


def test_off_turns_the_cache_off(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(CACHE_DIR_ENV, "off")
    assert cache_folder() is None
    assert StoreCache([INTERFACES_DIR]).path is None


def test_the_folder_follows_xdg_and_the_home() -> None:
    assert cache_folder({"XDG_CACHE_HOME": "/x/cache"}) == Path("/x/cache/ar4sim")
    assert cache_folder({"XDG_CACHE_HOME": "relative"}) == Path.home() / ".cache" / "ar4sim"
    assert cache_folder({}) == Path.home() / ".cache" / "ar4sim"
    assert cache_folder({CACHE_DIR_ENV: "/y", "XDG_CACHE_HOME": "/x"}) == Path("/y")


def test_a_missing_folder_fails_as_without_a_cache(cache_dir: Path, tmp_path: Path) -> None:
    from ar4sim.msgs import DefinitionError

    with pytest.raises(DefinitionError, match="does not exist"):
        TypeStore([tmp_path / "nowhere"])


def test_a_cached_store_is_the_store_the_files_make(
    cache_dir: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    TypeStore()
    before = _counts()
    cached = TypeStore()
    assert _since(before) == (1, 0, 0)
    monkeypatch.setenv(CACHE_DIR_ENV, "off")
    fresh = TypeStore()

    assert cached.names(derived=True) == fresh.names(derived=True)
    assert cached.names() == fresh.names()
    for name in fresh.names(derived=True):
        assert cached.kind(name) == fresh.kind(name), name
        assert cached.type_hash(name) == fresh.type_hash(name), name
        kind = fresh.kind(name)
        if kind == "msg":
            assert cached.fields(name) == fresh.fields(name), name
            assert cached.constants(name) == fresh.constants(name), name
            assert cached.definition(name) == fresh.definition(name), name
            assert cached.schema_text(name) == fresh.schema_text(name), name
            assert _shape(cached.message(name)) == _shape(fresh.message(name)), name
        elif kind == "srv":
            assert cached.service(name) == fresh.service(name), name
        else:
            assert cached.action(name) == fresh.action(name), name
    for name in ("control_msgs/action/FollowJointTrajectory", "geometry_msgs/msg/Quaternion"):
        assert cached.type_description(name) == fresh.type_description(name)
        assert cached.type_sources(name) == fresh.type_sources(name)


def _shape(cls: type) -> list[tuple[str, object, object]]:
    return [(f.name, f.type, f.default) for f in dataclasses.fields(cls)]  # type: ignore[arg-type]
