import logging
import threading
import time

import pytest

from ar4sim.graph import (
    Context,
    Future,
    MultiThreadedExecutor,
    MutuallyExclusiveCallbackGroup,
    Node,
    ReentrantCallbackGroup,
    SingleThreadedExecutor,
)


def test_raising_callback_is_logged_counted_and_isolated(
    ctx: Context, caplog: pytest.LogCaptureFixture
) -> None:
    node = Node(ctx, "fragile")
    good: list[str] = []

    def bad(msg) -> None:
        raise RuntimeError(f"cannot handle {msg.data}")

    node.create_subscription("std_msgs/msg/String", "t", bad, 10)
    node.create_subscription("std_msgs/msg/String", "t", lambda m: good.append(m.data), 10)
    pub = node.create_publisher("std_msgs/msg/String", "t", 10)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    with caplog.at_level(logging.ERROR):
        for text in ("a", "b"):
            pub.publish(ctx.store.new("std_msgs/msg/String", data=text))
        deadline = time.monotonic() + 2
        while len(good) < 2 and time.monotonic() < deadline:
            executor.spin_once(0.05)
        executor.spin_once(0.05)
    assert good == ["a", "b"]
    assert executor.error_count == 2
    failures = [r for r in caplog.records if "raised" in r.getMessage()]
    assert failures and failures[0].exc_info is not None
    assert "cannot handle a" in caplog.text


def _overlap(ctx: Context, group_factory, name: str) -> int:
    node = Node(ctx, name)
    group = group_factory()
    running = 0
    peak = 0
    lock = threading.Lock()
    done = Future()
    calls = 0

    def work() -> None:
        nonlocal running, peak, calls
        with lock:
            running += 1
            peak = max(peak, running)
        time.sleep(0.03)
        with lock:
            running -= 1
            calls += 1
            if calls >= 6:
                done.set_result(True)

    for _ in range(3):
        node.create_timer(0.01, work, callback_group=group)
    executor = MultiThreadedExecutor(num_threads=3)
    executor.add_node(node)
    assert executor.spin_until_future_complete(done, timeout_s=5.0)
    executor.shutdown()
    node.destroy_node()
    return peak


def test_multithreaded_executor_honours_callback_groups(ctx: Context) -> None:
    assert _overlap(ctx, MutuallyExclusiveCallbackGroup, "exclusive") == 1
    assert _overlap(ctx, ReentrantCallbackGroup, "reentrant") >= 2


def test_spin_until_future_complete_times_out_and_completes(ctx: Context) -> None:
    executor = SingleThreadedExecutor()
    node = Node(ctx, "futures")
    executor.add_node(node)
    pending: Future[int] = Future()
    started = time.monotonic()
    assert executor.spin_until_future_complete(pending, timeout_s=0.2) is False
    assert 0.15 < time.monotonic() - started < 1.0
    soon: Future[int] = Future()
    node.create_timer(0.05, lambda: soon.set_result(5))
    assert executor.spin_until_future_complete(soon, timeout_s=2.0)
    assert soon.result() == 5
    executor.shutdown()
    assert executor.is_shutdown and executor.get_nodes() == []


def test_overrunning_timer_in_exclusive_group_does_not_pile_up(ctx: Context) -> None:
    node = Node(ctx, "overrun")
    calls = 0
    done: Future[bool] = Future()

    def slow() -> None:
        nonlocal calls
        calls += 1
        time.sleep(0.05)  # five periods
        if calls == 3:
            done.set_result(True)

    node.create_timer(0.01, slow)
    executor = MultiThreadedExecutor(num_threads=3)
    executor.add_node(node)
    started = time.process_time()
    assert executor.spin_until_future_complete(done, timeout_s=5.0)
    cpu_s = time.process_time() - started
    executor.shutdown()
    assert calls >= 3
    assert cpu_s < 0.1, f"waiting threads spun: {cpu_s:.2f} s of CPU for 0.15 s of callbacks"


def test_spin_until_future_complete_returns_soon_after_a_response(ctx: Context) -> None:
    server = Node(ctx, "prompt_server")
    server.create_service(
        "std_srvs/srv/Trigger", "prompt", lambda req, res: (setattr(res, "success", True), res)[1]
    )
    serving = SingleThreadedExecutor()
    serving.add_node(server)
    thread = threading.Thread(target=serving.spin, daemon=True)
    thread.start()
    try:
        caller = Node(ctx, "prompt_caller")
        client = caller.create_client("std_srvs/srv/Trigger", "/prompt")
        assert client.wait_for_service(2.0)
        executor = SingleThreadedExecutor()
        executor.add_node(caller)
        future = client.call_async(client.new_request())
        assert executor.spin_until_future_complete(future, timeout_s=5.0)
        assert future.result().success
        # A wake-up (what a completed future sends) ends a long spin_once at once.
        threading.Timer(0.05, executor.wake).start()
        started = time.monotonic()
        executor.spin_once(5.0)
        assert time.monotonic() - started < 2.5
    finally:
        serving.shutdown()
        thread.join(2.0)
