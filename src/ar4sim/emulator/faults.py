"""The faults an emulated serial line can suffer, named as the CLI and `Emulator.inject` take them.

A fault is `[DEVICE:]KIND[:VALUE]`, DEVICE `teensy` (default) or `nano`:

- `drop`: hang the line up for good, as an unplugged cable does: the device's reads fail.
- `garble[:N]`: the next N replies (default 1) arrive as noise of the same length, line end kept.
- `stall`: the line goes quiet: nothing sent reaches the firmware and nothing comes back, while
  the motors keep running the last MV/MT (the firmware has no watchdog).
- `latency:MS`: every reply leaves MS milliseconds late.
- `version:V`: the firmware answers the next ST with version V (a mismatch on a live link).
- `resume`: end stall, latency and pending garbling.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

DEVICES: tuple[str, ...] = ("teensy", "nano")
KINDS: tuple[str, ...] = ("drop", "garble", "stall", "latency", "version", "resume")

_NOISE = "!#$%&*+?@^~|<>"
"""Noise bytes: none is a protocol letter, digit or separator, so nothing in it parses."""


class FaultError(ValueError):
    """A fault description that names no known device or kind, or has a bad value."""


@dataclass(frozen=True)
class Fault:
    """One fault: which device, which kind, and its value (count, milliseconds or version)."""

    device: str
    kind: str
    value: str = ""


def parse_fault(text: str) -> Fault:
    """Return the fault `text` describes; fail saying what is valid."""
    parts = text.strip().split(":")
    device = "teensy"
    if parts and parts[0] in DEVICES:
        device = parts.pop(0)
    if not parts or parts[0] not in KINDS:
        raise FaultError(
            f"unknown fault {text!r}: give [DEVICE:]KIND[:VALUE] with DEVICE one of "
            f"{', '.join(DEVICES)} and KIND one of {', '.join(KINDS)} (e.g. 'garble', "
            "'nano:stall', 'latency:50', 'version:2.0.0')"
        )
    kind, value = parts[0], ":".join(parts[1:])
    if kind == "garble" and value:
        if not value.isdigit() or int(value) < 1:
            raise FaultError(f"garble takes a count of replies >= 1, not {value!r}")
    elif kind == "latency":
        try:
            ms = float(value)
        except ValueError:
            ms = math.nan
        if not (math.isfinite(ms) and ms >= 0):
            raise FaultError(f"latency takes milliseconds >= 0 (e.g. 'latency:50'), not {value!r}")
    elif kind == "version":
        if not value or not value.isprintable():
            raise FaultError("version takes the version to report, e.g. 'version:2.0.0'")
    elif value:
        raise FaultError(f"fault {kind!r} takes no value, but {value!r} was given")
    return Fault(device, kind, value)


def garble(reply: str, rng: random.Random) -> str:
    """Return `reply` with every byte of each line, line ends aside, replaced by noise."""
    out = []
    for line in reply.splitlines(keepends=True):
        body = line.rstrip("\r\n")
        out.append("".join(rng.choice(_NOISE) for _ in body) + line[len(body) :])
    return "".join(out)
