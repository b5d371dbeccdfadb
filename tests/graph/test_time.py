import threading
import time

import pytest

from ar4sim.graph import (
    Clock,
    ClockType,
    Context,
    Duration,
    GraphError,
    Node,
    Parameter,
    SingleThreadedExecutor,
    Time,
)


def clock_msg(ctx: Context, ns: int):
    return ctx.store.new("rosgraph_msgs/msg/Clock", clock=Time(ns, ClockType.ROS_TIME).to_msg())


def test_time_and_duration_arithmetic_and_messages() -> None:
    t = Time(1_500_000_000, ClockType.ROS_TIME)
    assert t.seconds_nanoseconds() == (1, 500_000_000)
    msg = t.to_msg()
    assert (msg.sec, msg.nanosec) == (1, 500_000_000)
    assert Time.from_msg(msg) == t
    assert (t + Duration.from_seconds(0.5)).nanoseconds == 2_000_000_000
    assert t - Time(500_000_000, ClockType.ROS_TIME) == Duration(1_000_000_000)
    assert Duration.from_msg(Duration(2_000_000_001).to_msg()).nanoseconds == 2_000_000_001
    with pytest.raises(GraphError, match="clock types ROS_TIME and SYSTEM_TIME"):
        _ = t < Time(0, ClockType.SYSTEM_TIME)


def test_wall_timer_fires_once_per_period(ctx: Context) -> None:
    node = Node(ctx, "ticker")
    ticks: list[float] = []
    timer = node.create_timer(0.02, lambda: ticks.append(time.monotonic()))
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    end = time.monotonic() + 0.25
    while time.monotonic() < end:
        executor.spin_once(0.05)
    assert 3 <= len(ticks) <= 13  # missed periods are skipped, never made up in a burst
    timer.cancel()
    count = len(ticks)
    executor.spin_once(0.06)
    assert len(ticks) == count and timer.is_canceled()


def test_use_sim_time_follows_clock_and_timers_fire_in_sim_time(ctx: Context) -> None:
    node = Node(ctx, "sim_node", cli_args=["--ros-args", "-p", "use_sim_time:=true"])
    assert node.get_parameter("use_sim_time").value is True
    assert node.get_clock().now().nanoseconds == 0  # no /clock yet
    sim_ticks: list[int] = []
    node.create_timer(0.1, lambda: sim_ticks.append(node.get_clock().now().nanoseconds))
    clock_pub = Node(ctx, "world").create_publisher("rosgraph_msgs/msg/Clock", "/clock", 10)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    executor.spin_once(0.15)  # wall time passes, sim time does not: no tick
    assert sim_ticks == []
    # One simulated second in 20 steps of 50 ms, published as fast as possible.
    for step in range(1, 21):
        clock_pub.publish(clock_msg(ctx, step * 50_000_000))
        executor.spin_once(0.0)
        executor.spin_once(0.0)
    assert node.get_clock().now().nanoseconds == 1_000_000_000
    assert len(sim_ticks) == 10
    assert sim_ticks == [100_000_000 * (i + 1) for i in range(10)]


def test_use_sim_time_can_be_switched_at_run_time(ctx: Context) -> None:
    node = Node(ctx, "switcher")
    clock_pub = node.create_publisher("rosgraph_msgs/msg/Clock", "/clock", 10)
    assert node.get_clock().now().nanoseconds > 1_600_000_000 * 10**9  # host time
    node.set_parameters([Parameter("use_sim_time", True)])
    clock_pub.publish(clock_msg(ctx, 42))
    assert node.get_clock().now().nanoseconds == 42
    node.set_parameters([Parameter("use_sim_time", False)])
    assert node.get_clock().now().nanoseconds > 1_600_000_000 * 10**9


def test_rate_sleeps_in_sim_time() -> None:
    clock = Clock(ClockType.ROS_TIME)
    clock.enable_ros_time_override(0)
    from ar4sim.graph import Rate

    rate = Rate(10.0, clock)
    woke = threading.Event()

    def sleeper() -> None:
        rate.sleep()
        woke.set()

    thread = threading.Thread(target=sleeper)
    thread.start()
    time.sleep(0.05)
    clock.set_ros_time_override(50_000_000)
    assert not woke.wait(0.1)
    clock.set_ros_time_override(100_000_000)
    assert woke.wait(1.0)
    thread.join()


def test_sim_time_nodes_share_one_way_in_and_keep_their_graph_subscriptions(ctx: Context) -> None:
    # Each sim-time node is a /clock subscriber in the graph, as in ROS 2; the ticks reach
    # the process once and set every clock.
    nodes = [Node(ctx, f"sim_{i}", parameter_overrides={"use_sim_time": True}) for i in range(5)]
    wall_node = Node(ctx, "on_wall_time")
    clock_pub = wall_node.create_publisher("rosgraph_msgs/msg/Clock", "/clock", 10)
    assert wall_node.count_subscribers("/clock") == 5
    assert sorted(e.node for e in ctx.graph.subscriptions("/clock")) == [
        f"/sim_{i}" for i in range(5)
    ]
    assert len(ctx._bus.topic("/clock").subscriptions) == 1
    assert all(len([s for s in n.subscriptions if s.topic_name == "/clock"]) == 1 for n in nodes)
    clock_pub.publish(clock_msg(ctx, 7_000_000))
    assert [n.get_clock().now().nanoseconds for n in nodes] == [7_000_000] * 5
    assert wall_node.get_clock().now().nanoseconds > 1_600_000_000 * 10**9

    for node in nodes[:4]:
        node.destroy_node()
    assert ctx.graph.wait_for(lambda g: len(g.subscriptions("/clock")) == 1, 5.0)
    clock_pub.publish(clock_msg(ctx, 9_000_000))
    assert nodes[4].get_clock().now().nanoseconds == 9_000_000
    # The last sim-time node leaves sim time: the process has no /clock subscriber left.
    nodes[4].set_parameters([Parameter("use_sim_time", False)])
    assert ctx.graph.wait_for(lambda g: not g.subscriptions("/clock"), 5.0)
    assert ctx._bus.topic("/clock").subscriptions == ()
    assert not clock_pub.has_subscribers


def test_ticks_from_another_process_reach_every_sim_time_node(ctx: Context) -> None:
    # A second Context has a session of its own: to Zenoh it is another process.
    other = Context()
    try:
        nodes = [Node(ctx, f"sim_{i}", parameter_overrides={"use_sim_time": True})
                 for i in range(3)]
        publisher = Node(other, "world").create_publisher("rosgraph_msgs/msg/Clock", "/clock", 10)
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            publisher.publish(clock_msg(other, 123_000_000))
            if all(n.get_clock().now().nanoseconds == 123_000_000 for n in nodes):
                break
            time.sleep(0.05)
        assert [n.get_clock().now().nanoseconds for n in nodes] == [123_000_000] * 3
        # A sample that is not a Clock is dropped and counted, the clocks keep their time.
        feed = ctx._sim_time.feed
        assert feed is not None
        bad = Node(other, "bad").create_publisher("std_msgs/msg/String", "/clock", 10)
        deadline = time.monotonic() + 10.0
        while feed.subscription.dropped_type_mismatch == 0 and time.monotonic() < deadline:
            bad.publish(other.store.new("std_msgs/msg/String", data="not a clock"))
            time.sleep(0.05)
        assert feed.subscription.dropped_type_mismatch >= 1
        assert [n.get_clock().now().nanoseconds for n in nodes] == [123_000_000] * 3
    finally:
        other.close()
