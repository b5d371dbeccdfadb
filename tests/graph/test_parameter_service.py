"""Parameter services: rcl_interfaces requests in, responses out (through CDR), events published."""

from __future__ import annotations

import time
from typing import Any

import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.graph.parameter_service import (
    PARAMETER_EVENTS_TOPIC,
    SERVICE_TYPES,
    ParameterEventPublisher,
    ParameterHandlers,
)
from ar4sim.graph.parameters import (
    IntegerRange,
    Parameter,
    ParameterDescriptor,
    ParameterStore,
    SetResult,
    descriptor_from_msg,
    parameter_from_fields,
    parameter_from_msg,
    parameter_to_msg,
)
from ar4sim.msgs import default_store


@pytest.fixture
def messages() -> Any:
    return default_store()


@pytest.fixture
def store() -> ParameterStore:
    parameters = ParameterStore({"update_rate": 200}, where="/left/controller_manager")
    parameters.declare("update_rate", 100, ParameterDescriptor(read_only=True))
    parameters.declare("use_sim_time", False)
    parameters.declare("jtc.type", "joint_trajectory_controller/JointTrajectoryController")
    parameters.declare("gain", 5, ParameterDescriptor(integer_range=IntegerRange(0, 10)))
    return parameters


def call(messages: Any, handlers: ParameterHandlers, service: str, **fields: Any) -> Any:
    """Send a request through CDR to a handler and bring the response back through CDR."""
    srv = messages.service(SERVICE_TYPES[service])
    request = messages.new(srv.request, **fields)
    request = messages.deserialize(messages.serialize(request, srv.request), srv.request)
    response = getattr(handlers, service)(request, messages.new(srv.response))
    return messages.deserialize(messages.serialize(response, srv.response), srv.response)


def test_list_parameters(messages: Any, store: ParameterStore) -> None:
    handlers = ParameterHandlers(store, messages)
    everything = call(messages, handlers, "list_parameters", prefixes=[], depth=0)
    assert list(everything.result.names) == ["update_rate", "use_sim_time", "jtc.type", "gain"]
    assert list(everything.result.prefixes) == ["jtc"]
    only_jtc = call(messages, handlers, "list_parameters", prefixes=["jtc"], depth=0)
    assert list(only_jtc.result.names) == ["jtc.type"]


def test_get_parameters_and_types(messages: Any, store: ParameterStore) -> None:
    handlers = ParameterHandlers(store, messages)
    got = call(messages, handlers, "get_parameters", names=["update_rate", "jtc.type"])
    values = [parameter_from_fields("x", v).value for v in got.values]
    assert values == [200, "joint_trajectory_controller/JointTrajectoryController"]
    types = call(messages, handlers, "get_parameter_types", names=["use_sim_time", "gain"])
    assert list(types.types) == [1, 2]
    # rclpy answers nothing at all when one name is unknown.
    assert list(call(messages, handlers, "get_parameters", names=["gain", "nope"]).values) == []
    assert list(call(messages, handlers, "get_parameter_types", names=["nope"]).types) == []


def test_describe_parameters(messages: Any, store: ParameterStore) -> None:
    handlers = ParameterHandlers(store, messages)
    described = call(messages, handlers, "describe_parameters", names=["update_rate", "gain"])
    first, second = (descriptor_from_msg(d) for d in described.descriptors)
    assert (first.name, first.read_only, first.type) == ("update_rate", True, 2)
    assert second.integer_range == IntegerRange(0, 10)
    assert list(call(messages, handlers, "describe_parameters", names=["x"]).descriptors) == []


def test_set_parameters_one_by_one(messages: Any, store: ParameterStore) -> None:
    handlers = ParameterHandlers(store, messages)
    request = [
        parameter_to_msg(messages, Parameter("gain", 7)),
        parameter_to_msg(messages, Parameter("gain", 70)),
        parameter_to_msg(messages, Parameter("update_rate", 5)),
        parameter_to_msg(messages, Parameter("ghost", 1)),
        parameter_to_msg(messages, Parameter("use_sim_time", "yes")),
    ]
    response = call(messages, handlers, "set_parameters", parameters=request)
    results = [SetResult(bool(r.successful), str(r.reason)) for r in response.results]
    assert results[0] == SetResult(True)
    assert "out of range" in results[1].reason
    assert results[2] == SetResult(False, "Trying to set a read-only parameter: update_rate.")
    assert not results[3].successful and "'ghost' not declared" in results[3].reason
    assert "expected 'BOOL' got 'STRING'" in results[4].reason
    assert store.get("gain").value == 7


def test_set_parameters_atomically(messages: Any, store: ParameterStore) -> None:
    handlers = ParameterHandlers(store, messages)
    batch = [
        parameter_to_msg(messages, Parameter("gain", 3)),
        parameter_to_msg(messages, Parameter("use_sim_time", 1)),
    ]
    response = call(messages, handlers, "set_parameters_atomically", parameters=batch)
    assert not response.result.successful
    assert store.get("gain").value == 5
    batch = [
        parameter_to_msg(messages, Parameter("gain", 3)),
        parameter_to_msg(messages, Parameter("use_sim_time", True)),
    ]
    response = call(messages, handlers, "set_parameters_atomically", parameters=batch)
    assert response.result.successful
    assert (store.get("gain").value, store.get("use_sim_time").value) == (3, True)


def test_bad_type_number_in_a_request_is_an_answer_not_a_crash(
    messages: Any, store: ParameterStore
) -> None:
    handlers = ParameterHandlers(store, messages)
    bogus = parameter_to_msg(messages, Parameter("gain", 1))
    bogus.value.type = 42
    response = call(messages, handlers, "set_parameters", parameters=[bogus])
    assert not response.results[0].successful
    assert "not a ParameterType" in response.results[0].reason


def test_a_raising_callback_gives_a_refusal_not_a_crash(
    messages: Any, store: ParameterStore
) -> None:
    def broken(params: list[Parameter]) -> SetResult:
        raise RuntimeError("controller not configured")

    store.add_on_set_callback(broken)
    handlers = ParameterHandlers(store, messages)
    msg = parameter_to_msg(messages, Parameter("gain", 2))
    response = call(messages, handlers, "set_parameters_atomically", parameters=[msg])
    assert not response.result.successful
    assert "controller not configured" in response.result.reason
    assert store.get("gain").value == 5


def test_callbacks_may_answer_with_the_message(messages: Any, store: ParameterStore) -> None:
    refusal = messages.new("rcl_interfaces/msg/SetParametersResult", successful=False, reason="no")
    store.add_on_set_callback(lambda params: refusal)
    assert store.set([Parameter("gain", 2)]) == [SetResult(False, "no")]


def test_events_for_new_changed_and_deleted(ctx: Context) -> None:
    node = Node(ctx, "controller_manager", namespace="left", start_parameter_services=False)
    listener = Node(ctx, "event_listener", start_parameter_services=False)
    received: list[Any] = []
    listener.create_subscription(
        "rcl_interfaces/msg/ParameterEvent", PARAMETER_EVENTS_TOPIC, received.append, 100
    )
    store = node.parameter_store
    ParameterEventPublisher(node, store, ctx.store)
    store.declare("rate", 10)
    store.set([Parameter("rate", 20)])
    store.declare("tmp")
    store.set([Parameter("tmp", 1)])
    store.set([Parameter("tmp")])
    executor = SingleThreadedExecutor()
    executor.add_node(listener)
    deadline = time.monotonic() + 5.0
    while len(received) < 5 and time.monotonic() < deadline:
        executor.spin_once(0.05)
    executor.shutdown()
    name = "rcl_interfaces/msg/ParameterEvent"
    events = [ctx.store.deserialize(ctx.store.serialize(m, name), name) for m in received]
    assert [e.node for e in events] == ["/left/controller_manager"] * 5
    assert parameter_from_msg(events[0].new_parameters[0]) == Parameter("rate", 10)
    assert parameter_from_msg(events[1].changed_parameters[0]) == Parameter("rate", 20)
    assert parameter_from_msg(events[3].new_parameters[0]) == Parameter("tmp", 1)
    assert parameter_from_msg(events[4].deleted_parameters[0]) == Parameter("tmp")


def test_node_offers_the_six_services_with_overrides_from_its_arguments(
    ctx: Context, tmp_path: Any
) -> None:
    params = tmp_path / "cm.yaml"
    params.write_text(
        "/**:\n  ros__parameters:\n    use_sim_time: false\n"
        "left:\n  controller_manager:\n    ros__parameters:\n      update_rate: 100\n"
        "      jtc:\n        type: joint_trajectory_controller/JointTrajectoryController\n"
    )
    node = Node(
        ctx,
        "cm",
        cli_args=[
            "--ros-args", "-r", "__node:=controller_manager", "-r", "__ns:=/left",
            "--params-file", str(params), "-p", "controller_manager:gain:=3",
        ],
    )  # fmt: skip
    assert node.get_fully_qualified_name() == "/left/controller_manager"
    node.declare_parameter("update_rate", 50, ParameterDescriptor(read_only=True))
    node.declare_parameter("jtc.type", "")
    # '-p node:name' names a node in the root namespace only, as rclcpp matches it.
    node.declare_parameter("gain", 1)
    assert node.get_parameter("update_rate").value == 100
    assert node.get_parameter("gain").value == 1

    caller = Node(ctx, "param_caller", start_parameter_services=False)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    executor.add_node(caller)

    def ask(service: str, **fields: Any) -> Any:
        srv = ctx.store.service(SERVICE_TYPES[service])
        client = caller.create_client(srv.name, f"/left/controller_manager/{service}")
        future = client.call_async(ctx.store.new(srv.request, **fields))
        executor.spin_until_future_complete(future, 5.0)
        assert future.done(), f"no answer from {service}"
        return future.result()

    names = ask("list_parameters", prefixes=[], depth=0).result.names
    assert set(names) == {"use_sim_time", "update_rate", "jtc.type", "gain"}
    values = ask("get_parameters", names=["update_rate", "jtc.type"]).values
    assert [parameter_from_fields("v", v).value for v in values] == [
        100,
        "joint_trajectory_controller/JointTrajectoryController",
    ]
    assert list(ask("get_parameter_types", names=["use_sim_time"]).types) == [1]
    (descriptor,) = ask("describe_parameters", names=["update_rate"]).descriptors
    assert descriptor.read_only
    results = ask(
        "set_parameters",
        parameters=[
            parameter_to_msg(ctx.store, Parameter("gain", 9)),
            parameter_to_msg(ctx.store, Parameter("update_rate", 1)),
        ],
    ).results
    assert [bool(r.successful) for r in results] == [True, False]
    assert node.get_parameter("gain").value == 9
    atomic = ask(
        "set_parameters_atomically",
        parameters=[parameter_to_msg(ctx.store, Parameter("use_sim_time", True))],
    ).result
    assert atomic.successful
    executor.shutdown()
