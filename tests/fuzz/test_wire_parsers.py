"""The small decoders of what arrives beside a payload: attachments, key expressions, tokens.

Each takes bytes or text a peer wrote. Attachment.decode and EntityToken.parse answer None for
anything not of rmw_zenoh's layout, QoSProfile.from_token raises InvalidQoSError, type_of_key
always answers two chunks; none of them may raise anything else or accept a near miss.
"""

from __future__ import annotations

import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ar4sim.graph.attachment import ATTACHMENT_SIZE, GID_SIZE, Attachment, encode, gid_for
from ar4sim.graph.errors import InvalidQoSError
from ar4sim.graph.keyexpr import any_type_key, data_key, strip_slashes, type_of_key
from ar4sim.graph.liveliness import PREFIX, EntityKind, EntityToken, ros_type_name
from ar4sim.graph.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)

FUZZ = settings(max_examples=200, deadline=None, derandomize=True)

INT64 = st.integers(-(2**63), 2**63 - 1)
GIDS = st.binary(min_size=GID_SIZE, max_size=GID_SIZE)
# Name chunks as rmw_zenoh mangles them: no '/', nothing empty.
CHUNK = st.text(st.characters(codec="ascii", exclude_characters="/%*$#?\x00"), min_size=1,
                max_size=12)  # fmt: skip


def _spoil(key: str, data: st.DataObject) -> str:
    """Return `key` with one chunk replaced, dropped, duplicated or mutated by hypothesis."""
    chunks = key.split("/")
    i = data.draw(st.integers(0, len(chunks) - 1))
    how = data.draw(st.sampled_from(["replace", "drop", "double", "empty", "suffix"]))
    if how == "replace":
        chunks[i] = data.draw(st.text(max_size=6))
    elif how == "drop":
        del chunks[i]
    elif how == "double":
        chunks.insert(i, chunks[i])
    elif how == "empty":
        chunks[i] = ""
    else:
        chunks[i] += data.draw(st.sampled_from([" ", "_0", "x", "٣", "-1", "+1", "\u00a0"]))
    return "/".join(chunks)


# -- attachments ---------------------------------------------------------------------------


@FUZZ
@given(seq=INT64, stamp=INT64, gid=GIDS)
def test_attachments_round_trip(seq: int, stamp: int, gid: bytes) -> None:
    wire = Attachment(seq, stamp, gid).encode()
    assert len(wire) == ATTACHMENT_SIZE
    assert Attachment.decode(wire) == Attachment(seq, stamp, gid)
    assert Attachment.decode(memoryview(bytearray(wire))) == Attachment(seq, stamp, gid)


@FUZZ
@given(data=st.binary(max_size=80))
def test_random_attachment_bytes_decode_to_none_or_their_own_layout(data: bytes) -> None:
    meta = Attachment.decode(data)
    if meta is not None:
        assert len(data) == ATTACHMENT_SIZE and data[16] == GID_SIZE
        assert meta.encode() == data


@FUZZ
@given(seq=INT64, gid=GIDS, cut=st.integers(0, ATTACHMENT_SIZE - 1),
       extra=st.binary(min_size=1, max_size=16), gid_len=st.integers(0, 255))  # fmt: skip
def test_truncated_oversized_or_misprefixed_attachments_are_none(
    seq: int, gid: bytes, cut: int, extra: bytes, gid_len: int
) -> None:
    wire = encode(seq, gid)
    assert Attachment.decode(wire[:cut]) is None
    assert Attachment.decode(wire + extra) is None
    if gid_len != GID_SIZE:
        assert Attachment.decode(wire[:16] + bytes([gid_len]) + wire[17:]) is None


def test_attachment_layout_is_rmw_zenohs() -> None:
    gid = gid_for("@ros2_lv/0/zid/0/1/MP/%/%/talker/chatter")
    wire = Attachment(7, 1_700_000_000_000_000_000, gid).encode()
    assert struct.unpack_from("<qqB", wire) == (7, 1_700_000_000_000_000_000, GID_SIZE)
    assert wire[17:] == gid and len(gid) == GID_SIZE


# -- key expressions -----------------------------------------------------------------------


@FUZZ
@given(domain=st.integers(0, 232), names=st.lists(CHUNK, min_size=1, max_size=4),
       dds_type=CHUNK, type_hash=CHUNK)  # fmt: skip
def test_data_keys_give_their_type_back(
    domain: int, names: list[str], dds_type: str, type_hash: str
) -> None:
    topic = "/" + "/".join(names)
    key = data_key(domain, topic, dds_type, type_hash)
    assert key == f"{domain}/{strip_slashes(topic)}/{dds_type}/{type_hash}"
    assert type_of_key(key) == (dds_type, type_hash)
    assert any_type_key(domain, topic) == f"{domain}/{'/'.join(names)}/*/*"


@FUZZ
@given(key=st.text(max_size=60))
def test_any_text_splits_into_two_chunks_without_slashes(key: str) -> None:
    dds_type, type_hash = type_of_key(key)
    assert "/" not in dds_type and "/" not in type_hash
    assert key.endswith(f"{dds_type}/{type_hash}" if "/" in key else type_hash)
    # A chunk that is no rmw type name comes back as it is, never raising.
    assert isinstance(ros_type_name(dds_type), str)


# -- liveliness tokens and their QoS chunk -------------------------------------------------

QOS = st.builds(
    QoSProfile,
    depth=st.integers(1, 5000),
    reliability=st.sampled_from([ReliabilityPolicy.RELIABLE, ReliabilityPolicy.BEST_EFFORT]),
    durability=st.sampled_from([DurabilityPolicy.VOLATILE, DurabilityPolicy.TRANSIENT_LOCAL]),
    history=st.sampled_from([HistoryPolicy.KEEP_LAST, HistoryPolicy.KEEP_ALL]),
    liveliness=st.sampled_from([LivelinessPolicy.AUTOMATIC, LivelinessPolicy.MANUAL_BY_TOPIC]),
)
NAME = st.lists(CHUNK, min_size=1, max_size=3).map(lambda parts: "/".join(parts))
TOKENS = st.builds(
    EntityToken,
    domain_id=st.integers(0, 232),
    zid=st.text("0123456789abcdef", min_size=1, max_size=32),
    node_id=st.integers(0, 2**32),
    entity_id=st.integers(0, 2**32),
    kind=st.sampled_from(list(EntityKind)),
    enclave=st.just("/"),
    namespace=st.one_of(st.just("/"), NAME.map(lambda n: "/" + n)),
    node_name=CHUNK,
    topic=NAME.map(lambda n: "/" + n),
    dds_type=st.sampled_from(["std_msgs::msg::dds_::String_", "sensor_msgs::msg::dds_::Joy_"]),
    type_hash=st.text("0123456789abcdef", min_size=64, max_size=64).map(lambda h: "RIHS01_" + h),
    qos=QOS,
)


def _canonical(token: EntityToken) -> EntityToken:
    """Return `token` as parsing its key gives it back: a node token carries no endpoint."""
    if token.kind != EntityKind.NODE:
        return token
    return EntityToken(token.domain_id, token.zid, token.node_id, token.entity_id, token.kind,
                       token.enclave, token.namespace, token.node_name)  # fmt: skip


@FUZZ
@given(token=TOKENS)
def test_tokens_round_trip(token: EntityToken) -> None:
    parsed = EntityToken.parse(token.key())
    assert parsed == _canonical(token)
    assert parsed is not None and parsed.key() == token.key()


@FUZZ
@given(token=TOKENS, data=st.data())
def test_spoiled_tokens_are_none_or_a_token_that_writes_the_same_key(
    token: EntityToken, data: st.DataObject
) -> None:
    key = _spoil(token.key(), data)
    parsed = EntityToken.parse(key)
    if parsed is None:
        return
    # What is accepted is a key rmw_zenoh could have written: parsing loses nothing of it
    # (but the QoS chunk, which keeps only what the graph uses, and what follows it).
    if parsed.kind == EntityKind.NODE:
        assert parsed.key() == key
    else:
        assert parsed.key().split("/")[:12] == key.split("/")[:12]


@FUZZ
@given(key=st.text(max_size=80))
def test_random_text_is_no_token(key: str) -> None:
    parsed = EntityToken.parse(key)
    assert parsed is None or key.startswith(PREFIX + "/")


@pytest.mark.parametrize(
    "spoilt",
    [
        "@ros2_lv/-1/abc/0/0/NN/%/%/talker",  # a negative domain
        "@ros2_lv/+1/abc/0/0/NN/%/%/talker",
        "@ros2_lv/ 1/abc/0/0/NN/%/%/talker",  # int() would strip the space
        "@ros2_lv/1_0/abc/0/0/NN/%/%/talker",  # and read 1_0 as 10
        "@ros2_lv/٣/abc/0/0/NN/%/%/talker",  # and an Arabic-Indic three as 3
        "@ros2_lv/0/abc/0/0/XX/%/%/talker",
        "@ros2_lv/0/abc/0/0/MP/%/%/talker",  # an endpoint without topic, type, hash, QoS
        "@ros2_lv/0/abc/0/0/NN/%/%/",
        "@ros2_lv/0/abc/0/0/NN/%/%",
    ],
)
def test_near_miss_tokens_are_refused(spoilt: str) -> None:
    assert EntityToken.parse(spoilt) is None


@FUZZ
@given(qos=QOS)
def test_qos_chunks_round_trip(qos: QoSProfile) -> None:
    assert QoSProfile.from_token(qos.to_token()) == qos


@FUZZ
@given(text=st.one_of(
    st.text(max_size=40),
    st.lists(st.text("0123456789-,x", max_size=6), min_size=6, max_size=6).map(":".join),
))  # fmt: skip
def test_random_qos_chunks_parse_or_raise_invalid_qos(text: str) -> None:
    try:
        qos = QoSProfile.from_token(text)
    except InvalidQoSError as exc:
        assert repr(text) in str(exc) or "QoS" in str(exc)
        return
    assert qos.depth >= 0


def test_qos_chunk_with_a_depth_python_refuses_to_read() -> None:
    # int() refuses more than 4300 digits with ValueError; that must stay InvalidQoSError.
    with pytest.raises(InvalidQoSError, match="malformed"):
        QoSProfile.from_token(":1:1," + "9" * 5000 + ":,:,:,,")
