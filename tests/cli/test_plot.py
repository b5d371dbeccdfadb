"""`ar4sim plot`: fields of a bag written here with rosbags' Writer, drawn into a PNG."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ar4sim.cli.main import main
from ar4sim.cli.plot import read_series
from ar4sim.msgs.store import default_store

JOINT_STATE = "sensor_msgs/msg/JointState"
JTC_STATE = "control_msgs/msg/JointTrajectoryControllerState"
START_NS = 1_700_000_000_000_000_000
PERIOD_NS = 100_000_000  # 10 Hz
COUNT = 30
BLUE = np.array([0x1F, 0x77, 0xB4]) / 255  # matplotlib's first line colour
ORANGE = np.array([0xFF, 0x7F, 0x0E]) / 255  # its second


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A rosbag2 directory (MCAP) of joint states and a trajectory controller's state."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    store = default_store()
    path = tmp_path_factory.mktemp("bags") / "arm"
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        joints = writer.add_connection("/left/joint_states", JOINT_STATE,
                                       typestore=store.rosbags_typestore)
        state = writer.add_connection("/left/joint_trajectory_controller/controller_state",
                                      JTC_STATE, typestore=store.rosbags_typestore)
        for k in range(COUNT):
            t_ns = START_NS + k * PERIOD_NS
            js = store.new(JOINT_STATE, name=["joint_1", "joint_2", "joint_3"],
                           position=np.array([0.1 * k, -0.2 * k, 1.0]))
            js.header.stamp.sec, js.header.stamp.nanosec = 50 + k // 10, (k % 10) * PERIOD_NS
            writer.write(joints, t_ns, store.serialize(js, JOINT_STATE))
            jtc = store.new(JTC_STATE, joint_names=["joint_1", "joint_2", "joint_3"])
            jtc.reference.positions = np.array([0.0, 0.0, 0.5 * k])
            jtc.feedback.positions = np.array([0.0, 0.0, 0.5 * k - 0.25])
            writer.write(state, t_ns + PERIOD_NS // 2, store.serialize(jtc, JTC_STATE))
    return path


def test_series_hold_the_bag_values_against_time_from_its_start(bag: Path) -> None:
    msgtype, series = read_series(bag, "/left/joint_trajectory_controller/controller_state",
                                  ["feedback.positions[2]", "reference.positions"])
    assert msgtype == JTC_STATE
    assert [s.label for s in series] == ["feedback.positions[2]", "reference.positions[0]",
                                         "reference.positions[1]", "reference.positions[2]"]
    feedback = series[0]
    # The bag starts with the first joint state, half a period before the first controller state.
    assert feedback.times_s == pytest.approx([0.05 + 0.1 * k for k in range(COUNT)])
    assert feedback.values == pytest.approx([0.5 * k - 0.25 for k in range(COUNT)])
    assert series[3].values == pytest.approx([0.5 * k for k in range(COUNT)])


def test_header_stamp_axis_and_bare_mcap_file(bag: Path) -> None:
    mcap = next(bag.glob("*.mcap"))
    _, series = read_series(mcap, "/left/joint_states", ["position[-2]"], header_stamp=True)
    (line,) = series
    assert line.times_s[:3] == pytest.approx([50.0, 50.1, 50.2])
    assert line.times_s[-1] == pytest.approx(52.9)
    assert line.values == pytest.approx([-0.2 * k for k in range(COUNT)])


def test_cli_writes_a_png_with_the_lines(bag: Path, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    import matplotlib.image

    out = tmp_path / "joints.png"
    code = main(["plot", str(bag), "--topic", "/left/joint_states", "--field", "position[0]",
                 "--field", "position[1]", "-o", str(out)])
    assert code == 0, capsys.readouterr().err
    assert f"wrote {out}: 2 line(s) of /left/joint_states, up to 30 point(s)" in (
        capsys.readouterr().out)
    pixels = matplotlib.image.imread(out)[..., :3]
    assert pixels.shape == (450, 900, 3)

    def drawn(colour: np.ndarray) -> int:
        return int((np.abs(pixels - colour).max(axis=-1) < 0.05).sum())

    assert drawn(BLUE) > 500 and drawn(ORANGE) > 500  # both lines, not just the legend


@pytest.mark.parametrize(("arguments", "complaint"), [
    (["--topic", "/left/joint_state", "--field", "position[0]"],
     "topic '/left/joint_state' is not in {bag}; its topics: "
     "/left/joint_states (sensor_msgs/msg/JointState), /left/joint_trajectory_controller/"
     "controller_state (control_msgs/msg/JointTrajectoryControllerState)"),
    (["--topic", "/left/joint_states", "--field", "header.stamp.secs"],
     "invalid field 'header.stamp.secs': sensor_msgs/msg/JointState.header.stamp "
     "(builtin_interfaces/msg/Time) has no field 'secs'; its fields: sec, nanosec"),
    (["--topic", "/left/joint_states", "--field", "name"],
     "field 'name' is an array of str, not a number or an array of numbers"),
    (["--topic", "/left/joint_states", "--field", "position[7]"],
     "field 'position[7]': an index is past the end of its array in the first message"),
    (["--topic", "/left/joint_states", "--field", "position[0"],
     "invalid field 'position[0': 'position[0' is not a field name with optional [index]"),
    (["--topic", "/left/joint_states", "--field", "position", "-o", "x.jpg"],
     "--output x.jpg: the plot is written as PNG; name a .png file"),
    (["--topic", "/left/joint_trajectory_controller/controller_state", "--field", "feedback",
      "--header-stamp"], "field 'feedback' is trajectory_msgs/msg/JointTrajectoryPoint, not a "
                         "number or an array of numbers; its fields: positions, velocities"),
])
def test_bad_topic_or_field_names_what_is_valid(
    bag: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], arguments: list[str],
    complaint: str
) -> None:
    code = main(["plot", str(bag), *arguments])
    assert code == 2
    assert complaint.format(bag=bag) in capsys.readouterr().err
    assert not list(tmp_path.glob("*.png"))


def test_a_missing_or_broken_bag_is_said_so(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plot", str(tmp_path / "none"), "-t", "/a", "-f", "x"]) == 2
    assert "no bag at" in capsys.readouterr().err
    broken = tmp_path / "broken.mcap"
    broken.write_bytes(b"not an mcap file")
    assert main(["plot", str(broken), "-t", "/a", "-f", "x"]) == 1
    assert f"cannot read the bag {broken}" in capsys.readouterr().err
