"""Lifecycle nodes in a launch: ChangeState events, LifecycleTransition, clients over the graph."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

import pytest

from ar4sim.graph import Context
from ar4sim.graph import Node as GraphNode
from ar4sim.launch.actions import EmitEvent, LogInfo, RegisterEventHandler, Shutdown, TimerAction
from ar4sim.launch.launch_ros.actions import LifecycleNode, LifecycleTransition
from ar4sim.launch.launch_ros.event_handlers import OnStateTransition
from ar4sim.launch.launch_ros.events import matches_node_name
from ar4sim.launch.launch_ros.events.lifecycle import ChangeState

Runner = Callable[..., tuple[int, str]]
CONFIGURE, ACTIVATE, DEACTIVATE = 1, 3, 4


def talker() -> LifecycleNode:
    return LifecycleNode(
        package="lifecycle",
        executable="lifecycle_talker",
        name="lc_talker",
        namespace="lab",
        output="screen",
        parameters=[{"period_s": 0.05}],
    )


def change(node: LifecycleNode, transition_id: int) -> EmitEvent:
    return EmitEvent(
        event=ChangeState(lifecycle_node_matcher=lambda action: action is node,
                          transition_id=transition_id)
    )  # fmt: skip


def test_change_state_events_configure_then_activate(run_launch: Runner) -> None:
    node = talker()
    on_inactive = OnStateTransition(
        target_lifecycle_node=node,
        start_state="configuring",
        goal_state="inactive",
        entities=[LogInfo(msg="talker is inactive"), change(node, ACTIVATE)],
    )
    on_active = OnStateTransition(
        target_lifecycle_node=node,
        goal_state="active",
        entities=[
            LogInfo(msg="talker is active"),
            TimerAction(period=0.4, actions=[Shutdown(reason="test over")]),
        ],
    )
    code, out = run_launch(
        RegisterEventHandler(on_inactive),
        RegisterEventHandler(on_active),
        node,
        change(node, CONFIGURE),
    )
    assert code == 0, out
    assert out.index("on_configure() is called from state unconfigured") < out.index(
        "talker is inactive"
    )
    assert out.index("on_activate() is called from state inactive") < out.index("talker is active")
    assert "Publishing: [Lifecycle HelloWorld #2]" in out
    assert node.current_state == "PRIMARY_STATE_ACTIVE"


def test_client_over_the_graph_and_lifecycle_transition(run_launch: Runner) -> None:
    """LifecycleTransition activates; a client elsewhere checks, deactivates, is refused."""
    seen: dict[str, Any] = {}
    context = Context()

    def client() -> None:
        probe = GraphNode(context, "probe")
        get_state = probe.create_client("lifecycle_msgs/srv/GetState", "/lab/lc_talker/get_state")
        change_state = probe.create_client(
            "lifecycle_msgs/srv/ChangeState", "/lab/lc_talker/change_state"
        )
        label, deadline = "", time.monotonic() + 20
        while time.monotonic() < deadline:
            if get_state.wait_for_service(0.2):
                label = get_state.call(get_state.new_request(), 5.0).current_state.label
                if label == "active":
                    break
            time.sleep(0.05)
        seen["before"] = label
        for key, tid in (("deactivate", DEACTIVATE), ("again", DEACTIVATE)):
            request = change_state.new_request()
            request.transition.id = tid
            seen[key] = change_state.call(request, 5.0).success
        seen["after"] = get_state.call(get_state.new_request(), 5.0).current_state.label
        request = change_state.new_request()
        request.transition.label = "cleanup"  # the launch ends when it sees this one
        seen["cleanup"] = change_state.call(request, 5.0).success
        probe.destroy_node()

    node = talker()
    on_deactivated = OnStateTransition(
        target_lifecycle_node=node,
        start_state="deactivating",
        goal_state="inactive",
        entities=[LogInfo(msg="deactivated from outside")],
    )
    on_cleaned_up = OnStateTransition(
        target_lifecycle_node=node,
        transition="transition_success",
        goal_state="unconfigured",
        entities=[Shutdown(reason="test over")],
    )
    thread = threading.Thread(target=client, daemon=True)
    thread.start()
    try:
        code, out = run_launch(
            RegisterEventHandler(on_deactivated),
            RegisterEventHandler(on_cleaned_up),
            node,
            LifecycleTransition(
                lifecycle_node_names=["/lab/lc_talker"], transition_ids=[CONFIGURE, ACTIVATE]
            ),
            TimerAction(period=20.0, actions=[Shutdown(reason="timed out")]),
        )
        thread.join(10)
    finally:
        context.close()
    assert code == 0, out
    assert seen == {
        "before": "active",
        "deactivate": True,
        "again": False,
        "after": "inactive",
        "cleanup": True,
    }
    assert "deactivated from outside" in out and "timed out" not in out
    # The node says why the second deactivate was refused, naming what it could do instead.
    assert (
        "transition id 4 is not possible from state 'inactive'; possible: cleanup (2), "
        "activate (3), shutdown (6)"
    ) in out


def test_a_bad_transition_is_refused_with_a_clear_message(run_launch: Runner) -> None:
    node = talker()
    code, out = run_launch(
        node,
        EmitEvent(
            event=ChangeState(
                lifecycle_node_matcher=matches_node_name("/lab/lc_talker"), transition_id=ACTIVATE
            )
        ),
        TimerAction(period=1.0, actions=[Shutdown(reason="test over")]),
    )
    assert code == 0, out
    assert (
        "Failed to make transition 'TRANSITION_ACTIVATE' for LifecycleNode '/lab/lc_talker'" in out
    )
    assert (
        "transition id 3 is not possible from state 'unconfigured'; possible: configure (1), "
        "shutdown (5)"
    ) in out
    assert "on_activate()" not in out


def test_events_and_actions_refuse_bad_arguments() -> None:
    with pytest.raises(ValueError, match=r"given transition_id of '42', expected one of \{"):
        ChangeState(lifecycle_node_matcher=lambda action: True, transition_id=42)
    with pytest.raises(ValueError, match="No transition_ids provided"):
        LifecycleTransition(lifecycle_node_names=["talker"], transition_ids=[])
    with pytest.raises(TypeError):
        LifecycleNode(package="lifecycle", executable="lifecycle_talker", name="x")  # type: ignore[call-arg]
    with pytest.raises(RuntimeError, match="requires a 'LifecycleNode' action"):
        OnStateTransition(target_lifecycle_node="talker", entities=[])  # type: ignore[arg-type]


def test_lifecycle_node_in_xml_and_its_required_namespace(run_launch: Runner) -> None:
    from ar4sim.launch.errors import InvalidFrontendLaunchFileError
    from ar4sim.launch.launch_description_sources.frontend_launch_file_utilities import (
        parse_frontend_text,
    )

    def xml(body: str) -> Any:
        return parse_frontend_text(f"<launch>\n{body}\n</launch>", "xml", "inline.xml")

    description = xml(
        '<lifecycle_node pkg="lifecycle" exec="lifecycle_talker" name="lc_talker" namespace="lab"'
        ' output="screen"><param name="period_s" value="0.05"/></lifecycle_node>'
    )
    (node,) = description.entities
    assert isinstance(node, LifecycleNode)
    code, out = run_launch(
        description,
        LifecycleTransition(lifecycle_node_names=["/lab/lc_talker"], transition_ids=["1"]),
        TimerAction(period=0.6, actions=[Shutdown(reason="test over")]),
    )
    assert code == 0, out
    assert "on_configure() is called from state unconfigured" in out
    with pytest.raises(InvalidFrontendLaunchFileError, match="needs namespace="):
        xml('<lifecycle_node pkg="lifecycle" exec="lifecycle_talker" name="lc_talker"/>')
