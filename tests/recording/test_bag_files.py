"""Bags without a graph: the writer's files against independent readers, metadata, QoS, reindex."""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import textwrap
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader

from ar4sim.cli.main import main
from ar4sim.graph.qos import (
    DurabilityPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_latched,
    qos_profile_sensor_data,
)
from ar4sim.msgs.store import default_store
from ar4sim.recording.bag import (
    BagExistsError,
    BagFormatError,
    BagMetadata,
    BagReader,
    BagWriter,
    NeedsReindexError,
    StorageOptions,
    reindex,
)
from ar4sim.recording.bag.qos_yaml import (
    INFINITE,
    load_overrides,
    offer_of,
    parse_profiles,
    publisher_for,
    subscription_for,
)

STORE = default_store()
JS = "sensor_msgs/msg/JointState"
STRING = "std_msgs/msg/String"
URDF = '<?xml version="1.0"?><robot name="r"><link name="base_link"/></robot>'
TOP_KEYS = {
    "version", "storage_identifier", "duration", "starting_time", "message_count",
    "topics_with_message_count", "compression_format", "compression_mode",
    "relative_file_paths", "files", "custom_data", "ros_distro",
}
TOPIC_KEYS = {"name", "type", "serialization_format", "offered_qos_profiles",
              "type_description_hash"}


def joint_state(i: int) -> bytes:
    msg = STORE.new(JS, name=["joint_1", "joint_2"], position=[0.001 * i, -0.002 * i])
    return bytes(STORE.serialize(msg, JS))


def write_bag(path: Path, count: int = 200, options: StorageOptions | None = None) -> BagWriter:
    writer = BagWriter(path, options, store=STORE, custom_data={"who": "test"})
    writer.add_topic("/left/robot_description", STRING, [offer_of(qos_profile_latched)])
    writer.add_topic("/left/joint_states", JS, [offer_of(QoSProfile(depth=10))])
    writer.write("/left/robot_description",
                 bytes(STORE.serialize(STORE.new(STRING, data=URDF), STRING)), 1_000_000_000)
    for i in range(count):
        writer.write("/left/joint_states", joint_state(i), 1_000_000_000 + (i + 1) * 10_000_000,
                     1_000_000_000 + (i + 1) * 10_000_000 - 5)
    writer.close()
    return writer


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("bags") / "demo"
    write_bag(path)
    return path


def test_metadata_yaml_has_every_jazzy_key(bag: Path) -> None:
    data = yaml.safe_load((bag / "metadata.yaml").read_text())
    info = data["rosbag2_bagfile_information"]
    assert set(info) == TOP_KEYS
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    assert info["message_count"] == 201
    assert info["starting_time"] == {"nanoseconds_since_epoch": 1_000_000_000}
    assert info["duration"] == {"nanoseconds": 2_000_000_000}
    assert info["relative_file_paths"] == ["demo_0.mcap"]
    assert info["files"] == [{"path": "demo_0.mcap",
                              "starting_time": {"nanoseconds_since_epoch": 1_000_000_000},
                              "duration": {"nanoseconds": 2_000_000_000}, "message_count": 201}]
    assert info["custom_data"] == {"who": "test"} and info["ros_distro"] == "jazzy"
    assert info["compression_format"] == "" and info["compression_mode"] == ""
    topics = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    assert [t["message_count"] for t in topics.values()] == [1, 200]
    for entry in topics.values():
        meta = entry["topic_metadata"]
        assert set(meta) == TOPIC_KEYS
        assert meta["type_description_hash"] == STORE.type_hash(meta["type"])
        assert meta["type_description_hash"].startswith("RIHS01_")
        (offer,) = meta["offered_qos_profiles"]  # v9: a real sequence of maps, not a string
        assert offer["deadline"] == INFINITE and offer["history"] == "keep_last"
    latched = topics["/left/robot_description"]["topic_metadata"]["offered_qos_profiles"][0]
    assert latched["durability"] == "transient_local" and latched["depth"] == 1
    assert BagMetadata.read(bag).body() == info


def test_mcap_profile_as_rosbag2_writes_it(bag: Path) -> None:
    with open(bag / "demo_0.mcap", "rb") as stream:
        reader = make_reader(stream)
        header, summary = reader.get_header(), reader.get_summary()
        assert summary is not None and header.profile == "ros2"
        schemas = {s.name: s for s in summary.schemas.values()}
        assert {s.encoding for s in schemas.values()} == {"ros2msg"}
        assert schemas[JS].data.decode() == STORE.schema_text(JS)
        for channel in summary.channels.values():
            assert channel.message_encoding == "cdr"
            assert set(channel.metadata) == {"offered_qos_profiles", "topic_type_hash"}
            offers = parse_profiles(channel.metadata["offered_qos_profiles"])
            assert len(offers) == 1
        records = [m for m in reader.iter_metadata() if m.name == "rosbag2"]
        assert len(records) == 2  # at open and at close, as Jazzy's plugin
        last = yaml.safe_load(records[-1].metadata["serialized_metadata"])
        assert last["message_count"] == 201 and "rosbag2_bagfile_information" not in last
        messages = list(reader.iter_messages(log_time_order=False))
    times = [m.log_time for _, _, m in messages]
    assert times == sorted(times) and len(times) == 201
    assert messages[-1][2].publish_time == messages[-1][2].log_time - 5
    assert messages[-1][2].data[:4] == b"\x00\x01\x00\x00"  # little-endian CDR header


def test_rosbags_anyreader_decodes_every_message(bag: Path) -> None:
    with AnyReader([bag], default_typestore=STORE.rosbags_typestore) as reader:
        decoded = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]
        qos = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
    assert len(decoded) == 201
    assert decoded[0].data == URDF
    assert list(decoded[-1].position) == pytest.approx([0.199, -0.398])
    assert qos["/left/robot_description"][0].durability.name == "TRANSIENT_LOCAL"


def test_reader_and_splits(tmp_path: Path) -> None:
    options = StorageOptions(max_bag_duration_ns=500_000_000)
    write_bag(tmp_path / "split", count=200, options=options)
    reader = BagReader(tmp_path / "split")
    files = reader.metadata.relative_file_paths
    assert files == [f"split_{i}.mcap" for i in range(len(files))] and len(files) == 5
    assert sum(f.message_count for f in reader.metadata.files) == 201
    got = list(reader.messages())
    assert len(got) == 201
    assert [m.log_time_ns for m in got] == sorted(m.log_time_ns for m in got)
    assert [m.topic for m in reader.messages(topics=["/left/robot_description"])] == [
        "/left/robot_description"]
    with AnyReader([tmp_path / "split"], default_typestore=STORE.rosbags_typestore) as other:
        assert sum(1 for _ in other.messages()) == 201
    # A later file re-registers every topic, so each file stands alone.
    alone = BagReader(tmp_path / "split" / files[-1]).metadata
    assert {t.name for t in alone.topics} == {"/left/robot_description", "/left/joint_states"}


def test_size_splits(tmp_path: Path) -> None:
    write_bag(tmp_path / "sized", count=700, options=StorageOptions(max_bag_size=20_000))
    reader = BagReader(tmp_path / "sized")
    sizes = [f.stat().st_size for f in reader.files]
    assert len(sizes) >= 3 and max(sizes[:-1]) < 40_000, sizes
    assert sum(1 for _ in reader.messages()) == 701


@pytest.mark.parametrize("plugin", ["MCAP", "SQLITE3"])
def test_reads_bags_rosbags_wrote(tmp_path: Path, plugin: str) -> None:
    from rosbags.interfaces import (
        Qos,
        QosDurability,
        QosHistory,
        QosLiveliness,
        QosReliability,
        QosTime,
    )
    from rosbags.rosbag2 import StoragePlugin, Writer

    forever = QosTime(sec=9223372036, nsec=854775807)
    latched = Qos(QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL,
                  forever, forever, QosLiveliness.AUTOMATIC, forever, False)
    path = tmp_path / "theirs"
    with Writer(path, version=9, storage_plugin=getattr(StoragePlugin, plugin)) as writer:
        conn = writer.add_connection("/robot_description", STRING,
                                     typestore=STORE.rosbags_typestore,
                                     offered_qos_profiles=[latched])
        for i in range(5):
            writer.write(conn, 10**9 * (i + 1),
                         bytes(STORE.serialize(STORE.new(STRING, data=f"u{i}"), STRING)))
    reader = BagReader(path)
    assert reader.metadata.message_count == 5
    assert [STORE.deserialize(m.data, STRING).data for m in reader.messages()] == [
        f"u{i}" for i in range(5)]
    (topic,) = reader.metadata.topics
    assert topic.offered_qos_profiles[0]["durability"] == "transient_local"
    assert publisher_for(topic.offered_qos_profiles)[0].transient_local
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["bag", "info", str(path)]) == 0
    assert "Duration:          4.000s" in out.getvalue()
    assert "Topic: /robot_description | Type: std_msgs/msg/String | Count: 5" in out.getvalue()


def test_existing_directory_is_refused(tmp_path: Path) -> None:
    with pytest.raises(BagExistsError, match="already exists"):
        BagWriter(tmp_path, store=STORE)


_KILLED_WRITER = textwrap.dedent("""
    import os, signal, sys
    from pathlib import Path
    sys.path.insert(0, sys.argv[2])
    from test_bag_files import STORE, JS, joint_state
    from ar4sim.graph.qos import QoSProfile
    from ar4sim.recording.bag import BagWriter
    from ar4sim.recording.bag.qos_yaml import offer_of
    writer = BagWriter(Path(sys.argv[1]), store=STORE)
    writer.add_topic("/js", JS, [offer_of(QoSProfile(depth=10))])
    for i in range(3000):
        writer.write("/js", joint_state(i), 10**9 + i * 1000)
    writer.flush()
    print("flushed", 3000, flush=True)
    for i in range(3000, 3400):  # in the open chunk: not on disk yet
        writer.write("/js", joint_state(i), 10**9 + i * 1000)
    os.kill(os.getpid(), signal.SIGKILL)
""")


def test_reindex_recovers_a_killed_writer(tmp_path: Path) -> None:
    path = tmp_path / "killed"
    done = subprocess.run([sys.executable, "-c", _KILLED_WRITER, str(path),
                           str(Path(__file__).parent)], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == -signal.SIGKILL, done.stderr
    assert "flushed 3000" in done.stdout
    assert not (path / "metadata.yaml").exists()
    with pytest.raises(NeedsReindexError, match="ar4sim bag reindex"):
        BagReader(path)
    with pytest.raises(Exception, match="File end magic|metadata"):
        with AnyReader([path]):
            pass
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["bag", "reindex", str(path)]) == 0
    assert "recovered 3000 messages from 1 file(s), 1 repaired" in out.getvalue()
    reader = BagReader(path)
    assert reader.metadata.message_count == 3000
    assert reader.metadata.topics[0].offered_qos_profiles[0]["depth"] == 10
    with AnyReader([path], default_typestore=STORE.rosbags_typestore) as other:
        positions = [other.deserialize(raw, c.msgtype).position[0]
                     for c, _, raw in other.messages()]
    assert positions == pytest.approx([0.001 * i for i in range(3000)])
    # A second reindex finds complete files and changes nothing.
    before = (path / "killed_0.mcap").read_bytes()
    assert [r.repaired for r in reindex(path)] == [False]
    assert (path / "killed_0.mcap").read_bytes() == before


def test_reindex_of_a_directory_without_storage_files(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("x")
    with pytest.raises(BagFormatError, match=r"<name>_<N>\.mcap.*notes\.txt"):
        reindex(tmp_path)


def test_info_prints_ros2_layout(bag: Path) -> None:
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["bag", "info", str(bag)]) == 0
    lines = out.getvalue().splitlines()
    assert lines[1] == "Files:             demo_0.mcap"
    assert lines[2].startswith("Bag size:          ") and lines[2].endswith("KiB")
    assert lines[3:6] == ["Storage id:        mcap", "ROS Distro:        jazzy",
                          "Duration:          2.000s"]
    assert lines[6].startswith("Start:             ") and lines[6].endswith("(1.000)")
    assert lines[7].endswith("(3.000)") and lines[8] == "Messages:          201"
    assert lines[9] == ("Topic information: Topic: /left/robot_description | Type: "
                        "std_msgs/msg/String | Count: 1 | Serialization Format: cdr")
    assert lines[10] == (" " * 19 + "Topic: /left/joint_states | Type: sensor_msgs/msg/JointState"
                         " | Count: 200 | Serialization Format: cdr")
    # One file of the bag alone reads from its summary.
    single = io.StringIO()
    with redirect_stdout(single):
        assert main(["bag", "info", str(bag / "demo_0.mcap")]) == 0
    assert "Messages:          201" in single.getvalue()


def run_cli(*argv: str) -> tuple[int, str]:
    err = io.StringIO()
    with redirect_stderr(err), redirect_stdout(io.StringIO()):
        code = main(list(argv))
    return code, err.getvalue()


def test_record_refusals_say_why(tmp_path: Path) -> None:
    code, err = run_cli("bag", "record", "-a", "--compression-mode", "message")
    assert code == 2 and "does not support message compression" in err
    assert "--storage-preset-profile zstd_fast" in err
    code, err = run_cli("bag", "record", "-a", "--compression-mode", "file")
    assert code == 2 and "Foxglove cannot open" in err
    code, err = run_cli("bag", "record", "-a", "-o", str(tmp_path))
    assert code == 1 and f"Output folder '{tmp_path}' already exists." in err
    code, err = run_cli("bag", "record")
    assert code == 2 and "-a/--all" in err
    config = tmp_path / "storage.yaml"
    config.write_text("compression: Brotli\n")
    code, err = run_cli("bag", "record", "-a", "--storage-config-file", str(config))
    assert code == 2 and "not one of: None, Lz4, Zstd" in err
    code, err = run_cli("bag", "info", str(tmp_path))
    assert code == 1 and "holds no metadata.yaml" in err


def test_zstd_chunks_from_a_storage_config(tmp_path: Path) -> None:
    write_bag(tmp_path / "z", options=StorageOptions(compression="zstd"))
    with open(tmp_path / "z" / "z_0.mcap", "rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    assert {c.compression for c in summary.chunk_indexes} == {"zstd"}
    assert BagMetadata.read(tmp_path / "z").compression_format == ""  # a storage setting
    assert sum(1 for _ in BagReader(tmp_path / "z").messages()) == 201


def test_qos_forms_and_rules(tmp_path: Path) -> None:
    # v8 and older: a YAML string with rmw's integers.
    old = parse_profiles("- history: 3\n  depth: 0\n  reliability: 1\n  durability: 1\n"
                         "  deadline: {sec: 2147483647, nsec: 4294967295}\n"
                         "  lifespan: {sec: 0, nsec: 0}\n  liveliness: 1\n"
                         "  liveliness_lease_duration: {sec: 0, nsec: 0}\n"
                         "  avoid_ros_namespace_conventions: false\n")
    assert old[0]["history"] == "unknown" and old[0]["durability"] == "transient_local"
    assert old[0]["deadline"] == INFINITE and old[0]["lifespan"] == {"sec": 0, "nsec": 0}
    with pytest.raises(BagFormatError, match="reliability 'sometimes' is not one of"):
        parse_profiles([{"reliability": "sometimes"}])
    latched = subscription_for([qos_profile_latched, qos_profile_latched])
    assert latched.durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert latched.reliability == ReliabilityPolicy.RELIABLE
    mixed = subscription_for([qos_profile_latched, qos_profile_sensor_data])
    assert mixed.durability == DurabilityPolicy.VOLATILE
    assert mixed.reliability == ReliabilityPolicy.BEST_EFFORT
    played, warning = publisher_for([offer_of(qos_profile_latched)])
    assert played.transient_local and played.depth == 10 and warning is None
    played, warning = publisher_for([offer_of(qos_profile_latched),
                                     offer_of(qos_profile_sensor_data)])
    assert not played.transient_local and warning is not None and "different" in warning
    overrides = tmp_path / "qos.yaml"
    overrides.write_text("/tf_static: {durability: transient_local, depth: 1}\n")
    assert load_overrides(overrides)["/tf_static"] == QoSProfile(
        depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    overrides.write_text("/tf_static: {durabilty: transient_local}\n")
    with pytest.raises(BagFormatError, match="unknown QoS key.*durabilty.*valid: history"):
        load_overrides(overrides)


def test_bag_directory_name_default() -> None:
    import datetime

    from ar4sim.cli.bag import default_bag_name

    stamp = datetime.datetime(2024, 3, 5, 7, 8, 9)
    assert default_bag_name(stamp) == "rosbag2_2024_03_05-07_08_09"


def test_unknown_storage_in_metadata(tmp_path: Path) -> None:
    write_bag(tmp_path / "b", count=2)
    text = (tmp_path / "b" / "metadata.yaml").read_text().replace(
        "storage_identifier: mcap", "storage_identifier: parquet")
    (tmp_path / "b" / "metadata.yaml").write_text(text)
    with pytest.raises(BagFormatError, match="storage 'parquet' cannot be read; valid"):
        BagReader(tmp_path / "b")
    os.remove(tmp_path / "b" / "b_0.mcap")
    (tmp_path / "b" / "metadata.yaml").write_text(text.replace("parquet", "mcap"))
    with pytest.raises(BagFormatError, match="storage files missing"):
        BagReader(tmp_path / "b")


def test_sigterm_closes_the_bag_whole(tmp_path: Path) -> None:
    from system.rig import REPO, PrintedLines, graph_env

    bag = tmp_path / "term"
    proc = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "bag", "record", "/nobody/publishes", "-o", str(bag)],
        env=graph_env(), cwd=REPO, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT, text=True)
    printed = PrintedLines(proc, "the recorder")
    try:
        printed.wait_for_line("Recording...", 60)
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(20) == 0, printed.output()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(5)
    printed.join()
    assert "wrote 0 messages on 0 topics" in printed.output()
    metadata = BagMetadata.read(bag)
    assert metadata.message_count == 0 and metadata.relative_file_paths == ["term_0.mcap"]
    with open(bag / "term_0.mcap", "rb") as stream:
        assert make_reader(stream).get_summary() is not None  # footer and summary written
