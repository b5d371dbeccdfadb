"""The 33-byte rmw_zenoh attachment: sequence number, source timestamp, source GID."""

from __future__ import annotations

import hashlib
import struct
import time
from dataclasses import dataclass

_LAYOUT = struct.Struct("<qqB")
GID_SIZE = 16
ATTACHMENT_SIZE = _LAYOUT.size + GID_SIZE


@dataclass(frozen=True)
class Attachment:
    """What rmw_zenoh sends beside every put, query and reply."""

    sequence_number: int
    source_timestamp_ns: int
    source_gid: bytes

    def encode(self) -> bytes:
        """Return the wire bytes: int64 seq, int64 ns, LEB128(16), 16 GID bytes."""
        return _LAYOUT.pack(self.sequence_number, self.source_timestamp_ns, GID_SIZE) + bytes(
            self.source_gid
        )

    @classmethod
    def decode(cls, data: bytes) -> Attachment | None:
        """Return the attachment in `data`, or None when it is not the 33-byte layout."""
        if len(data) != ATTACHMENT_SIZE or data[16] != GID_SIZE:
            return None
        seq, ts, _ = _LAYOUT.unpack_from(data)
        return cls(seq, ts, bytes(data[17:]))


def encode(sequence_number: int, gid: bytes) -> bytes:
    """Return a fresh attachment for the `sequence_number`-th message of entity `gid`, now."""
    return _LAYOUT.pack(sequence_number, time.time_ns(), GID_SIZE) + gid


def gid_for(token_key: str) -> bytes:
    """Return a 16-byte GID derived from an entity's liveliness key (unique per entity)."""
    return hashlib.sha256(token_key.encode()).digest()[:GID_SIZE]
