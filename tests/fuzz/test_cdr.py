"""CDR decoding under hostile input: every message type, any bytes, a message or one error.

`TypeStore.deserialize` is what every subscription, service server, action server and client
runs on bytes from the network. For each type it must return a message (that serializes again)
or raise DeserializationError, quickly and without allocating for a length nobody sent.
"""

from __future__ import annotations

import time
import tracemalloc

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ar4sim.msgs import DeserializationError, TypeStore, UnknownTypeError, default_store

from .cdr_inputs import message_types, sample, spoiled

STORE = default_store()
TYPES = message_types(STORE)
# One decode of a spoiled payload of the biggest type (MoveIt's, ~6 kB) takes milliseconds;
# a second means a loop driven by a length nobody sent.
SLOW_S = 1.0
# Python's own bookkeeping of a decode stays in the low megabytes; a trusted 4 GB prefix
# would be thousands of times more.
PEAK_BYTES = 64 * 2**20
FUZZ = settings(max_examples=150, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])  # fmt: skip


def _decode(data: bytes, name: str) -> object | None:
    """Return the message `data` holds, or None when the store refuses it with its own error."""
    try:
        msg = STORE.deserialize(data, name)
    except DeserializationError as exc:
        assert name in str(exc), f"the error does not name the type: {exc}"
        return None
    # What the store hands out is a message it can write again, not a half-read object.
    STORE.serialize(msg, name)
    return msg


@pytest.fixture(scope="module")
def encodings() -> dict[str, bytes]:
    return {name: STORE.serialize(sample(STORE, name), name) for name in TYPES}


def test_every_type_a_node_can_use_is_fuzzed() -> None:
    # Subscriptions, publishers and clients look their type up in the store, services and
    # actions their parts: the fuzzed set is every message type there, parts included.
    fuzzed = set(TYPES)
    for name in STORE.names():
        kind = STORE.kind(name)
        if kind == "msg":
            assert name in fuzzed
        elif kind == "srv":
            desc = STORE.service(name)
            assert {desc.request, desc.response} <= fuzzed, name
        else:
            action = STORE.action(name)
            parts = {action.goal, action.result, action.feedback, action.feedback_message,
                     action.send_goal.request, action.get_result.response,
                     action.cancel_goal.request, action.status}  # fmt: skip
            assert parts <= fuzzed, name
    for served in ("control_msgs/action/FollowJointTrajectory_SendGoal_Request",
                   "rcl_interfaces/srv/SetParameters_Request", "sensor_msgs/msg/JointState",
                   "lifecycle_msgs/srv/ChangeState_Request", "sensor_msgs/msg/Joy"):  # fmt: skip
        assert served in fuzzed


def test_valid_samples_round_trip(encodings: dict[str, bytes]) -> None:
    # The spoilers below start from these; a sample the store cannot read back tests nothing.
    for name, data in encodings.items():
        assert STORE.serialize(STORE.deserialize(data, name), name) == data, name


def test_spoiled_encodings_of_every_type_are_read_or_refused(
    encodings: dict[str, bytes],
) -> None:
    refused = total = measured = 0
    for name, data in encodings.items():
        cases = list(spoiled(data))
        # Lengths are what could make a decoder allocate: those decodes are measured
        # (tracemalloc sees numpy's buffers too); measuring them all would double the time.
        lengths = [(how, p) for how, p in cases if not how.startswith("truncated")]
        cuts = [(how, p) for how, p in cases if how.startswith("truncated")]
        tracemalloc.start()
        try:
            for how, payload in lengths:
                tracemalloc.reset_peak()
                started = time.perf_counter()
                refused += _decode(payload, name) is None
                spent = time.perf_counter() - started
                peak = tracemalloc.get_traced_memory()[1]
                assert spent < SLOW_S, f"{name}, {how}: {spent:.2f} s"
                assert peak < PEAK_BYTES, f"{name}, {how}: {peak} bytes allocated"
        finally:
            tracemalloc.stop()
        for how, payload in cuts:
            started = time.perf_counter()
            refused += _decode(payload, name) is None
            spent = time.perf_counter() - started
            assert spent < SLOW_S, f"{name}, {how}: {spent:.2f} s"
        total += len(cases)
        measured += len(lengths)
    # Truncations and huge prefixes are refused almost always; a test that refused nothing
    # would have fed the decoder the valid samples.
    assert total > 10 * len(TYPES) and measured > 5 * len(TYPES)
    assert refused > total // 2


def test_truncation_at_the_header_and_huge_prefixes_are_refused() -> None:
    name = "sensor_msgs/msg/JointState"
    msg = STORE.new(name, name=["j1", "j2"], position=[0.5, 1.5])
    msg.header.frame_id = "abc"
    data = STORE.serialize(msg, name)
    # After the header: stamp (8 bytes), frame_id's length at 12, "abc\0" at 16, the count of
    # names at 20.
    assert data[12:16] == (4).to_bytes(4, "little") and data[20:24] == (2).to_bytes(4, "little")
    for cut in range(4):
        with pytest.raises(DeserializationError, match="does not start with a CDR header"):
            STORE.deserialize(data[:cut], name)
    for offset in (12, 20):
        spoilt = data[:offset] + b"\xff\xff\xff\xff" + data[offset + 4 :]
        with pytest.raises(DeserializationError, match="Invalid (string|sequence) length"):
            STORE.deserialize(spoilt, name)
    with pytest.raises(DeserializationError, match="left over after the message"):
        STORE.deserialize(data + b"\x00" * 8, name)
    with pytest.raises(DeserializationError, match="truncated|cannot read"):
        STORE.deserialize(data[:-9], name)
    with pytest.raises(UnknownTypeError):
        STORE.deserialize(data, "sensor_msgs/msg/NoSuchType")


def test_bounded_sequences_and_strings_over_their_bound_are_refused() -> None:
    # rosbags writes what it is given, bounds unchecked: it makes the payload a peer could
    # send, which a C++ node's bounded containers could not hold.
    writer = STORE.rosbags_typestore
    primitive = STORE.new("shape_msgs/msg/SolidPrimitive", type=1, dimensions=[1.0, 2.0, 3.0])
    within = bytes(writer.serialize_cdr(primitive, "shape_msgs/msg/SolidPrimitive"))
    assert STORE.deserialize(within, "shape_msgs/msg/SolidPrimitive").dimensions.tolist() == [
        1.0, 2.0, 3.0,
    ]  # fmt: skip
    primitive.dimensions = np.arange(5.0)
    obj = STORE.new("moveit_msgs/msg/CollisionObject", id="box")
    obj.primitives = [STORE.new("shape_msgs/msg/SolidPrimitive"), primitive]
    over = bytes(writer.serialize_cdr(obj, "moveit_msgs/msg/CollisionObject"))
    with pytest.raises(DeserializationError, match=r"'primitives\[1\]\.dimensions' holds 5 items"):
        STORE.deserialize(over, "moveit_msgs/msg/CollisionObject")
    info = STORE.new("rmw_dds_common/msg/NodeEntitiesInfo")
    info.node_name = "n" * 256
    assert STORE.deserialize(
        bytes(writer.serialize_cdr(info, "rmw_dds_common/msg/NodeEntitiesInfo")),
        "rmw_dds_common/msg/NodeEntitiesInfo",
    ).node_name == "n" * 256
    info.node_name = "é" * 200  # 200 characters, 400 bytes: the bound counts bytes
    with pytest.raises(DeserializationError, match="'node_name' holds 400 bytes, at most 256"):
        STORE.deserialize(
            bytes(writer.serialize_cdr(info, "rmw_dds_common/msg/NodeEntitiesInfo")),
            "rmw_dds_common/msg/NodeEntitiesInfo",
        )


@FUZZ
@given(name=st.sampled_from(TYPES), body=st.binary(max_size=256),
       header=st.sampled_from([b"\x00\x01\x00\x00", b"\x00\x00\x00\x00"]))  # fmt: skip
def test_random_bytes_behind_a_valid_header(name: str, body: bytes, header: bytes) -> None:
    _decode(header + body, name)


@FUZZ
@given(name=st.sampled_from(TYPES), data=st.binary(max_size=64))
def test_random_bytes_without_a_header(name: str, data: bytes) -> None:
    _decode(data, name)


@FUZZ
@given(name=st.sampled_from(TYPES), flips=st.lists(st.integers(0, 2**20), min_size=1, max_size=8))
def test_bit_flips_of_valid_encodings(name: str, flips: list[int]) -> None:
    data = bytearray(STORE.serialize(sample(STORE, name), name))
    bits = 8 * len(data)
    for flip in flips:
        data[(flip % bits) // 8] ^= 1 << (flip % 8)
    started = time.perf_counter()
    _decode(bytes(data), name)
    assert time.perf_counter() - started < SLOW_S


@FUZZ
@given(name=st.sampled_from(TYPES), cut=st.integers(0, 2**16),
       extra=st.binary(max_size=64))  # fmt: skip
def test_truncated_or_extended_valid_encodings(name: str, cut: int, extra: bytes) -> None:
    data = STORE.serialize(sample(STORE, name), name)
    _decode(data[: cut % (len(data) + 1)] + extra, name)


def test_a_store_of_its_own_refuses_the_same() -> None:
    # The bound checks are built per store, on first use: a fresh store has them too.
    store = TypeStore()
    payload = b"\x00\x01\x00\x00" + b"\x01\x00\x00\x00" + b"\x04\x00\x00\x00" + bytes(32) + bytes(4)
    with pytest.raises(DeserializationError, match="'dimensions' holds 4 items, at most 3"):
        store.deserialize(payload, "shape_msgs/msg/SolidPrimitive")
