"""Spawners of one process load in the order they took their turns, whatever their threads do."""

from __future__ import annotations

import threading
import time

from ar4sim.nodes.controller_manager.load_turns import LoadTurns, turns_for


def test_loads_follow_ticket_order_even_when_threads_arrive_in_reverse() -> None:
    turns = LoadTurns()
    tickets = [turns.take_ticket() for _ in range(4)]
    order: list[int] = []
    stop = threading.Event()

    def spawner(ticket: int) -> None:
        assert turns.wait_turn(ticket, stop)
        order.append(ticket)
        turns.release(ticket)

    threads = []
    for ticket in reversed(tickets):  # the last one to ask is the first to run
        thread = threading.Thread(target=spawner, args=(ticket,))
        thread.start()
        threads.append(thread)
        time.sleep(0.02)
    for thread in threads:
        thread.join(5)
    assert order == tickets


def test_a_released_ticket_lets_the_next_go_and_stop_ends_a_wait() -> None:
    turns = LoadTurns()
    first, second = turns.take_ticket(), turns.take_ticket()
    stop = threading.Event()
    result: list[bool] = []
    waiter = threading.Thread(target=lambda: result.append(turns.wait_turn(second, stop)))
    waiter.start()
    time.sleep(0.2)
    assert result == []  # still behind the first
    stop.set()
    waiter.join(2)
    assert result == [False]
    turns.release(first)
    turns.release(first)  # twice is harmless
    assert turns.wait_turn(second, threading.Event())


def test_turns_are_per_context_and_per_manager() -> None:
    class FakeContext:
        pass

    a, b = FakeContext(), FakeContext()
    assert turns_for(a, "/left/controller_manager") is turns_for(a, "/left/controller_manager")
    assert turns_for(a, "/left/controller_manager") is not turns_for(a, "/right/controller_manager")
    assert turns_for(a, "/left/controller_manager") is not turns_for(b, "/left/controller_manager")
