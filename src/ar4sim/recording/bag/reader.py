"""Reads rosbag2 bags: directories (MCAP or sqlite3 storage) or a single `.mcap` file.

A directory's file list, topics and QoS come from its `metadata.yaml`, as rosbag2 takes them; a
bare MCAP file's from its summary and `rosbag2` metadata record. Messages come in log-time order,
file after file. Bags of other writers (ros2 bag itself, rosbags) read the same way.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ar4sim.recording.bag.errors import BagError, BagFormatError, NeedsReindexError
from ar4sim.recording.bag.metadata import FILE_NAME, NO_START_NS, BagMetadata, FileInfo, TopicInfo
from ar4sim.recording.bag.qos_yaml import parse_profiles
from ar4sim.recording.bag.writer import METADATA_RECORD

STORAGE_FILE = re.compile(r".+_(\d+)\.([a-zA-Z0-9])+$")
"""The names rosbag2's reindex takes as storage files (`<name>_<N>.<ext>`)."""


@dataclass(frozen=True)
class BagMessage:
    """One recorded message: its topic, receive and send times, and CDR bytes."""

    topic: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes


def storage_files(directory: Path, suffix: str = ".mcap") -> list[Path]:
    """Return the storage files of a bag directory in split order (by the N of `_N.ext`)."""
    found = []
    for path in Path(directory).iterdir():
        match = STORAGE_FILE.match(path.name)
        if match and path.suffix == suffix and path.is_file():
            found.append((int(match.group(1)), path))
    return [path for _, path in sorted(found)]


def mcap_metadata(path: Path) -> BagMetadata:
    """Return the metadata of one complete MCAP file, from its summary and `rosbag2` record."""
    from mcap.reader import make_reader

    try:
        with open(path, "rb") as stream:
            reader = make_reader(stream)
            summary = reader.get_summary()
            recorded = {}
            for record in reader.iter_metadata():
                if record.name == METADATA_RECORD:
                    recorded = dict(record.metadata)
    except OSError as exc:
        raise BagError(f"cannot read {path}: {exc.strerror}") from exc
    except Exception as exc:  # the mcap library's errors have no common root
        raise BagFormatError(
            f"{path} is not a complete MCAP file ({type(exc).__name__}: {exc}); a recording "
            "that was killed can be repaired with `ar4sim bag reindex` on its directory"
        ) from exc
    if summary is None or summary.statistics is None:
        raise BagFormatError(f"{path} has no summary to read its messages' times and counts from")
    base = BagMetadata()
    if "serialized_metadata" in recorded:
        try:
            body = yaml.safe_load(recorded["serialized_metadata"])
            base = BagMetadata.from_body(body, f"{path}: rosbag2 record")
        except (yaml.YAMLError, BagFormatError, AttributeError):
            base = BagMetadata()  # an unreadable record: the summary is enough
    stats = summary.statistics
    topics = []
    for channel_id, channel in sorted(summary.channels.items()):
        schema = summary.schemas.get(channel.schema_id)
        topics.append(TopicInfo(
            name=channel.topic,
            type=schema.name if schema is not None else "",
            offered_qos_profiles=parse_profiles(
                channel.metadata.get("offered_qos_profiles"), f"{path}: {channel.topic}"
            ),
            type_description_hash=channel.metadata.get("topic_type_hash", ""),
            serialization_format=channel.message_encoding,
            message_count=stats.channel_message_counts.get(channel_id, 0),
        ))
    count = stats.message_count
    file = FileInfo(
        path.name,
        starting_time_ns=stats.message_start_time if count else NO_START_NS,
        duration_ns=stats.message_end_time - stats.message_start_time if count else 0,
        message_count=count,
    )
    return BagMetadata(
        storage_identifier="mcap", topics=topics, files=[file],
        compression_format=base.compression_format, compression_mode=base.compression_mode,
        custom_data=base.custom_data, ros_distro=base.ros_distro,
    )


class BagReader:
    """A bag opened for reading: `metadata`, `size_bytes`, and `messages()`."""

    def __init__(self, path: Path) -> None:
        path = Path(path)
        if path.is_file():
            if path.suffix != ".mcap":
                raise BagFormatError(
                    f"{path} is not a bag: give a bag directory or an .mcap file"
                )
            self.directory = path.parent
            self.files = [path]
            self.metadata = mcap_metadata(path)
        elif path.is_dir():
            self.directory = path
            if not (path / FILE_NAME).is_file():
                leftovers = storage_files(path) + storage_files(path, ".db3")
                if leftovers:
                    raise NeedsReindexError(
                        f"{path} has no {FILE_NAME} (was the recorder killed?); rebuild it with "
                        f"`ar4sim bag reindex {path}`"
                    )
                raise BagFormatError(f"{path} is not a bag: it holds no {FILE_NAME}")
            self.metadata = BagMetadata.read(path)
            self.files = [path / name for name in self.metadata.relative_file_paths]
            missing = [str(f) for f in self.files if not f.is_file()]
            if missing:
                raise BagFormatError(f"{path}: storage files missing: {', '.join(missing)}")
        else:
            raise BagError(f"no bag at {path}: no such file or directory")
        storage = self.metadata.storage_identifier
        if storage not in ("mcap", "sqlite3"):
            raise BagFormatError(
                f"{path}: storage '{storage}' cannot be read; valid: mcap, sqlite3"
            )
        if self.metadata.compression_mode:
            raise BagFormatError(
                f"{path}: file or message compression ({self.metadata.compression_format}, "
                f"{self.metadata.compression_mode}) is not read here; decompress the files "
                "first (zstd -d) or record with chunk compression"
            )

    @property
    def size_bytes(self) -> int:
        """Return the bytes of the storage files (what ros2 bag info calls the bag size)."""
        return sum(f.stat().st_size for f in self.files)

    def messages(self, topics: Iterable[str] | None = None,
                 start_ns: int | None = None) -> Iterator[BagMessage]:
        """Yield the messages of `topics` (all when None) at or after `start_ns`, in log time."""
        wanted = None if topics is None else set(topics)
        for path in self.files:
            if self.metadata.storage_identifier == "sqlite3":
                yield from _sqlite_messages(path, wanted, start_ns)
            else:
                yield from _mcap_messages(path, wanted, start_ns)


def _mcap_messages(path: Path, wanted: set[str] | None,
                   start_ns: int | None) -> Iterator[BagMessage]:
    from mcap.reader import make_reader

    with open(path, "rb") as stream:
        reader = make_reader(stream)
        try:
            for _schema, channel, message in reader.iter_messages(
                topics=None if wanted is None else sorted(wanted),
                start_time=start_ns,
                log_time_order=True,
            ):
                yield BagMessage(channel.topic, message.log_time, message.publish_time,
                                 message.data)
        except Exception as exc:  # the mcap library's errors have no common root
            raise BagFormatError(f"{path}: cannot read its messages ({exc})") from exc


def _sqlite_messages(path: Path, wanted: set[str] | None,
                     start_ns: int | None) -> Iterator[BagMessage]:
    import sqlite3

    query = ("SELECT topics.name, messages.timestamp, messages.data FROM messages "
             "JOIN topics ON messages.topic_id = topics.id")
    params: list[Any] = []
    if start_ns is not None:
        query += " WHERE messages.timestamp >= ?"
        params.append(start_ns)
    query += " ORDER BY messages.timestamp"
    connection = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        for name, stamp, data in connection.execute(query, params):
            if wanted is None or name in wanted:
                yield BagMessage(name, int(stamp), int(stamp), bytes(data))
    except sqlite3.Error as exc:
        raise BagFormatError(f"{path}: cannot read its messages ({exc})") from exc
    finally:
        connection.close()
