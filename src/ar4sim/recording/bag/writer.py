"""Writes rosbag2 directories in Jazzy's MCAP profile with the plain `mcap` Writer.

What reaches the disk survives a SIGKILL: chunks are small and closed at least every
`flush_period_s` (message indexes stay, unlike an unchunked file), and every close is followed by
a flush to the operating system. `metadata.yaml` appears only when the bag is closed; a bag
without it is repaired by `reindex`. Not thread-safe: one thread writes (the recorder's).
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from ar4sim.recording.bag.errors import BagExistsError, BagFormatError
from ar4sim.recording.bag.metadata import BagMetadata, FileInfo, TopicInfo
from ar4sim.recording.bag.qos_yaml import dump_profiles

PROFILE = "ros2"
SCHEMA_ENCODING = "ros2msg"
MESSAGE_ENCODING = "cdr"
METADATA_RECORD = "rosbag2"
COMPRESSIONS = ("none", "lz4", "zstd")
_MESSAGE_OVERHEAD = 31 + 16
"""Bytes a message costs beside its data: the record's fields and its message-index entry."""
DEFAULT_CHUNK_SIZE = 768 * 1024
"""mcap-cpp 1.3.0's chunk size, which Jazzy's plugin keeps."""


def file_name(directory: Path, index: int) -> str:
    """Return the name of split `index` of the bag in `directory`: `<dirname>_<index>.mcap`."""
    return f"{Path(directory).name}_{index}.mcap"


@dataclass(frozen=True)
class StorageOptions:
    """How files are cut and written: split limits (0: none), chunking, compression, flushing."""

    max_bag_size: int = 0
    """Bytes after which a new file starts."""
    max_bag_duration_ns: int = 0
    """Log-time span after which a new file starts."""
    chunk_size: int = DEFAULT_CHUNK_SIZE
    compression: str = "none"
    """Chunk compression: none (Jazzy's default), lz4 or zstd."""
    chunked: bool = True
    """False writes records straight to the file (fastwrite): no message indexes."""
    flush_period_s: float = 0.5
    """Longest time a written message stays in memory only."""

    def __post_init__(self) -> None:
        if self.compression not in COMPRESSIONS:
            raise BagFormatError(
                f"chunk compression {self.compression!r} is not one of: {', '.join(COMPRESSIONS)}"
            )
        for name in ("max_bag_size", "max_bag_duration_ns", "chunk_size"):
            if getattr(self, name) < 0:
                raise BagFormatError(f"{name} must be >= 0, got {getattr(self, name)}")
        if not self.flush_period_s > 0:
            raise BagFormatError(f"flush_period_s must be > 0, got {self.flush_period_s}")


class McapFile:
    """One rosbag2 MCAP file being written: schemas once per type, a channel per topic."""

    def __init__(self, path: Path, options: StorageOptions) -> None:
        from mcap.writer import LIBRARY_IDENTIFIER, CompressionType, Writer

        self.path = path
        self.info = FileInfo(path.name)
        self._stream: IO[bytes] = open(path, "xb")  # noqa: SIM115 - closed in finish()
        self._writer = Writer(
            self._stream,
            chunk_size=options.chunk_size,
            compression=CompressionType[options.compression.upper()],
            enable_crcs=False,  # Jazzy's plugin: noChunkCRC
            use_chunking=options.chunked,
        )
        self._writer.start(PROFILE, f"ar4sim; {LIBRARY_IDENTIFIER}")
        self._schemas: dict[str, int] = {}
        self.channels: dict[str, int] = {}
        self._pending = 0
        self._pending_since = 0
        self.closed = False

    def add_channel(self, topic: TopicInfo, schema_text: str, schema_encoding: str) -> int:
        """Register `topic` (and its type's schema, once); return its channel id."""
        schema_id = self._schemas.get(topic.type)
        if schema_id is None:
            schema_id = self._writer.register_schema(
                topic.type, schema_encoding, schema_text.encode()
            )
            self._schemas[topic.type] = schema_id
        channel_id = self._writer.register_channel(
            topic.name,
            MESSAGE_ENCODING,
            schema_id,
            {
                "offered_qos_profiles": dump_profiles(topic.offered_qos_profiles),
                "topic_type_hash": topic.type_description_hash,
            },
        )
        self.channels[topic.name] = channel_id
        return channel_id

    def add_message(self, channel_id: int, data: bytes, log_time_ns: int,
                    publish_time_ns: int) -> None:
        """Append one message; log times must not decrease (readers rely on it)."""
        self._writer.add_message(channel_id, log_time_ns, data, publish_time_ns)
        self._pending += len(data) + _MESSAGE_OVERHEAD
        info = self.info
        if info.message_count == 0:
            info.starting_time_ns = log_time_ns
        info.message_count += 1
        info.duration_ns = max(info.duration_ns, log_time_ns - info.starting_time_ns)

    def add_metadata_record(self, metadata: BagMetadata) -> None:
        """Write the `rosbag2` metadata record (the bag's metadata without its top-level key)."""
        self._writer.add_metadata(METADATA_RECORD, {"serialized_metadata": metadata.serialized()})

    def flush(self) -> None:
        """Close the open chunk and hand everything to the operating system."""
        self._writer.flush()

    def size(self) -> int:
        """Return the bytes of the file, counting the messages of the open chunk."""
        written = self._stream.tell()
        if written != self._pending_since:
            # A chunk was closed: what was pending is in the file now.
            self._pending, self._pending_since = 0, written
        return written + self._pending

    def finish(self, metadata: BagMetadata) -> None:
        """Write the last metadata record, the summary and the footer; close the file."""
        if self.closed:
            return
        self.add_metadata_record(metadata)
        self._writer.finish()
        self._stream.flush()
        os.fsync(self._stream.fileno())
        self._stream.close()
        self.closed = True


class BagWriter:
    """A new rosbag2 directory: topics, messages, splits, and `metadata.yaml` at close."""

    def __init__(self, directory: Path, options: StorageOptions | None = None, *,
                 store: Any = None, custom_data: Mapping[str, str] | None = None,
                 ros_distro: str = "jazzy", compression_note: str = "") -> None:
        self.directory = Path(directory)
        if self.directory.exists():
            raise BagExistsError(f"Output folder '{self.directory}' already exists.")
        self.options = options or StorageOptions()
        self._store = store
        self.metadata = BagMetadata(custom_data=dict(custom_data or {}), ros_distro=ros_distro)
        self._schemas: dict[str, tuple[str, str]] = {}
        self._topics: dict[str, TopicInfo] = {}
        self.directory.mkdir(parents=True)
        self._file = self._open_file()
        self._last_flush = time.monotonic()
        self.bytes_written = 0
        self.closed = False

    def _open_file(self) -> McapFile:
        index = len(self.metadata.files)
        file = McapFile(self.directory / file_name(self.directory, index), self.options)
        self.metadata.files.append(file.info)
        # Jazzy writes the record at open too: a reader of an unfinished file learns the bag.
        file.add_metadata_record(self.metadata)
        for topic in self.metadata.topics:
            text, encoding = self._schemas[topic.type]
            file.add_channel(topic, text, encoding)
        return file

    @property
    def current_file(self) -> Path:
        """Return the path of the file being written."""
        return self._file.path

    def add_topic(self, name: str, msg_type: str, offered_qos_profiles: Sequence[Mapping[str, Any]],
                  *, schema_text: str | None = None, schema_encoding: str = SCHEMA_ENCODING,
                  type_hash: str | None = None) -> TopicInfo:
        """Add a topic; its schema and hash come from the store unless given. Returns it."""
        existing = self._topics.get(name)
        if existing is not None:
            if existing.type != msg_type:
                raise BagFormatError(
                    f"topic {name} is already in the bag as {existing.type}, not {msg_type}"
                )
            return existing
        if msg_type not in self._schemas:
            if schema_text is None:
                if self._store is None:
                    raise BagFormatError(f"no schema text for {msg_type} and no type store")
                schema_text = self._store.schema_text(msg_type)
            self._schemas[msg_type] = (schema_text, schema_encoding)
        if type_hash is None:
            type_hash = self._store.type_hash(msg_type) if self._store is not None else ""
        topic = TopicInfo(name, msg_type, [dict(p) for p in offered_qos_profiles], type_hash)
        self.metadata.topics.append(topic)
        self._topics[name] = topic
        text, encoding = self._schemas[msg_type]
        self._file.add_channel(topic, text, encoding)
        return topic

    def write(self, topic: str, data: bytes, log_time_ns: int,
              publish_time_ns: int | None = None) -> None:
        """Write one CDR message of an added topic, received at `log_time_ns`."""
        info = self._topics.get(topic)
        if info is None:
            raise BagFormatError(f"topic {topic} was not added to the bag; add_topic first")
        self._maybe_split(log_time_ns)
        channel = self._file.channels[topic]
        self._file.add_message(
            channel, data, log_time_ns, log_time_ns if publish_time_ns is None else publish_time_ns
        )
        info.message_count += 1
        self.bytes_written += len(data)
        self.flush_if_due()

    def _maybe_split(self, log_time_ns: int) -> None:
        options, info = self.options, self._file.info
        if not info.message_count:
            return
        too_long = (options.max_bag_duration_ns
                    and log_time_ns - info.starting_time_ns >= options.max_bag_duration_ns)
        too_big = options.max_bag_size and self._file.size() >= options.max_bag_size
        if too_long or too_big:
            self._file.finish(self.metadata)
            self._file = self._open_file()

    def flush_if_due(self, now: float | None = None) -> None:
        """Flush when the last flush is `flush_period_s` old (the recorder calls it when idle)."""
        now = time.monotonic() if now is None else now
        if now - self._last_flush >= self.options.flush_period_s:
            self.flush()

    def flush(self) -> None:
        """Put every message written so far on disk (as far as a killed process is concerned)."""
        self._file.flush()
        self._last_flush = time.monotonic()

    def close(self) -> BagMetadata:
        """Finish the open file and write `metadata.yaml`; return the bag's metadata."""
        if not self.closed:
            self.closed = True
            self._file.finish(self.metadata)
            self.metadata.write(self.directory)
        return self.metadata

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
