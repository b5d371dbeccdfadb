"""Hostile CDR inputs: valid samples of a type and the ways a network can spoil them.

A valid sample has two items in every unbounded sequence and strings of a few characters, so
that its encoding holds length prefixes worth corrupting. The spoilers are deterministic (every
truncation length class, every 4-byte slot overwritten with a huge length, the header's byte
order swapped, trailing garbage); the hypothesis tests add random bytes and bit flips on top.
"""

from __future__ import annotations

import itertools
import struct
from collections.abc import Iterator
from typing import Any

import numpy as np
from rosbags.interfaces import Nodetype
from rosbags.typesys.base import normalize_fieldname

from ar4sim.msgs import TypeStore
from ar4sim.msgs.store import NUMPY_DTYPES
from ar4sim.msgs.values import INT_RANGES

HEADER = 4
# Length prefixes that would ask for gigabytes (or wrap a signed reader) if trusted.
HUGE_LENGTHS = (0xFFFFFFFF, 0x7FFFFFFF, 0x10000000)


def message_types(store: TypeStore) -> list[str]:
    """Return every message type of the store, the parts of services and actions included.

    A node can only subscribe to, publish, serve or call a type the store holds (Subscription
    and Service look their types up there), so fuzzing all of these covers every shipped node.
    """
    return sorted(store.field_definitions())


def sample(store: TypeStore, name: str) -> Any:
    """Return a message of `name` with every field set.

    Sequences of the message itself hold two items (so that a length prefix is more than a
    flag); nested ones hold one, which keeps the big MoveIt types to a few kilobytes.
    """
    counter = itertools.count(1)

    def value(desc: Any, depth: int) -> Any:
        node = desc[0]
        if node == Nodetype.BASE:
            base, bound = desc[1]
            n = next(counter)
            if base in ("string", "wstring"):
                text = f"s{n}" * (1 + n % 3)
                return text[:bound] if bound else text
            if base == "bool":
                return n % 2 == 1
            if base.startswith("float"):
                return n + 0.25
            return n % (INT_RANGES[base][1] + 1)
        if node == Nodetype.NAME:
            return build(desc[1], depth + 1)
        (inner_node, inner), size = desc[1]
        wanted = 2 if depth == 0 else 1
        count = size if node == Nodetype.ARRAY else min(size or wanted, wanted)
        items = [value((inner_node, inner), depth) for _ in range(count)]
        if inner_node == Nodetype.BASE and inner[0] in NUMPY_DTYPES:
            return np.array(items, dtype=NUMPY_DTYPES[inner[0]])
        return items

    def build(type_name: str, depth: int) -> Any:
        fields = store.fields(type_name)
        return store.new(
            type_name, **{normalize_fieldname(f): value(d, depth) for f, d in fields}
        )

    return build(name, 0)


def spread(values: list[int], limit: int) -> list[int]:
    """Return at most `limit` of `values`, evenly spaced, the first and the last included."""
    if len(values) <= limit:
        return values
    step = (len(values) - 1) / (limit - 1)
    return sorted({values[round(i * step)] for i in range(limit)})


def truncation_lengths(size: int, limit: int = 24) -> list[int]:
    """Return the cut points of a payload of `size` bytes, each length class once.

    Every length up to 12 (no header, half a header, the first fields), every length within 8
    of the end (the last field and its padding) and an even spread between, which falls in
    every alignment class (cut mod 4) of a long payload.
    """
    head = list(range(min(size, 12)))
    tail = list(range(max(12, size - 8), size))
    middle = spread(list(range(12, max(12, size - 8))), max(limit - len(head) - len(tail), 2))
    return sorted({*head, *middle, *tail})


def huge_prefixes(data: bytes, limit: int = 24) -> Iterator[bytes]:
    """Yield `data` with 4-aligned body slots overwritten by a huge length prefix.

    CDR aligns every sequence and string length to 4 bytes, so a slot is where a prefix may
    be; the first slots are all taken (most types start with a header's string or a sequence),
    then an even spread of the rest, each with each of HUGE_LENGTHS in turn.
    """
    slots = list(range(HEADER, len(data) - 3, 4))
    chosen = slots[:8] + spread(slots[8:], max(limit - 8, 2))
    for i, offset in enumerate(chosen):
        huge = HUGE_LENGTHS[i % len(HUGE_LENGTHS)]
        yield data[:offset] + struct.pack("<I", huge) + data[offset + 4 :]


def swapped_header(data: bytes) -> bytes:
    """Return `data` claiming big endian: every length prefix is read byte-swapped (huge)."""
    return b"\x00\x00" + data[2:] if data[1:2] == b"\x01" else b"\x00\x01" + data[2:]


def oversized(data: bytes) -> list[bytes]:
    """Return `data` with trailing garbage: a little, a lot, and a second copy of itself."""
    return [data + b"\xff" * 4, data + b"\xa5" * 4096, data + data[HEADER:]]


def spoiled(data: bytes) -> Iterator[tuple[str, bytes]]:
    """Yield (how, payload) for every deterministic spoiling of a valid encoding `data`."""
    for cut in truncation_lengths(len(data)):
        yield f"truncated to {cut} bytes", data[:cut]
    for i, payload in enumerate(huge_prefixes(data)):
        yield f"huge length prefix #{i}", payload
    yield "big-endian header", swapped_header(data)
    for i, payload in enumerate(oversized(data)):
        yield f"oversized #{i}", payload
