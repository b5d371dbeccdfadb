"""`ar4sim bag` on the running dual-arm system: record a trajectory, kill a recorder, play it back.

One system for the module. The recording is played into a fresh graph with no world, where the
web viewer and a node of the test must get the robot description (transient local, from the bag)
and the arm's moving transforms.
"""

from __future__ import annotations

import io
import re
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import redirect_stdout
from pathlib import Path
from typing import Any

import pytest
from rosbags.highlevel import AnyReader

from ar4sim.cli.main import main
from ar4sim.recording.bag import BagReader, NeedsReindexError
from nodes.moveit_rig import GraphPeer
from system.rig import (
    ARM_JOINTS,
    FJT,
    LEFT_GOAL,
    LEFT_GOAL_POSITIONS,
    REPO,
    PrintedLines,
    System,
    _free_port,
    graph_env,
    positions,
    start_system,
)

LATE_TOPIC = "/bag_test/late"
TOPIC_LINE = re.compile(r"Topic: (\S+) \| Type: (\S+) \| Count: (\d+) \| Serialization Format: cdr")


@pytest.fixture(scope="module")
def system() -> Iterator[System]:
    running = start_system(["annin_ar4_multi_arm", "gazebo.launch.py"])
    try:
        yield running
    finally:
        running.close()


def ar4sim(env: dict[str, str], *args: str, cwd: Path = REPO) -> tuple[subprocess.Popen[str],
                                                                       PrintedLines]:
    proc = subprocess.Popen([sys.executable, "-m", "ar4sim", *args], env=env, cwd=cwd,
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    return proc, PrintedLines(proc, f"`ar4sim {' '.join(args)}`")


def end(proc: subprocess.Popen[str]) -> None:
    if proc.poll() is None:
        proc.kill()
        proc.wait(5)


@pytest.fixture(scope="module")
def recorded(system: System, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """`bag record -a -o run1`, a trajectory goal, Ctrl-C: the bag of the requirement."""
    bag = tmp_path_factory.mktemp("rec") / "run1"
    proc, printed = ar4sim(system.env, "bag", "record", "-a", "-o", str(bag))
    try:
        printed.wait_for_line("Recording...", 30)
        # Beside the goal, a topic that appears only now: -a finds it by polling the graph
        # (the publisher waits until the recorder subscribed, then sends 10).
        for result in system.cli_many([
            ["action", "send_goal", "/left/joint_trajectory_controller/follow_joint_trajectory",
             FJT, LEFT_GOAL],
            ["topic", "pub", LATE_TOPIC, "std_msgs/msg/String", "{data: late}", "-r", "20",
             "-t", "10", "--timeout", "20"],
        ], timeout_s=40):
            result.ok()
        proc.send_signal(signal.SIGINT)
        assert proc.wait(30) == 0, printed.output()
        printed.join()
        assert "wrote " in printed.output()
    finally:
        end(proc)
    return bag


def test_info_lists_every_topic_with_counts(system: System, recorded: Path) -> None:
    info = system.cli("bag", "info", str(recorded)).ok().stdout
    counts = {m.group(1): (m.group(2), int(m.group(3))) for m in TOPIC_LINE.finditer(info)}
    published = {line.split()[1] for line in
                 system.cli("topic", "list", "-v").ok().stdout.split("Subscribed topics:")[0]
                 .splitlines() if line.startswith(" * ")}
    assert published and published <= set(counts), info
    for topic in ("/clock", "/left/joint_states", "/left/tf", "/right/joint_states"):
        assert counts[topic][1] > 10, info
    assert counts["/left/robot_description"] == ("std_msgs/msg/String", 1)
    assert counts[LATE_TOPIC] == ("std_msgs/msg/String", 10)
    assert counts["/left/tf_static"][1] >= 1
    assert f"Messages:          {sum(c for _, c in counts.values())}" in info


def test_bag_passes_an_independent_reader(system: System, recorded: Path) -> None:
    from ar4sim.msgs.store import default_store

    store = default_store()
    last_left: Any = None
    with AnyReader([recorded], default_typestore=store.rosbags_typestore) as reader:
        qos = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
        total, decoded = reader.message_count, 0
        for connection, _, raw in reader.messages():
            msg = reader.deserialize(raw, connection.msgtype)
            decoded += 1
            if connection.topic == "/left/joint_states":
                last_left = msg
    assert decoded == total > 0
    assert [q.durability.name for q in qos["/left/robot_description"]] == ["TRANSIENT_LOCAL"]
    assert [q.durability.name for q in qos["/left/joint_states"]] == ["VOLATILE"]
    state = {"name": list(last_left.name), "position": list(last_left.position)}
    assert positions(state, ARM_JOINTS) == pytest.approx(LEFT_GOAL_POSITIONS, abs=0.02)
    # publish_time is when the system sent each message (its attachment's stamp), log_time when
    # the recorder got it: a little later, never long after on one machine.
    lags = [(m.log_time_ns - m.publish_time_ns) / 1e9 for m in BagReader(recorded).messages()]
    assert lags and min(lags) > -0.01 and sorted(lags)[len(lags) // 2] < 0.5
    assert len(set(lags)) > 1  # two times read per message, not one written twice


def test_killed_recorder_is_reindexed(system: System, tmp_path: Path) -> None:
    bag = tmp_path / "killed"
    proc, printed = ar4sim(system.env, "bag", "record", "/left/joint_states", "/clock",
                           "-o", str(bag))
    try:
        printed.wait_for_line("Recording...", 30)
        time.sleep(2.5)
        killed_ns = time.time_ns()
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
    finally:
        end(proc)
    assert not (bag / "metadata.yaml").exists()
    with pytest.raises(NeedsReindexError, match="ar4sim bag reindex"):
        BagReader(bag)
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["bag", "reindex", str(bag)]) == 0
    found = re.search(r"recovered (\d+) messages", out.getvalue())
    assert found, out.getvalue()
    recovered = int(found.group(1))
    with AnyReader([bag]) as reader:
        stamps = [stamp for _, stamp, _ in reader.messages()]
    assert len(stamps) == recovered > 100
    # The writer flushes every 0.5 s: what came more than that (and a loaded machine's delay)
    # before the kill is on disk.
    assert stamps[-1] > killed_ns - 2_000_000_000, (stamps[-1], killed_ns)


def test_play_into_a_fresh_graph_feeds_the_viewer(recorded: Path) -> None:
    env = graph_env()
    viewer, viewer_out = ar4sim(env, "run", "rviz2", "rviz2", "--port", str(_free_port()))
    player: subprocess.Popen[str] | None = None
    try:
        # Both at once: the description goes out at the bag's start, and whether the viewer
        # is there by then or joins later, transient local must bring it.
        player, player_out = ar4sim(env, "bag", "play", str(recorded), "--clock", "-r", "2")
        player_out.wait_for_line("Playing ", 40)
        time.sleep(0.3)  # the peer below joins after the description went out
        peer = GraphPeer(env, "bag_test_peer")
        from ar4sim.graph.qos import qos_profile_latched

        got: dict[str, list[Any]] = {"description": [], "tf": [], "clock": []}
        lock = threading.Lock()

        def keep(key: str, msg: Any) -> None:
            with lock:
                got[key].append((time.monotonic(), msg))

        peer.node.create_subscription("std_msgs/msg/String", "/left/robot_description",
                                      lambda m: keep("description", m), qos_profile_latched)
        peer.node.create_subscription("tf2_msgs/msg/TFMessage", "/left/tf",
                                      lambda m: keep("tf", m), 100)
        peer.node.create_subscription("rosgraph_msgs/msg/Clock", "/clock",
                                      lambda m: keep("clock", m), 100)
        peer.spin()
        viewer_out.wait_for_line("drawing robot 'mk3' of /left", 30)
        assert player.wait(60) == 0, player_out.output()
        player_out.join()
        assert re.search(r"played \d+ messages on \d+ topics", player_out.output())
        peer.executor.shutdown()
        peer.context.close()
    finally:
        for proc in (player, viewer):
            if proc is not None and proc.poll() is None:
                proc.send_signal(signal.SIGINT)
                try:
                    proc.wait(10)
                except subprocess.TimeoutExpired:
                    end(proc)
    assert got["description"] and "joint_1" in got["description"][0][1].data
    # The arm moves in what was played: some link's rotation changes along the recording.
    rotations: dict[str, list[tuple[float, ...]]] = {}
    for _, msg in got["tf"]:
        for t in msg.transforms:
            r = t.transform.rotation
            rotations.setdefault(t.child_frame_id, []).append((r.x, r.y, r.z, r.w))
    moved = [frame for frame, rs in rotations.items()
             if max(abs(a - b) for a, b in zip(rs[0], rs[-1], strict=True)) > 0.05]
    assert moved, sorted(rotations)
    # /clock is the player's, at 40 Hz, not the recorded one (hundreds a second).
    stamps = [m.clock.sec + m.clock.nanosec * 1e-9 for _, m in got["clock"]]
    wall = got["clock"][-1][0] - got["clock"][0][0]
    assert stamps == sorted(stamps) and 15 < len(stamps) / wall < 60
