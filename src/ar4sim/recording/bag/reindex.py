"""`ros2 bag reindex`: rebuild `metadata.yaml` of a bag, repairing files a killed recorder left.

A complete file keeps its bytes and is only read. An unfinished one (no summary, no footer, maybe
cut inside a record) is streamed with the non-seeking reader, which yields every whole message
before the cut, into a fresh complete file that then takes its place.
"""

from __future__ import annotations

import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ar4sim.recording.bag.errors import BagError, BagFormatError
from ar4sim.recording.bag.metadata import BagMetadata, FileInfo, TopicInfo
from ar4sim.recording.bag.qos_yaml import parse_profiles
from ar4sim.recording.bag.reader import mcap_metadata, storage_files
from ar4sim.recording.bag.writer import METADATA_RECORD, McapFile, StorageOptions


@dataclass(frozen=True)
class FileReport:
    """What reindex did with one storage file."""

    path: Path
    message_count: int
    repaired: bool
    """True when the file was unfinished and was rewritten."""


def reindex(directory: Path, options: StorageOptions | None = None) -> list[FileReport]:
    """Rebuild `directory`'s `metadata.yaml` from its `<name>_<N>.mcap` files; report each."""
    directory = Path(directory)
    if not directory.is_dir():
        raise BagError(f"no bag directory at {directory}")
    files = storage_files(directory)
    if not files:
        others = ", ".join(sorted(p.name for p in directory.iterdir())) or "nothing"
        raise BagFormatError(
            f"{directory} holds no storage files named <name>_<N>.mcap (it holds: {others})"
        )
    merged = BagMetadata()
    reports = []
    for path in files:
        try:
            found = mcap_metadata(path)
            repaired = False
        except BagFormatError:
            found = _repair(path, options or StorageOptions())
            repaired = True
        _merge(merged, found)
        reports.append(FileReport(path, found.message_count, repaired))
    merged.write(directory)
    return reports


def _merge(into: BagMetadata, found: BagMetadata) -> None:
    """Add one file's topics and counts to the bag's metadata (topics in first-seen order)."""
    into.files.extend(found.files)
    for topic in found.topics:
        known = into.topic(topic.name)
        if known is None:
            into.topics.append(topic)
        else:
            known.message_count += topic.message_count
    if found.ros_distro:
        into.ros_distro = found.ros_distro
    into.custom_data.update(found.custom_data)


def _repair(path: Path, options: StorageOptions) -> BagMetadata:
    """Stream the whole messages of an unfinished MCAP file into a complete one; return it."""
    from mcap.exceptions import McapError
    from mcap.reader import NonSeekingReader

    recorded = _recorded_metadata(path)
    temporary = path.with_name(f".{path.name}.reindex.tmp")
    if temporary.exists():
        temporary.unlink()
    out = McapFile(temporary, options)
    topics: dict[int, TopicInfo] = {}
    metadata = BagMetadata(ros_distro=recorded.ros_distro, custom_data=recorded.custom_data)
    try:
        with open(path, "rb") as stream:
            reader = NonSeekingReader(stream)
            try:
                for schema, channel, message in reader.iter_messages(log_time_order=False):
                    topic = topics.get(channel.id)
                    if topic is None:
                        topic = TopicInfo(
                            channel.topic,
                            schema.name if schema is not None else "",
                            parse_profiles(channel.metadata.get("offered_qos_profiles"),
                                           f"{path}: {channel.topic}"),
                            channel.metadata.get("topic_type_hash", ""),
                        )
                        topics[channel.id] = topic
                        metadata.topics.append(topic)
                        out.add_channel(
                            topic,
                            schema.data.decode() if schema is not None else "",
                            schema.encoding if schema is not None else "",
                        )
                    out.add_message(out.channels[topic.name], message.data, message.log_time,
                                    message.publish_time)
                    topic.message_count += 1
            except (McapError, EOFError, ValueError, struct.error):
                pass  # the cut: everything before it is in
    except BaseException:
        out.finish(metadata)
        temporary.unlink(missing_ok=True)
        raise
    metadata.files = [FileInfo(path.name, out.info.starting_time_ns, out.info.duration_ns,
                               out.info.message_count)]
    out.finish(metadata)
    os.replace(temporary, path)
    return metadata


def _recorded_metadata(path: Path) -> BagMetadata:
    """Return what the file's last readable `rosbag2` record says (distro, custom data)."""
    from mcap.exceptions import McapError
    from mcap.records import Metadata
    from mcap.stream_reader import StreamReader

    found: Any = None
    try:
        with open(path, "rb") as stream:
            for record in StreamReader(stream, skip_magic=False).records:
                if isinstance(record, Metadata) and record.name == METADATA_RECORD:
                    found = record.metadata.get("serialized_metadata")
    except (McapError, EOFError, ValueError, struct.error):
        pass
    if found:
        try:
            return BagMetadata.from_body(yaml.safe_load(found), f"{path}: rosbag2 record")
        except (yaml.YAMLError, BagFormatError, AttributeError):
            pass
    return BagMetadata()
