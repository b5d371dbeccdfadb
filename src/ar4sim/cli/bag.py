"""`ar4sim bag`: record, play, info and reindex rosbag2 bags (MCAP storage), as `ros2 bag` does."""

from __future__ import annotations

import argparse
import datetime
import re
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ar4sim.cli import _graph
from ar4sim.cli._graph import EXIT_OK, CommandFailedError, UsageError, command, print_line

if TYPE_CHECKING:
    from ar4sim.recording.bag.writer import StorageOptions

PRESETS = ("none", "fastwrite", "zstd_fast", "zstd_small")
COMPRESSION_MODES = ("none", "file", "message")
# McapWriterOptions keys Jazzy's --storage-config-file takes; those not acted on are accepted.
CONFIG_KEYS = (
    "noChunkCRC", "noAttachmentCRC", "enableDataCRC", "noSummaryCRC", "noChunking",
    "noMessageIndex", "noSummary", "chunkSize", "compression", "compressionLevel",
    "forceCompression", "noRepeatedSchemas", "noRepeatedChannels", "noMetadataIndex",
    "noChunkIndex", "noStatistics", "noSummaryOffsets",
)
_COMPRESSION_REFUSED = (
    "--compression-mode {mode} is refused with MCAP storage: {why}. Compress inside the MCAP "
    "file instead, which every reader (ros2 bag, Foxglove, the mcap tools) opens: "
    "--storage-preset-profile zstd_fast, or --storage-config-file with 'compression: Zstd'"
)
_WHY = {
    "message": "rosbag2's MCAP plugin does not support message compression",
    "file": "it would write .mcap.zstd files that Foxglove cannot open and that playback must "
            "decompress whole first",
}


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `bag` verb and its sub-verbs."""
    parser = sub.add_parser("bag", help="record, play and inspect rosbag2 bags (MCAP)")
    verbs = _graph.add_verb_parsers(parser, "bag_verb")

    record = verbs.add_parser("record", help="record topics of the graph into a bag")
    record.add_argument("topics_positional", nargs="*", metavar="TOPIC",
                        help="topics to record")
    record.add_argument("--topics", nargs="+", default=[], metavar="TOPIC",
                        help="topics to record (as the positional ones)")
    record.add_argument("-a", "--all", "--all-topics", dest="all", action="store_true",
                        help="record every topic, including ones that appear later")
    record.add_argument("-e", "--regex", help="record the topics this regular expression finds")
    record.add_argument("-x", "--exclude-regex", help="leave out topics this expression finds "
                        "(with -a or -e)")
    record.add_argument("--exclude-topics", nargs="+", default=[], metavar="TOPIC",
                        help="leave out these topics (with -a or -e)")
    record.add_argument("--include-hidden-topics", action="store_true",
                        help="also record hidden topics (a name part starting with '_')")
    record.add_argument("-o", "--output", help="the bag directory to create "
                        "(default: rosbag2_YYYY_MM_DD-HH_MM_SS)")
    record.add_argument("-s", "--storage", default="mcap", help="storage id (only mcap)")
    record.add_argument("-d", "--max-bag-duration", type=float, default=0.0, metavar="S",
                        help="seconds after which a new file starts (0: never)")
    record.add_argument("-b", "--max-bag-size", type=int, default=0, metavar="BYTES",
                        help="bytes after which a new file starts (0: never)")
    record.add_argument("--compression-mode", choices=COMPRESSION_MODES, default="none",
                        help="none only: file and message compression are refused with MCAP")
    record.add_argument("--compression-format", default="",
                        help="with --compression-mode (refused); use chunk compression instead")
    record.add_argument("--storage-preset-profile", choices=PRESETS, default="none",
                        help="fastwrite (no chunks), zstd_fast or zstd_small (zstd chunks)")
    record.add_argument("--storage-config-file", type=Path, metavar="FILE",
                        help="YAML of mcap writer options (compression, chunkSize, noChunking)")
    record.add_argument("--use-sim-time", action="store_true",
                        help="stamp messages with /clock; nothing is written before the first")
    record.add_argument("--qos-profile-overrides-path", type=Path, metavar="FILE",
                        help="YAML of topic: QoS profile to subscribe with")
    record.add_argument("-p", "--polling-interval", type=_graph.positive_int, default=100,
                        metavar="MS", help="milliseconds between looks for new topics (100)")
    record.add_argument("--custom-data", nargs="+", default=[], metavar="KEY=VALUE",
                        help="strings stored in metadata.yaml's custom_data")
    record.add_argument("--node-name", default="rosbag2_recorder",
                        help="name of the recorder's node")
    record.set_defaults(func=command(_record, interrupted=EXIT_OK))

    play = verbs.add_parser("play", help="publish a bag's messages on the graph")
    play.add_argument("bag", type=Path, help="the bag directory (or one .mcap file)")
    play.add_argument("-r", "--rate", type=_graph.positive_float, default=1.0,
                      help="rate to play at (default 1.0)")
    play.add_argument("--clock", type=_graph.positive_float, nargs="?", const=40.0,
                      default=None, metavar="HZ",
                      help="publish /clock at HZ (40 when no value) from the bag's time; a "
                           "recorded /clock is then not played")
    play.add_argument("-l", "--loop", action="store_true", help="play again from the start")
    play.add_argument("--topics", nargs="+", default=None, metavar="TOPIC",
                      help="play only these topics")
    play.add_argument("-x", "--exclude-regex", help="do not play topics this expression finds")
    play.add_argument("--start-offset", type=float, default=0.0, metavar="S",
                      help="start this many seconds into the bag")
    play.add_argument("-d", "--delay", type=float, default=0.0, metavar="S",
                      help="wait this long before playing")
    play.add_argument("--qos-profile-overrides-path", type=Path, metavar="FILE",
                      help="YAML of topic: QoS profile to publish with")
    play.add_argument("-s", "--storage", default=None, help="storage id (read from the bag)")
    play.add_argument("--node-name", default="rosbag2_player", help="name of the player's node")
    play.set_defaults(func=command(_play, interrupted=EXIT_OK))

    info = verbs.add_parser("info", help="print what a bag holds")
    info.add_argument("bag", type=Path, help="the bag directory (or one .mcap file)")
    info.add_argument("-s", "--storage", default=None, help="storage id (read from the bag)")
    info.set_defaults(func=command(_info))

    reindex = verbs.add_parser("reindex", help="rebuild metadata.yaml, repairing unfinished files")
    reindex.add_argument("bag", type=Path, help="the bag directory")
    reindex.add_argument("-s", "--storage", default="mcap", help="storage id (only mcap)")
    reindex.set_defaults(func=command(_reindex))


@contextmanager
def _bag_errors() -> Iterator[None]:
    """Turn the recording layer's errors into one `error:` line and exit code 1."""
    from ar4sim.recording.bag.errors import BagError

    try:
        yield
    except BagError as exc:
        raise CommandFailedError(str(exc)) from exc


@contextmanager
def _stop_on_signals() -> Iterator[threading.Event]:
    """Yield an event that Ctrl-C (SIGINT) or SIGTERM sets; restore the handlers afterwards."""
    stop = threading.Event()
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    for sig in previous:
        signal.signal(sig, lambda *_: stop.set())
    try:
        yield stop
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


# ---------------------------------------------------------------------------------- record


def _storage_options(args: argparse.Namespace) -> StorageOptions:
    from ar4sim.recording.bag.writer import StorageOptions

    if args.storage != "mcap":
        raise UsageError(f"storage '{args.storage}' is not written here; valid: mcap")
    if args.compression_mode != "none":
        raise UsageError(_COMPRESSION_REFUSED.format(mode=args.compression_mode,
                                                     why=_WHY[args.compression_mode]))
    if args.compression_format:
        raise UsageError(_COMPRESSION_REFUSED.format(
            mode="(via --compression-format)", why="file and message compression are"
            " refused (see --compression-mode)"))
    if args.max_bag_size < 0 or args.max_bag_duration < 0:
        raise UsageError("--max-bag-size and --max-bag-duration must be >= 0 (0: no split)")
    presets: dict[str, dict[str, Any]] = {
        "fastwrite": {"chunked": False},
        "zstd_fast": {"compression": "zstd"},
        "zstd_small": {"compression": "zstd", "chunk_size": 4 * 1024 * 1024},
    }
    fields = dict(presets.get(args.storage_preset_profile, {}))
    if args.storage_config_file is not None:
        fields.update(_storage_config(args.storage_config_file))
    return StorageOptions(max_bag_size=args.max_bag_size,
                          max_bag_duration_ns=int(args.max_bag_duration * 1e9), **fields)


def _storage_config(path: Path) -> dict[str, Any]:
    """Return the StorageOptions fields a `--storage-config-file` sets (it overlays the preset)."""
    import yaml

    try:
        data = yaml.safe_load(path.read_text()) or {}
    except OSError as exc:
        raise UsageError(f"cannot read storage config {path}: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        raise UsageError(f"storage config {path} is not YAML: {exc}") from exc
    if not isinstance(data, dict):
        raise UsageError(f"storage config {path}: expected a map of mcap writer options")
    unknown = sorted(str(k) for k in data if k not in CONFIG_KEYS)
    if unknown:
        raise UsageError(f"storage config {path}: unknown option(s) {', '.join(unknown)}; "
                         f"valid: {', '.join(CONFIG_KEYS)}")
    fields: dict[str, Any] = {}
    if "compression" in data:
        names = {"none": "none", "lz4": "lz4", "zstd": "zstd"}
        value = str(data["compression"]).lower()
        if value not in names:
            raise UsageError(f"storage config {path}: compression '{data['compression']}' is "
                             "not one of: None, Lz4, Zstd")
        fields["compression"] = names[value]
    if "chunkSize" in data:
        size = data["chunkSize"]
        if isinstance(size, bool) or not isinstance(size, int) or size <= 0:
            raise UsageError(f"storage config {path}: chunkSize must be bytes > 0, got {size!r}")
        fields["chunk_size"] = size
    if data.get("noChunking"):
        fields["chunked"] = False
    return fields


def _selection(args: argparse.Namespace) -> Any:
    from ar4sim.recording.bag.recorder import Selection

    topics = tuple(_graph.absolute_name(t) for t in [*args.topics_positional, *args.topics])
    if not (args.all or args.regex or topics):
        raise UsageError("no topics given: name topics, or use -a/--all or -e/--regex")
    if (args.exclude_regex or args.exclude_topics) and not (args.all or args.regex):
        raise UsageError("--exclude-regex and --exclude-topics need -a/--all or -e/--regex")

    def compiled(text: str | None, option: str) -> re.Pattern[str] | None:
        if text is None:
            return None
        try:
            return re.compile(text)
        except re.error as exc:
            raise UsageError(f"{option} '{text}' is not a regular expression: {exc}") from exc

    return Selection(
        topics=topics,
        all_topics=args.all,
        regex=compiled(args.regex, "--regex"),
        exclude_regex=compiled(args.exclude_regex, "--exclude-regex"),
        exclude_topics=frozenset(_graph.absolute_name(t) for t in args.exclude_topics),
        include_hidden=args.include_hidden_topics,
    )


def _custom_data(items: list[str]) -> dict[str, str]:
    data = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise UsageError(f"--custom-data '{item}' is not KEY=VALUE")
        data[key] = value
    return data


def default_bag_name(now: datetime.datetime | None = None) -> str:
    """Return ros2's default bag directory name, `rosbag2_YYYY_MM_DD-HH_MM_SS` (local time)."""
    return (now or datetime.datetime.now()).strftime("rosbag2_%Y_%m_%d-%H_%M_%S")


def _record(args: argparse.Namespace) -> int:
    from ar4sim.graph.logger import add_console_handler
    from ar4sim.recording.bag.qos_yaml import load_overrides
    from ar4sim.recording.bag.recorder import Recorder
    from ar4sim.recording.bag.writer import BagWriter

    selection = _selection(args)
    options = _storage_options(args)
    custom = _custom_data(args.custom_data)
    output = Path(args.output or default_bag_name())
    with _bag_errors():
        overrides = (load_overrides(args.qos_profile_overrides_path)
                     if args.qos_profile_overrides_path else {})
        if output.exists():
            # ros2's words; checked before joining the graph, so nothing is started for it.
            raise CommandFailedError(f"Output folder '{output}' already exists.")
        add_console_handler()  # the recorder's lines, as ros2 bag record prints them
        with _graph.open_context(needs_store=True) as ctx, _stop_on_signals() as stop:
            writer = BagWriter(output, options, store=ctx.store, custom_data=custom)
            recorder = Recorder(ctx, writer, selection, qos_overrides=overrides,
                                use_sim_time=args.use_sim_time,
                                poll_s=args.polling_interval / 1000.0, node_name=args.node_name)
            try:
                recorder.start()
                while not stop.wait(0.2) and recorder.error is None:
                    pass
            finally:
                metadata = recorder.stop()
            if recorder.error is not None:
                raise CommandFailedError(f"the bag {output} stopped: {recorder.error}")
    print_line(f"wrote {metadata.message_count} messages on {len(metadata.topics)} topics to "
               f"{output} ({', '.join(metadata.relative_file_paths)})")
    if recorder.dropped:
        print_line(f"warning: {recorder.dropped} messages were dropped: the writer fell behind")
    return EXIT_OK


# ------------------------------------------------------------------------------------ play


def _play(args: argparse.Namespace) -> int:
    from ar4sim.graph.logger import add_console_handler
    from ar4sim.recording.bag.player import Player, PlayOptions
    from ar4sim.recording.bag.qos_yaml import load_overrides
    from ar4sim.recording.bag.reader import BagReader

    exclude = None
    if args.exclude_regex:
        try:
            exclude = re.compile(args.exclude_regex)
        except re.error as exc:
            raise UsageError(f"--exclude-regex is not a regular expression: {exc}") from exc
    add_console_handler()  # the player's lines, as ros2 bag play prints them
    with _bag_errors():
        reader = BagReader(args.bag)
        options = PlayOptions(
            rate=args.rate, clock_hz=args.clock, loop=args.loop,
            topics=None if args.topics is None else tuple(
                _graph.absolute_name(t) for t in args.topics),
            exclude_regex=exclude, start_offset_s=args.start_offset, delay_s=args.delay,
        )
        overrides = (load_overrides(args.qos_profile_overrides_path)
                     if args.qos_profile_overrides_path else {})
        if args.topics is not None:
            missing = sorted(set(options.topics or ()) - {t.name for t in reader.metadata.topics})
            if missing:
                raise UsageError(f"topics not in the bag: {', '.join(missing)}; it holds: "
                                 + ", ".join(t.name for t in reader.metadata.topics))
        with _graph.open_context(needs_store=True) as ctx, _stop_on_signals() as stop:
            player = Player(ctx, reader, options, qos_overrides=overrides,
                            node_name=args.node_name)
            try:
                sent = player.run(stop)
            finally:
                player.close()
    print_line(f"played {sent} messages on {len(player.topics)} topics")
    return EXIT_OK


# ------------------------------------------------------------------------------------ info


def _format_size(size: int) -> str:
    """Return a byte count as ros2 bag info prints it (`25.3 KiB`, `512 B`)."""
    value, units = float(size), ("B", "KiB", "MiB", "GiB", "TiB")
    index = 0
    while value >= 1024 and index < len(units) - 1:
        value /= 1024
        index += 1
    return f"{value:.0f} {units[index]}" if index == 0 else f"{value:.1f} {units[index]}"


def _format_time(ns: int) -> str:
    """Return `Mon dd YYYY HH:MM:SS.mmm (seconds.mmm)` in local time, as ros2 bag info."""
    seconds, millis = divmod(ns // 1_000_000, 1000)
    try:
        when = datetime.datetime.fromtimestamp(seconds)
    except (OverflowError, OSError, ValueError):
        return f"({seconds}.{millis:03d})"  # a bag without messages: rosbag2's time_point::max
    return f"{when.strftime('%b %e %Y %H:%M:%S')}.{millis:03d} ({seconds}.{millis:03d})"


def info_text(reader: Any) -> str:
    """Return the text `ros2 bag info` prints for an opened bag."""
    meta = reader.metadata
    indent = " " * 19
    start, duration = meta.starting_time_ns, meta.duration_ns
    seconds, millis = divmod(duration // 1_000_000, 1000)
    lines = [""]
    files = meta.relative_file_paths or [f.name for f in reader.files]
    lines.append("Files:             " + (files[0] if files else ""))
    lines += [indent + name for name in files[1:]]
    lines += [
        f"Bag size:          {_format_size(reader.size_bytes)}",
        f"Storage id:        {meta.storage_identifier}",
        f"ROS Distro:        {meta.ros_distro or 'unknown'}",
        f"Duration:          {seconds}.{millis:03d}s",
        f"Start:             {_format_time(start)}",
        f"End:               {_format_time(start + duration)}",
        f"Messages:          {meta.message_count}",
    ]
    topics = [
        f"Topic: {t.name} | Type: {t.type} | Count: {t.message_count} | "
        f"Serialization Format: {t.serialization_format}"
        for t in meta.topics
    ]
    lines.append("Topic information: " + (topics[0] if topics else ""))
    lines += [indent + text for text in topics[1:]]
    lines += ["Service:           0", "Service information: "]
    return "\n".join(lines)


def _info(args: argparse.Namespace) -> int:
    from ar4sim.recording.bag.reader import BagReader

    with _bag_errors():
        print_line(info_text(BagReader(args.bag)))
    return EXIT_OK


# --------------------------------------------------------------------------------- reindex


def _reindex(args: argparse.Namespace) -> int:
    from ar4sim.recording.bag.reindex import reindex

    if args.storage != "mcap":
        raise UsageError(f"storage '{args.storage}' cannot be reindexed here; valid: mcap")
    with _bag_errors():
        reports = reindex(args.bag)
    for report in reports:
        how = "repaired" if report.repaired else "complete"
        print_line(f"{report.path.name}: {report.message_count} messages ({how})")
    total = sum(r.message_count for r in reports)
    repaired = sum(r.repaired for r in reports)
    print_line(f"reindexed {args.bag}: recovered {total} messages from {len(reports)} file(s), "
               f"{repaired} repaired; wrote {args.bag / 'metadata.yaml'}")
    return EXIT_OK
