"""WallTicks: a process's periodic work on one thread, callbacks of one period on one grid."""

from __future__ import annotations

import threading
import time

import pytest

from ar4sim.graph import Context
from ar4sim.graph.errors import GraphError
from ar4sim.graph.wall_ticks import WallTicks


@pytest.fixture()
def ticks():
    t = WallTicks()
    yield t
    t.close()


def test_callbacks_of_one_period_run_on_one_thread_at_the_same_multiples(ticks: WallTicks) -> None:
    seen: list[tuple[str, float, int]] = []
    lock = threading.Lock()

    def record(name: str) -> None:
        with lock:
            seen.append((name, time.monotonic(), threading.get_ident()))

    a = ticks.every(0.05, lambda: record("a"), "a")
    time.sleep(0.013)  # registered at another phase: still on the 50 ms multiples
    b = ticks.every(0.05, lambda: record("b"), "b")
    time.sleep(0.4)
    a.cancel()
    b.cancel()
    names = [n for n, _, _ in seen]
    assert names.count("a") >= 5 and names.count("b") >= 5
    assert len({ident for _, _, ident in seen}) == 1
    assert threading.get_ident() not in {ident for _, _, ident in seen}
    # Both are due at the same multiples, so they run together, one after the other: each call
    # of b has a call of a right beside it (a late wake-up under load moves both alike).
    a_times = [at for n, at, _ in seen if n == "a"]
    gaps = sorted(min(abs(at - other) for other in a_times) for n, at, _ in seen if n == "b")
    assert gaps[len(gaps) // 2] < 0.005, f"b's calls are not beside a's: {gaps}"


def test_cancel_waits_for_a_running_call_and_none_runs_after(ticks: WallTicks) -> None:
    started = threading.Event()
    calls: list[float] = []

    def slow() -> None:
        calls.append(time.monotonic())
        started.set()
        time.sleep(0.15)

    tick = ticks.every(0.02, slow, "slow")
    assert started.wait(2.0)
    t0 = time.monotonic()
    tick.cancel()
    assert time.monotonic() - t0 > 0.05  # it waited for the call under way
    count = len(calls)
    time.sleep(0.1)
    assert len(calls) == count and tick.canceled and len(ticks) == 0


def test_a_raising_callback_keeps_its_place_and_the_others_run(ticks: WallTicks,
                                                              caplog: pytest.LogCaptureFixture
                                                              ) -> None:
    good = []

    def bad() -> None:
        raise ValueError("broken monitor")

    b = ticks.every(0.02, bad, "bad")
    g = ticks.every(0.02, lambda: good.append(1), "good")
    time.sleep(0.2)
    assert b.calls >= 3 and len(good) >= 3
    assert "wall tick 'bad' raised" in caplog.text and "broken monitor" in caplog.text
    b.cancel()
    g.cancel()


def test_a_period_that_is_not_positive_is_refused_with_its_name(ticks: WallTicks) -> None:
    with pytest.raises(GraphError, match=r"period must be > 0 s, got 0.*'feedback'"):
        ticks.every(0.0, lambda: None, "feedback")


def test_the_context_owns_one_and_stops_it_on_close() -> None:
    ctx = Context()
    calls = []
    ctx.wall_ticks.every(0.01, lambda: calls.append(1), "probe")
    time.sleep(0.1)
    ctx.close()
    count = len(calls)
    assert count >= 3
    time.sleep(0.05)
    assert len(calls) == count
    with pytest.raises(GraphError, match="context is closed"):
        ctx.wall_ticks.every(0.01, lambda: None, "late")
