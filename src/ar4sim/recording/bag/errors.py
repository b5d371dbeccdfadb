"""The errors of bag handling: one root under RecordingError, and the cases callers tell apart."""

from __future__ import annotations

from ar4sim.recording import RecordingError


class BagError(RecordingError):
    """A bag could not be written, read, repaired, recorded or played."""


class BagFormatError(BagError, ValueError):
    """A metadata file, QoS entry or storage file does not hold what rosbag2 would write."""


class BagExistsError(BagError, FileExistsError):
    """The output directory of a new bag is already there (ros2 refuses it too)."""


class NeedsReindexError(BagError):
    """A bag directory has storage files but no metadata.yaml: a recorder that was killed."""
