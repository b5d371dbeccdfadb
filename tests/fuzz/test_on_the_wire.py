"""A live node under hostile traffic: garbage on its topic, its services and its action server.

The node runs in this process's Context, spun by an executor; the attacker is a second Context
whose bare Zenoh session puts and queries bytes straight onto the node's key expressions, as a
broken or hostile peer would. Every bad sample or request is dropped and counted, warned about
a handful of times per flood, answered (services) with an error or not at all, and afterwards
well-formed traffic is still served.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import pytest

from ar4sim.graph import ActionClient, ActionServer, Context, MultiThreadedExecutor, Node
from ar4sim.graph.action import GoalStatus
from ar4sim.graph.action.server import ServerGoalHandle
from ar4sim.graph.attachment import ATTACHMENT_SIZE, encode
from ar4sim.graph.keyexpr import data_key
from ar4sim.graph.subscription import should_warn
from ar4sim.msgs import DeserializationError, UnknownTypeError

from .cdr_inputs import sample, spoiled

STRING = "std_msgs/msg/String"
SET_BOOL = "std_srvs/srv/SetBool"
SET_PARAMETERS = "rcl_interfaces/srv/SetParameters"
FJT = "control_msgs/action/FollowJointTrajectory"
WRONG_HASH = "RIHS01_" + "0" * 64
GARBAGE_ATTACHMENTS = [b"", b"\x01", b"\xff" * ATTACHMENT_SIZE, b"\x00" * 16 + b"\x07" + b"g" * 16,
                       b"x" * 200]  # fmt: skip


@dataclass
class Target:
    """The node under attack and what it got."""

    ctx: Context
    node: Node
    heard: list[str]
    flags: list[bool]
    goals: list[Any]
    subscription: Any
    service: Any
    server: ActionServer


def _wait(condition: Any, timeout_s: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and not condition():
        time.sleep(0.01)
    return bool(condition())


@pytest.fixture(scope="module")
def target() -> Iterator[Target]:
    ctx = Context()
    node = Node(ctx, "fuzz_target", namespace="/fuzz")
    heard: list[str] = []
    flags: list[bool] = []
    goals: list[Any] = []
    sub = node.create_subscription(
        STRING, "chatter", lambda msg, _info: heard.append(msg.data), 100, message_info=True
    )

    def set_flag(request: Any, response: Any) -> Any:
        flags.append(bool(request.data))
        response.success = True
        response.message = "set"
        return response

    service = node.create_service(SET_BOOL, "flag", set_flag)

    def execute(goal: ServerGoalHandle) -> Any:
        goals.append(goal.request)
        goal.succeed()
        return ctx.store.new(FJT + "_Result", error_string="done")

    server = ActionServer(node, FJT, "follow", execute)
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    yield Target(ctx, node, heard, flags, goals, sub, service, server)
    executor.shutdown(timeout_s=5.0)
    spinner.join(timeout=5.0)
    node.destroy_node()
    ctx.close()


@pytest.fixture(scope="module")
def attacker(target: Target) -> Iterator[Context]:
    context = Context(router_endpoint=target.ctx.settings.router_endpoint)
    yield context
    context.close()


def _refused(data: bytes, name: str, store: Any) -> bool:
    try:
        store.deserialize(data, name)
    except DeserializationError:
        return True
    return False


def _query(session: Any, key: str, payload: bytes | None, meta: bytes | None) -> list[str]:
    """Send one raw query; return 'ok' or 'err: <text>' for each reply, once it completed."""
    kwargs: dict[str, Any] = {"timeout": 5.0}
    if payload is not None:
        kwargs["payload"] = payload
    if meta is not None:
        kwargs["attachment"] = meta
    answers = []
    for reply in session.get(key, **kwargs):
        if reply.ok is not None:
            answers.append("ok")
        else:
            answers.append(f"err: {reply.err.payload.to_string()}")
    return answers


def _warnings(caplog: pytest.LogCaptureFixture, needle: str) -> int:
    return sum(needle in record.getMessage() for record in caplog.records)


def _expected_warnings(before: int, after: int) -> int:
    return sum(should_warn(n) for n in range(before + 1, after + 1))


def test_a_node_only_takes_types_the_fuzzed_store_holds(target: Target) -> None:
    # Why fuzzing the store's types covers every node: nothing else can be subscribed or served.
    with pytest.raises(UnknownTypeError):
        target.node.create_subscription("nope_msgs/msg/Nothing", "nothing", print, 1)
    with pytest.raises(UnknownTypeError):
        target.node.create_service("nope_msgs/srv/Nothing", "nothing", lambda q, r: r)


def test_garbage_on_a_topic_is_dropped_counted_and_survived(
    target: Target, attacker: Context, caplog: pytest.LogCaptureFixture
) -> None:
    store = attacker.store
    sub = target.subscription
    key = sub.key
    valid = store.serialize(store.new(STRING, data="s1s1"), STRING)
    payloads = [payload for _, payload in spoiled(valid)] + [b"", b"\x07" * 7, b"\x00\x01"]
    refused = sum(_refused(p, STRING, store) for p in payloads)
    assert refused >= len(payloads) - 5
    matcher = attacker.session.declare_publisher(key)
    assert _wait(lambda: matcher.matching_status.matching), "the subscription was never matched"
    session = attacker.session
    before_drop, before_mismatch = sub.dropped_malformed, sub.dropped_type_mismatch
    with caplog.at_level(logging.WARNING):
        for i, payload in enumerate(payloads):
            session.put(key, payload, attachment=GARBAGE_ATTACHMENTS[i % len(GARBAGE_ATTACHMENTS)])
        # Another type's hash, and another type's name, on the same topic.
        session.put(key.rsplit("/", 1)[0] + "/" + WRONG_HASH, valid)
        other_type = data_key(attacker.domain_id, "/fuzz/chatter", "std_msgs::msg::dds_::Bool_",
                              store.type_hash("std_msgs/msg/Bool"))  # fmt: skip
        session.put(other_type, b"\x00\x01\x00\x00\x01")
        session.put(key, store.serialize(store.new(STRING, data="still here"), STRING),
                    attachment=b"\xff")  # fmt: skip
        assert _wait(lambda: "still here" in target.heard), "the node stopped hearing its topic"
    matcher.undeclare()
    assert sub.dropped_malformed - before_drop == refused
    assert sub.dropped_type_mismatch - before_mismatch == 2
    assert _warnings(caplog, "dropped a malformed std_msgs/msg/String sample") == (
        _expected_warnings(before_drop, sub.dropped_malformed)
    )
    assert _warnings(caplog, "a publisher in another process sends") == _expected_warnings(
        before_mismatch, sub.dropped_type_mismatch
    )


def _attack_service(
    attacker: Context, key: str, request_type: str, payloads: list[bytes]
) -> tuple[int, list[list[str]]]:
    """Query `key` with each payload and a garbage attachment; return (refusals, answers)."""
    store = attacker.store
    refused = 0
    answers = []
    # A flood of headerless bytes on top, enough to pass the 10th warning.
    payloads = [*payloads, *(b"\x07" * n for n in range(12))]
    for i, payload in enumerate(payloads):
        refused += _refused(payload, request_type, store)
        meta = GARBAGE_ATTACHMENTS[i % len(GARBAGE_ATTACHMENTS)]
        answers.append(_query(attacker.session, key, payload, meta))
    # No payload at all, and a request with the wrong type hash: nobody serves that key.
    answers.append(_query(attacker.session, key, None, None))
    assert _query(attacker.session, key.rsplit("/", 1)[0] + "/" + WRONG_HASH, b"\x00", None) == []
    return refused + 1, answers


def _assert_answered(answers: list[list[str]], refused: int) -> None:
    # One reply to each query: an error for what the server could not read.
    assert all(len(replies) == 1 for replies in answers), answers
    errors = [r[0] for r in answers if r[0].startswith("err")]
    assert len(errors) == refused
    assert all("unreadable" in e for e in errors), errors[:3]


def test_garbage_requests_to_a_service_get_an_error_and_it_still_answers(
    target: Target, attacker: Context, caplog: pytest.LogCaptureFixture
) -> None:
    store = attacker.store
    service = target.service
    desc = store.service(SET_BOOL)
    valid = store.serialize(store.new(desc.request, data=True), desc.request)
    payloads = [payload for _, payload in spoiled(valid)]
    before = service.malformed_requests
    with caplog.at_level(logging.WARNING):
        refused, answers = _attack_service(attacker, service.key, desc.request, payloads)
    _assert_answered(answers, refused)
    assert service.malformed_requests - before == refused > 10
    assert _warnings(caplog, "service /fuzz/flag: unreadable") == _expected_warnings(
        before, service.malformed_requests
    )
    client = Node(attacker, "fuzz_caller").create_client(SET_BOOL, "/fuzz/flag")
    assert client.wait_for_service(5.0)
    target.flags.clear()
    response = client.call(store.new(desc.request, data=False), timeout_s=5.0)
    assert response.success and response.message == "set"
    assert target.flags == [False]


def test_garbage_to_the_parameter_services_gets_an_error_and_they_still_answer(
    target: Target, attacker: Context
) -> None:
    store = attacker.store
    desc = store.service(SET_PARAMETERS)
    key = data_key(attacker.domain_id, "/fuzz/fuzz_target/set_parameters", desc.dds_type_name,
                   desc.type_hash)  # fmt: skip
    valid = store.serialize(sample(store, desc.request), desc.request)
    payloads = [payload for _, payload in spoiled(valid)]
    refused, answers = _attack_service(attacker, key, desc.request, payloads)
    _assert_answered(answers, refused)
    client = Node(attacker, "fuzz_param_caller").create_client(
        "rcl_interfaces/srv/ListParameters", "/fuzz/fuzz_target/list_parameters"
    )
    assert client.wait_for_service(5.0)
    listed = client.call(store.new("rcl_interfaces/srv/ListParameters_Request"), timeout_s=5.0)
    assert "use_sim_time" in list(listed.result.names)


def test_garbage_goals_get_an_error_and_the_action_server_still_executes(
    target: Target, attacker: Context, caplog: pytest.LogCaptureFixture
) -> None:
    store = attacker.store
    server = target.server
    send_goal = store.action(FJT).send_goal
    key = data_key(attacker.domain_id, "/fuzz/follow/_action/send_goal", send_goal.dds_type_name,
                   send_goal.type_hash)  # fmt: skip
    valid = store.serialize(sample(store, send_goal.request), send_goal.request)
    payloads = [payload for _, payload in spoiled(valid)]
    before = server.malformed_requests
    goals_before = len(target.goals)
    with caplog.at_level(logging.WARNING):
        refused, answers = _attack_service(attacker, key, send_goal.request, payloads)
    _assert_answered(answers, refused)
    assert server.malformed_requests - before == refused
    # The spoilt payloads that still read as goals (garbage in the goal's own numbers) were
    # accepted and executed like any other, once per goal id; a repeated id is refused.
    ids = set()
    for payload in payloads:
        if not _refused(payload, send_goal.request, store):
            ids.add(bytes(store.deserialize(payload, send_goal.request).goal_id.uuid))
    readable = len(answers) - refused
    assert readable > len(ids) >= 1
    assert _wait(lambda: len(target.goals) - goals_before == len(ids))
    assert server.duplicate_goal_ids == readable - len(ids)
    assert _warnings(caplog, "is already in use; rejected") == _expected_warnings(
        0, server.duplicate_goal_ids
    )
    client = ActionClient(Node(attacker, "fuzz_goal_sender"), FJT, "/fuzz/follow")
    assert client.wait_for_server(5.0)
    goal = store.new(FJT + "_Goal")
    goal.trajectory.joint_names = ["joint_1"]
    result = client.send_goal(goal, timeout_s=5.0)
    assert GoalStatus(int(result.status)) == GoalStatus.SUCCEEDED
    assert result.result.error_string == "done"
    assert list(target.goals[-1].trajectory.joint_names) == ["joint_1"]


def test_the_attachment_the_services_reply_with_is_well_formed(
    target: Target, attacker: Context
) -> None:
    # A garbage attachment in the request is answered with sequence 0 and a zero GID, a
    # well-formed one with its own: the reply never echoes bytes it could not read.
    store = attacker.store
    desc = store.service(SET_BOOL)
    payload = store.serialize(store.new(desc.request, data=True), desc.request)
    metas = []
    for meta in (b"\x05" * 40, encode(41, b"G" * 16)):
        for reply in attacker.session.get(target.service.key, payload=payload, attachment=meta,
                                          timeout=5.0):  # fmt: skip
            assert reply.ok is not None
            metas.append(reply.ok.attachment.to_bytes())
    assert [len(m) for m in metas] == [ATTACHMENT_SIZE, ATTACHMENT_SIZE]
    assert metas[0][:8] == bytes(8) and metas[0][17:] == bytes(16)
    assert int.from_bytes(metas[1][:8], "little") == 41 and metas[1][17:] == b"G" * 16
