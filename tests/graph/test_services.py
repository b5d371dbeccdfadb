import threading
import time

import pytest

from ar4sim.graph import (
    Context,
    GraphError,
    Node,
    ServiceCallError,
    ServiceTimeoutError,
    ServiceUnavailableError,
    SingleThreadedExecutor,
)

ADD = "example_interfaces/srv/AddTwoInts"


def spin_in_thread(executor: SingleThreadedExecutor) -> threading.Thread:
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    return thread


def test_call_and_call_async_in_one_process(ctx: Context) -> None:
    server = Node(ctx, "adder")
    seen: list[tuple[int, int]] = []

    def add(request, response):
        seen.append((request.a, request.b))
        response.sum = request.a + request.b
        return response

    server.create_service(ADD, "add_two_ints", add)
    executor = SingleThreadedExecutor()
    executor.add_node(server)
    thread = spin_in_thread(executor)
    try:
        caller = Node(ctx, "caller")
        client = caller.create_client(ADD, "/add_two_ints")
        assert client.wait_for_service(2.0)
        assert client.call(client.new_request(a=2, b=40), timeout_s=5.0).sum == 42
        futures = [client.call_async(client.new_request(a=i, b=i)) for i in range(3)]
        assert [f.wait(5.0) and f.result().sum for f in futures] == [0, 2, 4]
        assert seen == [(2, 40), (0, 0), (1, 1), (2, 2)]
    finally:
        executor.shutdown()
        thread.join(2.0)


def test_service_that_never_answers_gives_a_clear_timeout(ctx: Context) -> None:
    server = Node(ctx, "silent")
    server.create_service(ADD, "silent_add", lambda req, res: res)  # never spun: never answers
    client = Node(ctx, "impatient").create_client(ADD, "/silent_add")
    assert client.wait_for_service(2.0)
    started = time.monotonic()
    with pytest.raises(ServiceTimeoutError, match="/silent_add .*no response within 0.3 s"):
        client.call(client.new_request(a=1, b=2), timeout_s=0.3)
    assert time.monotonic() - started < 2.0


def test_call_nobody_serves_ends_at_once_saying_so(ctx: Context) -> None:
    client = Node(ctx, "early").create_client(ADD, "/nobody_serves_this")
    started = time.monotonic()
    with pytest.raises(ServiceUnavailableError, match="no server of service /nobody_serves_this"):
        client.call(client.new_request(a=1, b=2), timeout_s=5.0)
    assert time.monotonic() - started < 2.0  # not the 5 s timeout


def test_wait_for_missing_service_returns_false(ctx: Context) -> None:
    client = Node(ctx, "lonely").create_client(ADD, "/nobody_serves_this")
    assert client.wait_for_service(0.2) is False
    assert not client.service_is_ready()


def test_failing_callback_answers_an_error_and_executor_goes_on(ctx: Context) -> None:
    server = Node(ctx, "flaky")
    calls = []

    def flaky(request, response):
        calls.append(request.a)
        if request.a < 0:
            raise ValueError("negative")
        response.sum = request.a
        return response

    server.create_service(ADD, "flaky", flaky)
    executor = SingleThreadedExecutor()
    executor.add_node(server)
    thread = spin_in_thread(executor)
    try:
        client = Node(ctx, "flaky_client").create_client(ADD, "/flaky")
        with pytest.raises(ServiceCallError, match="negative"):
            client.call(client.new_request(a=-1), timeout_s=5.0)
        assert client.call(client.new_request(a=7), timeout_s=5.0).sum == 7
        assert executor.error_count == 1
    finally:
        executor.shutdown()
        thread.join(2.0)


def test_request_of_wrong_type_is_refused(ctx: Context) -> None:
    client = Node(ctx, "wrong").create_client(ADD, "/add")
    with pytest.raises(GraphError, match="sends example_interfaces/srv/AddTwoInts_Request"):
        client.call_async(ctx.store.new("std_msgs/msg/String"))


def test_malformed_request_bytes_get_an_error_reply(ctx: Context) -> None:
    import zenoh

    server = Node(ctx, "strict")
    service = server.create_service(ADD, "strict", lambda req, res: res)
    replies = list(
        ctx.session.get(
            service.key,
            target=zenoh.QueryTarget.ALL_COMPLETE,
            payload=b"\x00\x01\x00\x00\x01",  # too short for two int64
            timeout=2.0,
        )
    )
    assert len(replies) == 1 and replies[0].err is not None
    assert "unreadable" in replies[0].err.payload.to_string()
    assert service.malformed_requests == 1


CHILD_SERVER = """
    from ar4sim.graph import Context, Node, SingleThreadedExecutor
    with Context() as ctx:
        node = Node(ctx, "remote_adder", namespace="/far")
        served = []
        def add(request, response):
            served.append(1)
            response.sum = request.a + request.b
            return response
        node.create_service("example_interfaces/srv/AddTwoInts", "add", add)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        print("ready", flush=True)
        while len(served) < 2:
            executor.spin_once(0.1)
        executor.spin_once(0.2)
        print("served", len(served), flush=True)
"""


def test_service_across_processes(ctx: Context, peer) -> None:
    child = peer(CHILD_SERVER)
    child.wait_line("ready")
    client = Node(ctx, "near").create_client(ADD, "/far/add")
    assert client.wait_for_service(5.0)
    assert ctx.graph.service_servers("/far/add")[0].node == "/far/remote_adder"
    assert client.call(client.new_request(a=20, b=22), timeout_s=5.0).sum == 42
    future = client.call_async(client.new_request(a=1, b=1))
    assert future.wait(5.0) and future.result().sum == 2
    assert "served 2" in child.finish()


def test_blocking_call_inside_a_callback_gets_its_answer(ctx: Context) -> None:
    server = Node(ctx, "doubler")

    def double(request, response):
        response.sum = 2 * request.a
        return response

    server.create_service(ADD, "double", double)
    serving = SingleThreadedExecutor()
    serving.add_node(server)
    thread = spin_in_thread(serving)
    try:
        node = Node(ctx, "asker")
        client = node.create_client(ADD, "/double")
        assert client.wait_for_service(2.0)
        answers: list[int] = []
        node.create_timer(0.01, lambda: answers.append(client.call(client.new_request(a=21)).sum))
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        deadline = time.monotonic() + 5
        while not answers and time.monotonic() < deadline:
            executor.spin_once(0.1)
        assert answers[:1] == [42]
    finally:
        serving.shutdown()
        thread.join(2.0)


def test_done_callback_that_calls_again_does_not_block_the_transport(ctx: Context) -> None:
    other = Context(router_endpoint=ctx.settings.router_endpoint)  # replies come over a link
    server = Node(other, "echoer")
    server.create_service(ADD, "echo", lambda req, res: (setattr(res, "sum", req.a), res)[1])
    serving = SingleThreadedExecutor()
    serving.add_node(server)
    thread = spin_in_thread(serving)
    try:
        client = Node(ctx, "chainer").create_client(ADD, "/echo")
        assert client.wait_for_service(2.0)
        second: list[int] = []
        first = client.call_async(client.new_request(a=1))
        first.add_done_callback(
            lambda f: second.append(client.call(client.new_request(a=2), timeout_s=3.0).sum)
        )
        deadline = time.monotonic() + 5
        while not second and time.monotonic() < deadline:
            time.sleep(0.01)
        assert first.result().sum == 1 and second == [2]
    finally:
        serving.shutdown()
        thread.join(2.0)
        other.close()
