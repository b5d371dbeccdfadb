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
