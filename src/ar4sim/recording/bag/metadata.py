"""`metadata.yaml` of a rosbag2 directory: version 9 (Jazzy) written, versions 1–9 read.

The same text, without its top-level key, is what the MCAP `rosbag2` metadata record holds.
Writing goes through a temporary file and a rename, so a reader never sees half a file.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ar4sim.recording.bag.errors import BagFormatError
from ar4sim.recording.bag.qos_yaml import parse_profiles

VERSION = 9
ROOT_KEY = "rosbag2_bagfile_information"
FILE_NAME = "metadata.yaml"
NO_START_NS = 2**63 - 1
"""rosbag2's start time of a bag without messages (time_point::max)."""


@dataclass
class TopicInfo:
    """One topic of a bag: name, type, QoS offers (v9 maps), type hash and message count."""

    name: str
    type: str
    offered_qos_profiles: list[dict[str, Any]] = field(default_factory=list)
    type_description_hash: str = ""
    serialization_format: str = "cdr"
    message_count: int = 0

    def to_yaml(self) -> dict[str, Any]:
        """Return the `topics_with_message_count` entry."""
        return {
            "topic_metadata": {
                "name": self.name,
                "type": self.type,
                "serialization_format": self.serialization_format,
                "offered_qos_profiles": [dict(p) for p in self.offered_qos_profiles],
                "type_description_hash": self.type_description_hash,
            },
            "message_count": self.message_count,
        }


@dataclass
class FileInfo:
    """One storage file: its path relative to the bag, first log time, duration, count."""

    path: str
    starting_time_ns: int = NO_START_NS
    duration_ns: int = 0
    message_count: int = 0

    def to_yaml(self) -> dict[str, Any]:
        """Return the `files` entry."""
        return {
            "path": self.path,
            "starting_time": {"nanoseconds_since_epoch": self.starting_time_ns},
            "duration": {"nanoseconds": self.duration_ns},
            "message_count": self.message_count,
        }


@dataclass
class BagMetadata:
    """Everything `metadata.yaml` says about a bag."""

    storage_identifier: str = "mcap"
    topics: list[TopicInfo] = field(default_factory=list)
    files: list[FileInfo] = field(default_factory=list)
    compression_format: str = ""
    compression_mode: str = ""
    custom_data: dict[str, str] = field(default_factory=dict)
    ros_distro: str = "jazzy"
    version: int = VERSION

    @property
    def message_count(self) -> int:
        """Return the number of messages of every file."""
        return sum(f.message_count for f in self.files)

    @property
    def starting_time_ns(self) -> int:
        """Return the earliest log time of the bag (NO_START_NS when it holds no message)."""
        starts = [f.starting_time_ns for f in self.files if f.message_count]
        return min(starts) if starts else NO_START_NS

    @property
    def duration_ns(self) -> int:
        """Return the time from the first message of the bag to its last."""
        spans = [(f.starting_time_ns, f.starting_time_ns + f.duration_ns)
                 for f in self.files if f.message_count]
        if not spans:
            return 0
        return max(end for _, end in spans) - min(start for start, _ in spans)

    @property
    def relative_file_paths(self) -> list[str]:
        """Return the storage files, in split order."""
        return [f.path for f in self.files]

    def topic(self, name: str) -> TopicInfo | None:
        """Return the topic called `name`, or None."""
        return next((t for t in self.topics if t.name == name), None)

    def body(self) -> dict[str, Any]:
        """Return the mapping under the top-level key, every v9 key present, in Jazzy's order."""
        return {
            "version": self.version,
            "storage_identifier": self.storage_identifier,
            "duration": {"nanoseconds": self.duration_ns},
            "starting_time": {"nanoseconds_since_epoch": self.starting_time_ns},
            "message_count": self.message_count,
            "topics_with_message_count": [t.to_yaml() for t in self.topics],
            "compression_format": self.compression_format,
            "compression_mode": self.compression_mode,
            "relative_file_paths": self.relative_file_paths,
            "files": [f.to_yaml() for f in self.files],
            "custom_data": dict(self.custom_data) or None,
            "ros_distro": self.ros_distro,
        }

    def serialized(self) -> str:
        """Return the YAML of `body()`: the `serialized_metadata` of an MCAP rosbag2 record."""
        return _dump(self.body())

    def to_yaml_text(self) -> str:
        """Return the text of `metadata.yaml`."""
        return _dump({ROOT_KEY: self.body()})

    def write(self, directory: Path) -> Path:
        """Write `metadata.yaml` into `directory` atomically; return its path."""
        path = Path(directory) / FILE_NAME
        temporary = path.with_name(f".{FILE_NAME}.{os.getpid()}.tmp")
        with open(temporary, "w", encoding="utf-8") as stream:
            stream.write(self.to_yaml_text())
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
        return path

    @classmethod
    def read(cls, directory: Path) -> BagMetadata:
        """Return the metadata of the bag in `directory`; raise BagFormatError if unreadable."""
        path = Path(directory) / FILE_NAME
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise BagFormatError(f"cannot read {path}: {exc.strerror}") from exc
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise BagFormatError(f"{path} is not YAML: {exc}") from exc
        if not isinstance(data, Mapping) or not isinstance(data.get(ROOT_KEY), Mapping):
            raise BagFormatError(f"{path} has no top-level key {ROOT_KEY!r}")
        return cls.from_body(data[ROOT_KEY], str(path))

    @classmethod
    def from_body(cls, body: Mapping[str, Any], where: str) -> BagMetadata:
        """Return the metadata a body mapping holds (any version from 1 to 9)."""
        try:
            version = int(body["version"])
            storage = str(body["storage_identifier"])
            topics = [
                TopicInfo(
                    name=str(entry["topic_metadata"]["name"]),
                    type=str(entry["topic_metadata"]["type"]),
                    offered_qos_profiles=parse_profiles(
                        entry["topic_metadata"].get("offered_qos_profiles"),
                        f"{where}: {entry['topic_metadata']['name']}",
                    ),
                    type_description_hash=str(
                        entry["topic_metadata"].get("type_description_hash") or ""
                    ),
                    serialization_format=str(
                        entry["topic_metadata"].get("serialization_format", "cdr")
                    ),
                    message_count=int(entry.get("message_count", 0)),
                )
                for entry in body.get("topics_with_message_count") or []
            ]
            paths = [str(p) for p in body.get("relative_file_paths") or []]
            files = [
                FileInfo(
                    path=str(entry["path"]),
                    starting_time_ns=int(entry["starting_time"]["nanoseconds_since_epoch"]),
                    duration_ns=int(entry["duration"]["nanoseconds"]),
                    message_count=int(entry["message_count"]),
                )
                for entry in body.get("files") or []
            ]
            if not files and paths:
                # Before version 5 only the bag's totals exist: they go to the first file.
                files = [FileInfo(p) for p in paths]
                files[0].starting_time_ns = int(
                    body["starting_time"]["nanoseconds_since_epoch"]
                )
                files[0].duration_ns = int(body["duration"]["nanoseconds"])
                files[0].message_count = int(body["message_count"])
        except (KeyError, TypeError, ValueError) as exc:
            raise BagFormatError(f"{where}: malformed rosbag2 metadata ({exc!r})") from exc
        custom = body.get("custom_data") or {}
        return cls(
            storage_identifier=storage,
            topics=topics,
            files=files,
            compression_format=str(body.get("compression_format") or ""),
            compression_mode=str(body.get("compression_mode") or ""),
            custom_data={str(k): str(v) for k, v in dict(custom).items()},
            ros_distro=str(body.get("ros_distro") or ""),
            version=version,
        )


def _dump(data: Mapping[str, Any]) -> str:
    return yaml.safe_dump(dict(data), sort_keys=False, default_flow_style=False)
