"""Managed nodes: the state machine, its services over the graph and its transition events."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from typing import Any

import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.graph.lifecycle import (
    ACTIVE,
    FINALIZED,
    INACTIVE,
    TRANSITIONS,
    UNCONFIGURED,
    CallbackReturn,
    LifecycleError,
    LifecycleNode,
    State,
    StateMachine,
)


class Camera(LifecycleNode):
    """Refuses its first configure, then records the hooks it ran."""

    def __init__(self, context: Context) -> None:
        super().__init__(context, "camera", namespace="/lab")
        self.calls: list[tuple[str, str]] = []
        self.refuse_next_configure = True

    def on_configure(self, previous: State) -> CallbackReturn:
        self.calls.append(("configure", previous.label))
        if self.refuse_next_configure:
            self.refuse_next_configure = False
            return CallbackReturn.FAILURE
        return CallbackReturn.SUCCESS

    def on_activate(self, previous: State) -> CallbackReturn:
        self.calls.append(("activate", previous.label))
        return CallbackReturn.SUCCESS


@pytest.fixture
def camera(ctx: Context) -> Iterator[Camera]:
    node = Camera(ctx)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    stop = threading.Event()

    def spin() -> None:
        while not stop.is_set():
            executor.spin_once(0.05)

    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    yield node
    stop.set()
    thread.join(5)
    executor.shutdown()
    node.destroy_node()


def _change(client: Any, *, transition_id: int = 0, label: str = "") -> bool:
    request = client.new_request()
    request.transition.id = transition_id
    request.transition.label = label
    return bool(client.call(request, timeout_s=5.0).success)


def test_services_drive_the_node_and_events_report_each_move(ctx: Context, camera: Camera) -> None:
    probe = Node(ctx, "probe")
    events: list[tuple[str, str, str]] = []
    probe.create_subscription(
        "lifecycle_msgs/msg/TransitionEvent",
        "/lab/camera/transition_event",
        lambda m: events.append((m.transition.label, m.start_state.label, m.goal_state.label)),
        10,
        direct=True,
    )
    change = probe.create_client("lifecycle_msgs/srv/ChangeState", "/lab/camera/change_state")
    get_state = probe.create_client("lifecycle_msgs/srv/GetState", "/lab/camera/get_state")
    available = probe.create_client(
        "lifecycle_msgs/srv/GetAvailableTransitions", "/lab/camera/get_available_transitions"
    )
    graph = probe.create_client(
        "lifecycle_msgs/srv/GetAvailableTransitions", "/lab/camera/get_transition_graph"
    )
    states = probe.create_client(
        "lifecycle_msgs/srv/GetAvailableStates", "/lab/camera/get_available_states"
    )
    assert change.wait_for_service(5.0)
    deadline = time.monotonic() + 5
    while probe.count_publishers("/lab/camera/transition_event") == 0:
        assert time.monotonic() < deadline
        time.sleep(0.02)

    assert get_state.call(get_state.new_request(), 5.0).current_state.label == "unconfigured"
    offered = available.call(available.new_request(), 5.0).available_transitions
    assert [(t.transition.id, t.transition.label) for t in offered] == [
        (1, "configure"),
        (5, "shutdown"),
    ]

    assert _change(change, transition_id=1) is False  # the hook refuses the first time
    assert camera.get_current_state() == UNCONFIGURED
    assert _change(change, label="configure") is True
    assert _change(change, transition_id=3) is True
    assert get_state.call(get_state.new_request(), 5.0).current_state.id == ACTIVE.id
    assert camera.calls == [
        ("configure", "unconfigured"),
        ("configure", "unconfigured"),
        ("activate", "inactive"),
    ]
    # Refused: 'cleanup' starts from inactive only; the node stays active.
    assert _change(change, label="cleanup") is False
    assert camera.get_current_state() == ACTIVE

    deadline = time.monotonic() + 5
    while len(events) < 6 and time.monotonic() < deadline:
        time.sleep(0.02)
    assert events == [
        ("configure", "unconfigured", "configuring"),
        ("transition_failure", "configuring", "unconfigured"),
        ("configure", "unconfigured", "configuring"),
        ("transition_success", "configuring", "inactive"),
        ("activate", "inactive", "activating"),
        ("transition_success", "activating", "active"),
    ]
    whole = graph.call(graph.new_request(), 5.0).available_transitions
    assert len(whole) == len(TRANSITIONS) == 25
    assert len(states.call(states.new_request(), 5.0).available_states) == 11


def test_refused_transition_names_the_state_and_what_it_offers(camera: Camera) -> None:
    with pytest.raises(LifecycleError) as caught:
        camera.trigger_activate()
    message = str(caught.value)
    assert "'activate' is not possible from state 'unconfigured'" in message
    assert "configure (1), shutdown (5)" in message and "/lab/camera" in message


def test_raising_callback_goes_through_error_processing() -> None:
    seen: list[str] = []

    def callback(state: State, previous: State) -> CallbackReturn:
        seen.append(state.label)
        if state.label == "activating":
            raise RuntimeError("camera unplugged")
        if state.label == "errorprocessing":
            return CallbackReturn.FAILURE  # cannot recover: finalized
        return CallbackReturn.SUCCESS

    moves: list[str] = []
    machine = StateMachine(callback, lambda t: moves.append(f"{t.start.label}>{t.goal.label}"))
    assert machine.trigger(label="configure") is CallbackReturn.SUCCESS
    assert machine.current_state == INACTIVE
    assert machine.trigger(3) is CallbackReturn.ERROR
    assert machine.current_state == FINALIZED
    assert seen == ["configuring", "activating", "errorprocessing"]
    assert moves[-3:] == [
        "inactive>activating",
        "activating>errorprocessing",
        "errorprocessing>finalized",
    ]
    with pytest.raises(LifecycleError, match="possible: none"):
        machine.trigger(label="shutdown")


def test_rclpy_lifecycle_node_publishes_only_while_active() -> None:
    """rclpy.lifecycle over the same machine: hooks get LifecycleState, the publisher obeys."""
    from ar4sim.rclpy.context import Context as RclpyContext
    from ar4sim.rclpy.executors import SingleThreadedExecutor as RclpyExecutor
    from ar4sim.rclpy.impl.rcl_error import RCLError
    from ar4sim.rclpy.lifecycle import LifecycleState, TransitionCallbackReturn
    from ar4sim.rclpy.lifecycle import Node as RclpyLifecycleNode
    from ar4sim.rclpy.node import Node as RclpyNode
    from ar4sim.rclpy.rosidl import interface_class

    string = interface_class("std_msgs/msg/String")
    context = RclpyContext()
    context.init([])
    heard: list[str] = []
    hooks: list[LifecycleState] = []

    class Talker(RclpyLifecycleNode):
        def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
            hooks.append(state)
            self.pub = self.create_lifecycle_publisher(string, "lc_chatter", 10)
            return super().on_configure(state)

    talker = Talker("lc_py", context=context)
    listener = RclpyNode("lc_py_listener", context=context)
    listener.create_subscription(string, "lc_chatter", lambda m: heard.append(m.data), 10)
    executor = RclpyExecutor(context=context)
    executor.add_node(talker)
    executor.add_node(listener)
    try:
        assert talker.trigger_configure() is TransitionCallbackReturn.SUCCESS
        assert hooks == [LifecycleState("unconfigured", 1)]
        deadline = time.monotonic() + 5
        while talker.pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.02)
        talker.pub.publish(string(data="inactive"))  # dropped: not activated yet
        assert talker.trigger_activate() is TransitionCallbackReturn.SUCCESS
        assert talker.pub.is_activated and talker.current_state.label == "active"
        talker.pub.publish(string(data="active"))
        deadline = time.monotonic() + 5
        while not heard and time.monotonic() < deadline:
            executor.spin_once(0.05)
        for _ in range(5):
            executor.spin_once(0.02)
        assert heard == ["active"]
        with pytest.raises(RCLError, match="'configure' is not possible from state 'active'"):
            talker.trigger_configure()
        # The same node over its services, answered by the rclpy executor.
        probe = Node(context._graph_context(), "lc_py_probe")
        change = probe.create_client("lifecycle_msgs/srv/ChangeState", "/lc_py/change_state")
        assert change.wait_for_service(5.0)
        request = change.new_request()
        request.transition.label = "deactivate"
        future = change.call_async(request, timeout_s=5.0)
        deadline = time.monotonic() + 5
        while not future.done() and time.monotonic() < deadline:
            executor.spin_once(0.05)
        assert future.result().success
        assert talker.current_state == LifecycleState("inactive", 2)
        assert not talker.pub.is_activated
        probe.destroy_node()
    finally:
        executor.shutdown()
        talker.destroy_node()
        listener.destroy_node()
        context.try_shutdown()
