"""`ar4sim dataset record | from-bag | replay | validate`: LeRobot v3.0 datasets of one arm.

`record` samples the running system into episodes while someone teleoperates it (keys, the
pad or the viewer start, save and discard them), `from-bag` converts rosbag2 bags, `replay`
drives the arm through a recorded episode and says how closely it followed, and `validate`
checks a dataset as lerobot's loader would. See docs/datasets.md.
"""

from __future__ import annotations

import argparse
import contextlib
import select
import signal
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING

from ar4sim.cli import _graph

if TYPE_CHECKING:
    from ar4sim.recording.dataset.recorder import DatasetRecorder
    from ar4sim.recording.dataset.sources import ArmTopics

READY_WAIT_S = 10.0
KEYS_TEXT = "keys: s start an episode, e stop and save it, d discard it, q quit"


def _add_source_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--arm", choices=("left", "right"), default="left",
                        help="the arm whose joints and commands are recorded (default: left)")
    parser.add_argument("--fps", type=_graph.positive_int, default=30,
                        help="frames per second of simulated time (default: 30)")
    parser.add_argument("--task", required=True,
                        help="what the episodes show, in words (the policy's instruction)")
    parser.add_argument("--cameras", nargs="*", default=[], metavar="[NAME=]TOPIC",
                        help="sensor_msgs/Image topics to record as observation.images.NAME "
                        "(NAME defaults to the topic without /image_raw, e.g. "
                        "/scene_camera/image_raw: scene_camera)")
    parser.add_argument("--robot-type", default="ar4", help="info.json robot_type (default: ar4)")
    parser.add_argument("-o", "--output", required=True, type=Path,
                        help="the dataset directory to create (must not exist or be empty)")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `dataset` verb and its sub-commands."""
    parser = sub.add_parser("dataset", help="record, convert, replay and check LeRobot datasets")
    verbs = parser.add_subparsers(dest="dataset_verb", metavar="COMMAND", required=True)

    record = verbs.add_parser("record", help="record episodes of one arm from the live system",
                              description=f"Record episodes while the arm is teleoperated. "
                              f"{KEYS_TEXT} (in a terminal); pad: D-pad up start, D-pad down "
                              "save, Guide discard; services /dataset_recorder/start_episode, "
                              "stop_episode, discard_episode (std_srvs/srv/Trigger).")
    _add_source_arguments(record)
    record.add_argument("--num-episodes", type=_graph.positive_int, default=None,
                        help="end once this many episodes are saved (default: run until q or "
                        "Ctrl-C)")
    record.set_defaults(func=_graph.command(_record))

    convert = verbs.add_parser("from-bag", help="convert rosbag2 bags, one episode per bag")
    convert.add_argument("bags", nargs="+", type=Path, metavar="BAG", help="rosbag2 directories")
    _add_source_arguments(convert)
    convert.set_defaults(func=_graph.command(_from_bag))

    replay = verbs.add_parser("replay", help="drive the arm through a recorded episode")
    replay.add_argument("dataset", type=Path, metavar="DIR", help="the dataset directory")
    replay.add_argument("--episode", type=_graph.nonnegative_int, required=True,
                        help="the episode index")
    replay.add_argument("--arm", choices=("left", "right"), default="left",
                        help="the arm to drive (default: left)")
    replay.add_argument("--tolerance", type=_graph.positive_float, default=0.01,
                        help="largest joint difference (rad) from the recorded path that still "
                        "passes (default: 0.01)")
    replay.set_defaults(func=_graph.command(_replay))

    check = verbs.add_parser("validate", help="check a dataset with pyarrow and ffprobe")
    check.add_argument("dataset", type=Path, metavar="DIR", help="the dataset directory")
    check.set_defaults(func=_graph.command(_validate))


@contextlib.contextmanager
def _dataset_errors() -> Iterator[None]:
    """Turn a DatasetError into the command's one-line error."""
    from ar4sim.recording.dataset import DatasetError

    try:
        yield
    except DatasetError as exc:
        raise _graph.CommandFailedError(str(exc)) from None


def _topics(args: argparse.Namespace) -> ArmTopics:
    from ar4sim.recording.dataset.sources import ArmTopics, arm_namespace, parse_cameras

    return ArmTopics(arm_namespace(args.arm), parse_cameras(args.cameras))


def _record(args: argparse.Namespace) -> int:
    from ar4sim.graph import MultiThreadedExecutor, Node
    from ar4sim.recording.dataset.recorder import NODE_NAME, DatasetRecorder, RecorderOptions

    with _dataset_errors():
        topics = _topics(args)
        options = RecorderOptions(topics, args.fps, args.task, args.output, args.robot_type,
                                  args.num_episodes)
    with _graph.open_context(needs_store=True) as ctx, _dataset_errors(), _stop_on_sigterm():
        node = Node(ctx, NODE_NAME)
        _graph.print_line(
            f"recording {topics.namespace} at {args.fps} fps into {args.output}; "
            f"services {node.get_fully_qualified_name()}/start_episode, stop_episode, "
            "discard_episode; pad: D-pad up start, D-pad down save, Guide discard"
            + (f"; {KEYS_TEXT}" if sys.stdin.isatty() else ""))
        recorder = DatasetRecorder(node, options, report=_graph.print_line)
        executor = MultiThreadedExecutor(num_threads=3)
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, name="dataset executor", daemon=True)
        spinner.start()
        try:
            if sys.stdin.isatty():
                _keyboard(recorder)
            else:
                while not recorder.done.wait(0.2):
                    pass
        except KeyboardInterrupt:
            pass
        finally:
            executor.shutdown()
            summary = recorder.close()
            _graph.print_line(summary)
        return _graph.EXIT_FAILURE if recorder.errors else _graph.EXIT_OK


@contextlib.contextmanager
def _stop_on_sigterm() -> Iterator[None]:
    """Let SIGTERM end the recording as Ctrl-C does, so the videos are finished either way."""
    def stop(signum: int, frame: FrameType | None) -> None:
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _keyboard(recorder: DatasetRecorder) -> None:
    """Read single keys (no Enter) until q, Ctrl-C, or enough episodes."""
    import termios
    import tty

    fd = sys.stdin.fileno()
    saved = termios.tcgetattr(fd)
    keys = {"s": recorder.start_episode, "e": recorder.stop_episode,
            "d": recorder.discard_episode}
    try:
        tty.setcbreak(fd)
        while not recorder.done.is_set():
            ready, _, _ = select.select([fd], [], [], 0.2)
            if not ready:
                continue
            key = sys.stdin.read(1).lower()
            if key in ("q", ""):
                return
            if key in keys:
                ok, text = keys[key]()
                if not ok:
                    _graph.print_line(text)
    finally:
        termios.tcsetattr(fd, termios.TCSADRAIN, saved)


def _from_bag(args: argparse.Namespace) -> int:
    from ar4sim.recording.dataset.from_bag import convert_bags

    with _dataset_errors():
        topics = _topics(args)
        frames = convert_bags(args.bags, topics, args.fps, args.task, args.output,
                              args.robot_type, report=_graph.print_line)
    _graph.print_line(f"{len(args.bags)} episodes, {frames} frames in {args.output}")
    return _graph.EXIT_OK


def _replay(args: argparse.Namespace) -> int:
    from ar4sim.graph import MultiThreadedExecutor
    from ar4sim.recording.dataset.replay import Replayer, load_episode
    from ar4sim.recording.dataset.sources import ARM_JOINTS, arm_namespace

    with _dataset_errors():
        episode = load_episode(args.dataset, args.episode)
        namespace = arm_namespace(args.arm)
    with _graph.open_context(needs_store=True) as ctx, _dataset_errors():
        node = _graph.cli_node(ctx, "dataset_replay")
        replayer = Replayer(node, namespace)
        executor = MultiThreadedExecutor(num_threads=3)
        executor.add_node(node)
        threading.Thread(target=executor.spin, name="replay executor", daemon=True).start()
        try:
            replayer.wait_ready(READY_WAIT_S)
            _graph.print_line(f"replaying episode {episode.index} ({len(episode.timestamps)} "
                              f"frames, {episode.timestamps[-1]:.2f} s) on {namespace}")
            result = replayer.replay(episode)
        finally:
            executor.shutdown()
    worst = int(result.joint_errors_rad.argmax())
    per_joint = ", ".join(f"{j} {e:.4f}" for j, e in zip(ARM_JOINTS, result.joint_errors_rad,
                                                         strict=True))
    _graph.print_line(f"largest difference from the recorded path: {result.max_error_rad:.4f} "
                      f"rad ({ARM_JOINTS[worst]}); per joint (rad): {per_joint}; gripper "
                      f"{result.gripper_error_m:.4f} m")
    if result.max_error_rad > args.tolerance:
        _graph.print_line(f"FAILED: above the tolerance of {args.tolerance:g} rad")
        return _graph.EXIT_FAILURE
    _graph.print_line(f"within {args.tolerance:g} rad")
    return _graph.EXIT_OK


def _validate(args: argparse.Namespace) -> int:
    from ar4sim.recording.dataset.layout import read_info
    from ar4sim.recording.dataset.validate import problems

    found = problems(args.dataset)
    if found:
        for line in found:
            _graph.print_line(f"problem: {line}")
        _graph.print_line(f"{args.dataset}: {len(found)} problems")
        return _graph.EXIT_FAILURE
    info = read_info(args.dataset)
    cameras = [k for k, f in info["features"].items() if f.get("dtype") == "video"]
    _graph.print_line(f"{args.dataset}: a valid LeRobot v3.0 dataset: "
                      f"{info['total_episodes']} episodes, {info['total_frames']} frames at "
                      f"{info['fps']} fps, {info['total_tasks']} tasks, cameras "
                      f"{', '.join(cameras) or 'none'}")
    return _graph.EXIT_OK
