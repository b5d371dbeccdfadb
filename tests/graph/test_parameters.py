"""Parameters: types, declare with overrides, set with callbacks and descriptors, list, messages."""

from __future__ import annotations

import pytest

from ar4sim.graph.errors import GraphError
from ar4sim.graph.parameters import (
    FloatingPointRange,
    IntegerRange,
    InvalidParameterTypeError,
    InvalidParameterValueError,
    Parameter,
    ParameterAlreadyDeclaredError,
    ParameterChange,
    ParameterDescriptor,
    ParameterError,
    ParameterImmutableError,
    ParameterNotDeclaredError,
    ParameterStore,
    ParameterType,
    ParameterUninitializedError,
    SetResult,
    descriptor_from_msg,
    descriptor_to_msg,
    list_result_to_msg,
    parameter_event_to_msg,
    parameter_from_fields,
    parameter_from_msg,
    parameter_to_msg,
    parameter_value_to_dict,
    set_result_to_msg,
)


def test_type_numbers_are_rcl_interfaces() -> None:
    assert [t.value for t in ParameterType] == list(range(10))
    assert ParameterType.STRING_ARRAY.name == "STRING_ARRAY"


@pytest.mark.parametrize(
    ("value", "kind"),
    [
        (None, ParameterType.NOT_SET),
        (True, ParameterType.BOOL),
        (3, ParameterType.INTEGER),
        (3.0, ParameterType.DOUBLE),
        ("x", ParameterType.STRING),
        ([b"\x01", b"\x02"], ParameterType.BYTE_ARRAY),
        ([], ParameterType.BYTE_ARRAY),
        ([True, False], ParameterType.BOOL_ARRAY),
        ((1, 2), ParameterType.INTEGER_ARRAY),
        ([1.0, 2.5], ParameterType.DOUBLE_ARRAY),
        (["a", "b"], ParameterType.STRING_ARRAY),
    ],
)
def test_type_inferred_like_rclpy(value: object, kind: ParameterType) -> None:
    assert ParameterType.from_value(value) is kind
    assert Parameter("p", value).type is kind


def test_bad_values_are_refused() -> None:
    with pytest.raises(ParameterError, match="mixes element types"):
        Parameter("p", [1, "a"])
    with pytest.raises(ParameterError, match="is not a parameter value"):
        Parameter("p", {"a": 1})
    with pytest.raises(ParameterError, match="do not agree"):
        Parameter("p", 1.0, ParameterType.INTEGER)
    assert Parameter("p", (1, 2)).value == [1, 2]


def test_declare_takes_default_or_override_and_checks_its_type() -> None:
    store = ParameterStore({"rate": 50, "name": "x", "gain": 2}, where="/left/cm")
    assert store.declare("rate", 100).value == 50
    assert store.declare("other", 1.5).value == 1.5
    assert store.declare("gain", 2, ignore_override=True).value == 2
    with pytest.raises(InvalidParameterTypeError) as caught:
        store.declare("name", 3)
    assert caught.value.name == "name"
    assert (caught.value.expected, caught.value.given) == (
        ParameterType.INTEGER,
        ParameterType.STRING,
    )
    assert "declared INTEGER but the override" in str(caught.value)
    with pytest.raises(ParameterAlreadyDeclaredError, match="'rate' is already declared on /left"):
        store.declare("rate", 1)
    assert isinstance(caught.value, GraphError)


def test_int_override_for_double_parameter_is_a_type_error() -> None:
    store = ParameterStore({"tolerance": 1})
    with pytest.raises(InvalidParameterTypeError, match="declared DOUBLE"):
        store.declare("tolerance", 0.01)


def test_typed_declaration_without_value() -> None:
    store = ParameterStore({"robot_description": "<robot/>"})
    assert store.declare("robot_description", ParameterType.STRING).value == "<robot/>"
    store.declare("joints", ParameterType.STRING_ARRAY)
    with pytest.raises(ParameterUninitializedError, match="-p joints:=VALUE"):
        store.get("joints")
    assert store.get_or("joints", Parameter("joints", ["a"])).value == ["a"]
    with pytest.raises(ParameterError, match="statically typed NOT_SET"):
        store.declare("z", ParameterType.NOT_SET)
    with pytest.raises(ParameterError, match="needs a default value or a ParameterType"):
        store.declare("w", None, ParameterDescriptor())


def test_dynamic_typing() -> None:
    store = ParameterStore()
    store.declare("anything")
    assert store.get("anything").value is None
    store.set([Parameter("anything", "now a string")])
    assert store.get("anything").value == "now a string"
    assert store.set([Parameter("anything", 5)]) == [SetResult(True)]


def test_set_checks_type_per_parameter() -> None:
    store = ParameterStore()
    store.declare("rate", 100)
    results = store.set([Parameter("rate", 2.0), Parameter("rate", 7)])
    assert results == [
        SetResult(False, "Wrong parameter type, expected 'INTEGER' got 'DOUBLE'"),
        SetResult(True),
    ]
    assert store.get("rate").value == 7


def test_undeclared_set_raises_unless_allowed() -> None:
    store = ParameterStore(where="/n")
    with pytest.raises(ParameterNotDeclaredError, match="'ghost' not declared on /n"):
        store.set([Parameter("ghost", 1)])
    with pytest.raises(ParameterNotDeclaredError):
        store.get("ghost")
    open_store = ParameterStore(allow_undeclared_parameters=True)
    assert open_store.get("ghost").type is ParameterType.NOT_SET
    assert open_store.set([Parameter("ghost", 1)]) == [SetResult(True)]
    assert open_store.get("ghost").value == 1
    assert open_store.describe("ghost").dynamic_typing


def test_on_set_callbacks_can_refuse_with_a_reason() -> None:
    store = ParameterStore()
    store.declare("speed", 1.0)
    seen: list[list[str]] = []

    def no_fast(params: list[Parameter]) -> SetResult:
        seen.append([p.name for p in params])
        if any(p.value > 10.0 for p in params):
            return SetResult(False, "speed above 10 m/s")
        return SetResult(True)

    store.add_on_set_callback(no_fast)
    assert store.set([Parameter("speed", 20.0)]) == [SetResult(False, "speed above 10 m/s")]
    assert store.get("speed").value == 1.0
    assert store.set([Parameter("speed", 5.0)]) == [SetResult(True)]
    assert store.get("speed").value == 5.0
    with pytest.raises(InvalidParameterValueError, match="speed above 10 m/s"):
        store.declare("speed_max", 11.0)
    assert not store.has("speed_max")
    assert seen[0] == ["speed"]
    store.remove_on_set_callback(no_fast)
    assert store.set([Parameter("speed", 50.0)]) == [SetResult(True)]


def test_pre_and_post_set_callbacks() -> None:
    store = ParameterStore()
    store.declare("a", 1)
    store.declare("b", 1)
    told: list[list[str]] = []
    store.add_pre_set_callback(lambda ps: [*ps, Parameter("b", 99)])
    store.add_post_set_callback(lambda ps: told.append([p.name for p in ps]))
    assert store.set_atomically([Parameter("a", 2)]) == SetResult(True)
    assert (store.get("a").value, store.get("b").value) == (2, 99)
    assert told == [["a", "b"]]
    empty = ParameterStore()
    empty.declare("a", 1)
    empty.add_pre_set_callback(lambda ps: [])
    assert not empty.set_atomically([Parameter("a", 2)]).successful


def test_set_atomically_is_all_or_nothing() -> None:
    store = ParameterStore()
    store.declare("a", 1)
    store.declare("b", "x")
    result = store.set_atomically([Parameter("a", 2), Parameter("b", 3)])
    assert not result.successful
    assert "expected 'STRING' got 'INTEGER'" in result.reason
    assert store.get("a").value == 1


def test_read_only_and_ranges() -> None:
    store = ParameterStore({"update_rate": 200})
    store.declare("update_rate", 100, ParameterDescriptor(read_only=True))
    assert store.get("update_rate").value == 200
    assert store.set([Parameter("update_rate", 5)]) == [
        SetResult(False, "Trying to set a read-only parameter: update_rate.")
    ]
    with pytest.raises(ParameterImmutableError):
        store.undeclare("update_rate")
    store.declare("n", 5, ParameterDescriptor(integer_range=IntegerRange(0, 10, 5)))
    assert [r.successful for r in store.set([Parameter("n", v) for v in (0, 10, 5, 7, 11)])] == [
        True, True, True, False, False,
    ]  # fmt: skip
    assert "out of range. Min: 0, Max: 10, value: 11" in store.set([Parameter("n", 11)])[0].reason
    assert "not a valid step" in store.set([Parameter("n", 7)])[0].reason
    quarter = FloatingPointRange(0.0, 1.0, 0.25)
    store.declare("x", 0.5, ParameterDescriptor(floating_point_range=quarter))
    results = store.set([Parameter("x", v) for v in (1.0, 0.75, 0.3, 1.5)])
    assert [r.successful for r in results] == [True, True, False, False]
    with pytest.raises(InvalidParameterValueError, match="out of range"):
        ParameterStore({"y": 5.0}).declare(
            "y", 0.5, ParameterDescriptor(floating_point_range=FloatingPointRange(0.0, 1.0))
        )


def test_undeclare_and_not_set_deletes() -> None:
    store = ParameterStore()
    store.declare("a", 1)
    store.undeclare("a")
    assert not store.has("a")
    with pytest.raises(ParameterNotDeclaredError):
        store.undeclare("a")
    store.declare("dyn")
    store.set([Parameter("dyn", 3)])
    assert store.set([Parameter("dyn")]) == [SetResult(True)]
    assert not store.has("dyn")
    store.declare("static", 1)
    assert store.set([Parameter("static")]) == [
        SetResult(False, "Static parameter cannot be undeclared")
    ]


def test_change_listener_sees_new_changed_deleted() -> None:
    store = ParameterStore()
    changes: list[ParameterChange] = []
    store.add_change_listener(changes.append)
    store.declare("a", 1)
    store.set([Parameter("a", 2)])
    store.declare("d")
    store.set([Parameter("d", 1)])
    store.set([Parameter("d")])
    assert [c.new for c in changes[:1]] == [[Parameter("a", 1)]]
    assert changes[1].changed == [Parameter("a", 2)]
    assert changes[3].new == [Parameter("d", 1)]
    assert changes[4].deleted == [Parameter("d")]


def test_automatically_declare_from_overrides() -> None:
    store = ParameterStore(
        {"joints": ["j1", "j2"], "rate": 10}, automatically_declare_parameters_from_overrides=True
    )
    assert store.names() == ["joints", "rate"]
    assert store.get("joints").value == ["j1", "j2"]
    assert store.describe("rate").type == ParameterType.INTEGER


def build_listing_store() -> ParameterStore:
    store = ParameterStore()
    for name in ("use_sim_time", "constraints.goal_time", "constraints.joint_1.goal", "gains.p"):
        store.declare(name, 1.0)
    return store


def test_list_like_list_parameters() -> None:
    store = build_listing_store()
    everything = store.list([], 0)
    assert everything.names == [
        "use_sim_time", "constraints.goal_time", "constraints.joint_1.goal", "gains.p",
    ]  # fmt: skip
    assert everything.prefixes == ["constraints", "constraints.joint_1", "gains"]
    assert store.list([], 1).names == ["use_sim_time"]
    assert store.list(["constraints"], 1).names == ["constraints.goal_time"]
    assert store.list(["constraints"], 0).names == [
        "constraints.goal_time",
        "constraints.joint_1.goal",
    ]
    assert store.list(["constraints"], 2).names == [
        "constraints.goal_time",
        "constraints.joint_1.goal",
    ]
    assert store.list(["gains.p"], 1).names == ["gains.p"]
    with pytest.raises(ParameterError, match="depth"):
        store.list([], -1)


def test_describe_types_and_prefix() -> None:
    store = build_listing_store()
    store.declare("joints", ["a"], ParameterDescriptor(description="joint names"))
    assert store.describe("joints").description == "joint names"
    assert store.describe("joints").name == "joints"
    assert store.types(["joints", "gains.p"]) == [
        ParameterType.STRING_ARRAY,
        ParameterType.DOUBLE,
    ]
    assert set(store.get_by_prefix("constraints")) == {"goal_time", "joint_1.goal"}


def test_value_dicts_round_trip_each_type() -> None:
    for value in (True, 3, 2.5, "s", [b"\x07"], [True], [1, 2], [0.5], ["a"], None):
        parameter = Parameter("p", value)
        fields = parameter_value_to_dict(parameter)
        assert fields["type"] == parameter.type
        assert parameter_from_fields("p", fields) == parameter


def test_messages_round_trip_through_cdr() -> None:
    from ar4sim.msgs import default_store

    store = default_store()
    for value in (True, -4, 0.25, "text", [b"\x01", b"\xff"], [False], [3], [1.5], ["x"], None):
        parameter = Parameter("ns.p", value)
        msg = parameter_to_msg(store, parameter)
        data = store.serialize(msg, "rcl_interfaces/msg/Parameter")
        back = parameter_from_msg(store.deserialize(data, "rcl_interfaces/msg/Parameter"))
        assert back == parameter
    descriptor = ParameterDescriptor(
        name="n", type=2, description="d", read_only=True, integer_range=IntegerRange(0, 9, 3)
    )
    msg = descriptor_to_msg(store, descriptor)
    data = store.serialize(msg, "rcl_interfaces/msg/ParameterDescriptor")
    assert descriptor_from_msg(
        store.deserialize(data, "rcl_interfaces/msg/ParameterDescriptor")
    ) == descriptor
    assert set_result_to_msg(store, SetResult(False, "no")).reason == "no"
    assert list(list_result_to_msg(store, build_listing_store().list([], 1)).names) == [
        "use_sim_time"
    ]
    stamp = store.new("builtin_interfaces/msg/Time", sec=1, nanosec=2)
    event = parameter_event_to_msg(
        store, ParameterChange(new=[Parameter("a", 1)]), "/left/cm", stamp
    )
    data = store.serialize(event, "rcl_interfaces/msg/ParameterEvent")
    decoded = store.deserialize(data, "rcl_interfaces/msg/ParameterEvent")
    assert decoded.node == "/left/cm"
    assert parameter_from_msg(decoded.new_parameters[0]) == Parameter("a", 1)


def test_bad_message_type_number() -> None:
    with pytest.raises(ParameterError, match="not a ParameterType"):
        parameter_from_fields("p", {"type": 42})
