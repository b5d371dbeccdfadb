"""Recordings of the graph, and the root error every recording part shares.

`ar4sim.recording.bag` writes, reads, repairs, records and plays rosbag2 directories that
`ros2 bag`, Foxglove and the `mcap` tools accept; `ar4sim.recording.dataset` holds the datasets.
"""

from __future__ import annotations


class RecordingError(Exception):
    """Root of every error the recording layer raises; the message says what to do about it."""


__all__ = ["RecordingError"]
