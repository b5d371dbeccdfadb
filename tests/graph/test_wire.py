"""The wire contract with rmw_zenoh: keys, tokens, QoS strings, attachment, CDR header."""

import struct
import time

import pytest

from ar4sim.graph import Context, Node, QoSProfile
from ar4sim.graph.attachment import ATTACHMENT_SIZE, Attachment, encode
from ar4sim.graph.errors import InvalidQoSError
from ar4sim.graph.keyexpr import data_key
from ar4sim.graph.liveliness import EntityKind, EntityToken
from ar4sim.graph.qos import (
    QoSPresetProfiles,
    qos_profile_latched,
    qos_profile_sensor_data,
    qos_profile_system_default,
)

STRING_HASH = "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
ZID = "aac3178e146ba6f1fc6e6a4085e77f21"


def test_data_key_matches_rmw_zenoh() -> None:
    assert (
        data_key(0, "/chatter", "std_msgs::msg::dds_::String_", STRING_HASH)
        == f"0/chatter/std_msgs::msg::dds_::String_/{STRING_HASH}"
    )
    assert data_key(3, "/robot1/chatter/", "T_", "H").startswith("3/robot1/chatter/T_")


@pytest.mark.parametrize(
    ("qos", "text"),
    [
        (QoSProfile(depth=10), "::,10:,:,:,,"),
        (QoSProfile(depth=7), "::,7:,:,:,,"),
        (qos_profile_sensor_data, "2::,5:,:,:,,"),
        (qos_profile_latched, ":1:,1:,:,:,,"),
        (qos_profile_system_default, "::,:,:,:,,"),
    ],
)
def test_qos_token_strings(qos: QoSProfile, text: str) -> None:
    assert qos.to_token() == text
    assert QoSProfile.from_token(text) == qos.resolved()


def test_bad_qos_is_a_clear_error() -> None:
    with pytest.raises(InvalidQoSError, match="depth must be an integer >= 0"):
        QoSProfile(depth=-1)
    with pytest.raises(InvalidQoSError, match="reliability 9 is not one of"):
        QoSProfile(reliability=9)  # type: ignore[arg-type]
    with pytest.raises(InvalidQoSError, match="expected 6"):
        QoSProfile.from_token("::,10")
    with pytest.raises(InvalidQoSError, match="valid: system_default, sensor_data"):
        QoSPresetProfiles.get_from_short_key("fast")
    assert QoSPresetProfiles.get_from_short_key("sensor_data") == qos_profile_sensor_data


def test_tokens_match_rmw_zenoh_examples() -> None:
    node = EntityToken(0, ZID, 0, 0, EntityKind.NODE, "/", "/", "listener")
    assert node.key() == f"@ros2_lv/0/{ZID}/0/0/NN/%/%/listener"
    sub = EntityToken(
        0, ZID, 0, 10, EntityKind.SUBSCRIPTION, "/", "/", "listener",
        "/chatter", "std_msgs::msg::dds_::String_", STRING_HASH, QoSProfile(depth=10),
    )  # fmt: skip
    assert sub.key() == (
        f"@ros2_lv/0/{ZID}/0/10/MS/%/%/listener/%chatter/std_msgs::msg::dds_::String_/"
        f"{STRING_HASH}/::,10:,:,:,,"
    )
    parsed = EntityToken.parse(sub.key())
    assert parsed == sub
    assert parsed.type_name == "std_msgs/msg/String" and parsed.node_fqn == "/listener"
    namespaced = EntityToken(
        2, ZID, 1, 4, EntityKind.PUBLISHER, "/", "/left", "rsp",
        "/left/robot_description", "std_msgs::msg::dds_::String_", STRING_HASH,
        qos_profile_latched,
    )  # fmt: skip
    assert "/MP/%/%left/rsp/%left%robot_description/" in namespaced.key()
    assert EntityToken.parse(namespaced.key()) == namespaced


@pytest.mark.parametrize(
    "key",
    [
        "@ros2_lv/0/zid/0/0/NN/%/%",  # too few chunks
        "@ros2_lv/0/zid/0/1/MP/%/%/node",  # endpoint without topic, type, hash, qos
        "@ros2_lv/0/zid/x/0/NN/%/%/node",  # node id not a number
        "@ros2_lv/0/zid/0/0/XX/%/%/node",  # unknown kind
        "@ros2_lv/0/zid/0/0/NN/%//node",  # empty chunk
    ],
)
def test_malformed_tokens_are_refused(key: str) -> None:
    assert EntityToken.parse(key) is None


def test_attachment_layout() -> None:
    gid = bytes(range(16))
    wire = Attachment(5, 1_700_000_000_123_456_789, gid).encode()
    assert len(wire) == ATTACHMENT_SIZE == 33
    assert wire[:16] == struct.pack("<qq", 5, 1_700_000_000_123_456_789)
    assert wire[16] == 0x10 and wire[17:] == gid
    assert Attachment.decode(wire) == Attachment(5, 1_700_000_000_123_456_789, gid)
    assert Attachment.decode(wire[:-1]) is None
    assert Attachment.decode(encode(1, gid)).sequence_number == 1


def test_samples_on_the_wire_carry_cdr_and_attachment(ctx: Context) -> None:
    """A raw Zenoh subscriber in a second session sees what a ROS node would receive."""
    node = Node(ctx, "wire_talker")
    pub = node.create_publisher("std_msgs/msg/String", "/wire", 10)
    samples: list = []
    other = Context(router_endpoint=ctx.settings.router_endpoint)  # a second "process"
    try:
        spy = other.session.declare_subscriber(pub.key, samples.append)
        deadline = time.monotonic() + 3
        while not pub._remote_matched and time.monotonic() < deadline:
            time.sleep(0.01)
        for _ in range(2):
            pub.publish(ctx.store.new("std_msgs/msg/String", data="hi"))
        while len(samples) < 2 and time.monotonic() < deadline:
            time.sleep(0.01)
        spy.undeclare()
    finally:
        other.close()
    assert len(samples) == 2
    assert samples[0].payload.to_bytes() == bytes.fromhex("0001000003000000686900")
    metas = [Attachment.decode(s.attachment.to_bytes()) for s in samples]
    assert [m.sequence_number for m in metas] == [1, 2]
    assert metas[0].source_gid == pub.gid
