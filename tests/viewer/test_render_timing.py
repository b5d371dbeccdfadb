"""Which drawn state fills each frame of a video: frame k is the latest at or before t0 + k/fps."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from ar4sim.sim.render import RenderError
from ar4sim.sim.render_timing import frame_time_ns, frames_at_rate

MS = 1_000_000


def _states(times_ms: list[float]) -> list[tuple[int, str]]:
    return [(round(t * MS), f"@{t:g}") for t in times_ms]


def _shown(times_ms: list[float], fps: float, count: int) -> list[str]:
    return [state for _, state in frames_at_rate(_states(times_ms), fps, count)]


def test_drawing_slower_than_the_frame_rate_repeats_states() -> None:
    # Drawn every 100 ms of world time from t = 1000 ms, written at 25 fps (a frame each 40 ms).
    times = [1000 + 100 * i for i in range(12)]
    shown = _shown(times, 25, 25)
    assert len(shown) == 25
    # Frame k shows world time 1000 + 40 k ms: the latest drawing at or before it.
    assert shown[:6] == ["@1000", "@1000", "@1000", "@1100", "@1100", "@1200"]
    assert shown[-1] == "@1900"  # frame 24 is at 1960 ms
    for index, state in enumerate(shown):
        drawn = float(state[1:])
        assert drawn <= 1000 + 40 * index < drawn + 100


def test_drawing_faster_than_the_frame_rate_skips_states() -> None:
    # Drawn every 10 ms of world time, written at 25 fps: every fourth drawing is kept.
    shown = _shown([10 * i for i in range(101)], 25, 25)
    assert shown == [f"@{40 * k}" for k in range(25)]


def test_uneven_drawing_keeps_world_time_and_reads_no_further_than_needed() -> None:
    read: list[int] = []

    def drawn() -> Iterator[tuple[int, str]]:
        for t in [0, 5, 70, 71, 72, 180, 400, 401, 500, 900]:
            read.append(t)
            yield t * MS, f"@{t}"

    frames = list(frames_at_rate(drawn(), 10, 5))
    assert [state for _, state in frames] == ["@0", "@72", "@180", "@180", "@400"]
    assert [t // MS for t, _ in frames] == [0, 72, 180, 180, 400]
    # Frame 4 (400 ms) is settled by the drawing at 401 ms; nothing later is read.
    assert read[-1] == 401


def test_a_drawing_at_a_frames_very_time_fills_it() -> None:
    # At 30 fps frame 3 is at exactly 100 ms: the drawing stamped then is the one it shows.
    assert frame_time_ns(0, 3, 30) == 100 * MS
    assert _shown([0, 100, 101], 30, 4) == ["@0", "@0", "@0", "@100"]


def test_states_ending_early_leave_the_last_one_on_screen() -> None:
    assert _shown([0, 50], 10, 4) == ["@0", "@50", "@50", "@50"]
    assert _shown([], 10, 4) == []


def test_going_back_in_time_or_a_bad_rate_is_refused() -> None:
    with pytest.raises(RenderError, match="back in time"):
        _shown([0, 200, 100], 10, 5)
    with pytest.raises(RenderError, match="must be > 0"):
        _shown([0], 0, 5)
