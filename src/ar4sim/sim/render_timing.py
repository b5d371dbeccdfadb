"""A video's frames at the world's time: which drawn state fills each frame of a file.

States are drawn when the drawing can (slower or faster than the file's frame rate); the file
plays at a fixed rate. Frame k of the file shows the latest state drawn at or before world time
t0 + k/fps, so a state is repeated where drawing was slow and skipped where it was fast, and the
file plays as fast as the world ran.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import TypeVar

from ar4sim.sim.render import RenderError
from ar4sim.sim.world import NS_PER_S

T = TypeVar("T")


def frame_time_ns(start_ns: int, index: int, fps: float) -> int:
    """Return the world time (ns) that frame `index` of a file at `fps` shows, from `start_ns`."""
    return start_ns + round(index * NS_PER_S / fps)


def frames_at_rate(states: Iterable[tuple[int, T]], fps: float,
                   count: int) -> Iterator[tuple[int, T]]:
    """Yield a file's `count` frames at `fps`, each as the (world time ns, state) it shows.

    `states` are (world time ns, state) pairs in time order; the first one's time is the
    file's start. Frame k is the latest state at or before the start + k/fps: it is yielded as
    soon as a later state shows that none will come, and `states` is read no further than the
    state after the last frame's time. Where `states` end early, the last one fills the rest.
    """
    if fps <= 0:
        raise RenderError(f"frames per second must be > 0, got {fps}")
    it = iter(states)
    first = next(it, None)
    if first is None or count <= 0:
        return
    start_ns = first[0]
    latest = first
    index = 0
    for state in it:
        if state[0] < latest[0]:
            raise RenderError(f"states go back in time: {state[0]} ns after {latest[0]} ns")
        while index < count and state[0] > frame_time_ns(start_ns, index, fps):
            yield latest
            index += 1
        if index == count:
            return
        latest = state
    for _ in range(index, count):
        yield latest
