"""Graph waits at scale: lookups by name, conditions run outside the lock, targeted wake-ups."""

from __future__ import annotations

import threading
import time

from ar4sim.graph import Context, Node
from ar4sim.graph.liveliness import EntityKind

ADD = "example_interfaces/srv/AddTwoInts"
TRIGGER = "std_srvs/srv/Trigger"


def _noop(request, response):
    return response


def test_lookup_by_name_follows_entries_that_come_and_go(ctx: Context) -> None:
    node = Node(ctx, "indexed")
    services = [node.create_service(ADD, f"/many/s{i}", _noop) for i in range(40)]
    node.create_service(TRIGGER, "/many/s7", _noop)
    graph = ctx.graph
    assert graph.wait_for_service("/many/s39", 2.0)
    # Tokens arrive in any order: the TRIGGER server, declared last, may come after s39.
    deadline = time.monotonic() + 2.0
    while len(graph.service_servers("/many/s7")) < 2 and time.monotonic() < deadline:
        time.sleep(0.01)
    assert [e.node for e in graph.service_servers("/many/s3")] == ["/indexed"]
    assert len(graph.service_servers("/many/s7")) == 2
    assert [e.type_name for e in graph.service_servers("/many/s7", TRIGGER)] == [TRIGGER]
    assert graph.service_servers("/many/s3", TRIGGER) == []
    assert graph.service_servers("/many/nothing") == []
    assert graph.service_clients("/many/s3") == []

    node.destroy_service(services[3])
    deadline = time.monotonic() + 2.0
    while graph.service_servers("/many/s3") and time.monotonic() < deadline:
        time.sleep(0.01)
    assert graph.service_servers("/many/s3") == []
    assert len(graph.service_servers("/many/s4")) == 1
    assert "/many/s3" not in graph.services()
    assert graph.node_present("/indexed")
    assert graph.node_zids("/indexed") == [ctx.zid]
    assert graph.node_zids("/nobody") == []


def test_a_waiter_is_not_woken_by_entries_it_does_not_watch(ctx: Context) -> None:
    graph = ctx.graph
    checks: list[float] = []
    result: list[bool] = []

    def condition(g) -> bool:
        checks.append(time.monotonic())
        return bool(g.service_servers("/watched"))

    waiter = threading.Thread(
        target=lambda: result.append(
            graph.wait_for(condition, 10.0, watch=[(EntityKind.SERVICE, "/watched")])
        )
    )
    waiter.start()
    node = Node(ctx, "busy")
    for i in range(60):
        node.create_service(ADD, f"/unwatched/s{i}", _noop)
    assert graph.wait_for_service("/unwatched/s59", 2.0)
    # Sixty new services (and their node): the waiter re-checked at most on its safety-net
    # period, never once per entry.
    assert len(checks) <= 4, f"condition ran {len(checks)} times for entries it does not watch"
    started = time.monotonic()
    node.create_service(ADD, "/watched", _noop)
    waiter.join(5.0)
    assert result == [True]
    assert checks[-1] - started < 0.3, "the watched entry did not wake the waiter at once"


def test_a_slow_condition_does_not_hold_up_discovery(ctx: Context) -> None:
    graph = ctx.graph
    inside = threading.Event()
    release = threading.Event()

    def slow(g) -> bool:
        inside.set()
        release.wait(10.0)
        return True

    waiter = threading.Thread(target=lambda: graph.wait_for(slow, 10.0))
    waiter.start()
    try:
        assert inside.wait(2.0)
        # While the condition runs, new entries still arrive and other queries still answer.
        started = time.monotonic()
        node = Node(ctx, "meanwhile")
        node.create_service(ADD, "/meanwhile/add", _noop)
        assert graph.wait_for_service("/meanwhile/add", 2.0)
        assert graph.wait_for_node("/meanwhile", 2.0)
        assert [e.node for e in graph.service_servers("/meanwhile/add")] == ["/meanwhile"]
        assert time.monotonic() - started < 2.0, "discovery waited for the slow condition"
        assert not release.is_set()
    finally:
        release.set()
        waiter.join(5.0)
    assert not waiter.is_alive()


def test_many_waiters_all_return_when_their_services_appear(ctx: Context) -> None:
    graph = ctx.graph
    names = [f"/crowd/s{i}" for i in range(40)]
    results: dict[str, bool] = {}

    def wait(name: str) -> None:
        results[name] = graph.wait_for_service(name, 10.0, ADD)

    threads = [threading.Thread(target=wait, args=(name,)) for name in names]
    for thread in threads:
        thread.start()
    node = Node(ctx, "crowd")
    started = time.monotonic()
    for name in reversed(names):
        node.create_service(ADD, name, _noop)
    for thread in threads:
        thread.join(10.0)
    assert results == dict.fromkeys(names, True)
    assert time.monotonic() - started < 3.0
    # A wrong type never satisfies the wait; it times out and says so.
    assert not graph.wait_for_service("/crowd/s0", 0.2, TRIGGER)
