"""rosbag2 bags in Jazzy's MCAP profile: write, read, reindex, record from and play onto the graph.

`BagWriter` and `BagReader` need no graph; `Recorder` and `Player` connect them to a Context;
`reindex` repairs what a killed recorder left. `ar4sim bag` is their command line.
"""

from __future__ import annotations

from ar4sim.recording.bag.errors import BagError, BagExistsError, BagFormatError, NeedsReindexError
from ar4sim.recording.bag.metadata import BagMetadata, FileInfo, TopicInfo
from ar4sim.recording.bag.reader import BagMessage, BagReader
from ar4sim.recording.bag.reindex import reindex
from ar4sim.recording.bag.writer import BagWriter, StorageOptions

__all__ = [
    "BagError",
    "BagExistsError",
    "BagFormatError",
    "BagMessage",
    "BagMetadata",
    "BagReader",
    "BagWriter",
    "FileInfo",
    "NeedsReindexError",
    "StorageOptions",
    "TopicInfo",
    "reindex",
]
