"""`ar4sim plot`: numeric fields of one topic of a bag, over time, drawn into a PNG.

The bag is read with rosbags' AnyReader: a rosbag2 directory (MCAP or sqlite3) or a bare `.mcap`
file; types the bag defines itself are read from its own definitions. A field is a path into the
message, `position[0]`, `feedback.positions[2]`, `header.stamp.sec`; a path that ends on an array
of numbers draws each element. The x axis is the receive time, in seconds from the bag's start,
or with `--header-stamp` each message's `header.stamp`, in seconds.
"""

from __future__ import annotations

import argparse
import dataclasses
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ar4sim.cli import _graph
from ar4sim.cli._graph import CommandFailedError, UsageError

if TYPE_CHECKING:
    import numpy as np

_STEP = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[-?\d+\])*)$")
_INDEX = re.compile(r"\[(-?\d+)\]")


@dataclass(frozen=True)
class Step:
    """One part of a field path: a field name and the indices that follow it."""

    name: str
    indices: tuple[int, ...] = ()


@dataclass(frozen=True)
class FieldPath:
    """A parsed field path such as `feedback.positions[2]`."""

    text: str
    steps: tuple[Step, ...]

    @classmethod
    def parse(cls, text: str) -> FieldPath:
        """Return the path `text` names, or raise UsageError saying what a path looks like."""
        steps = []
        for part in text.split("."):
            match = _STEP.fullmatch(part)
            if match is None:
                raise UsageError(
                    f"invalid field '{text}': '{part}' is not a field name with optional [index] "
                    "(paths look like position[0], feedback.positions[2], header.stamp.sec)")
            steps.append(Step(match.group(1),
                              tuple(int(i) for i in _INDEX.findall(match.group(2)))))
        return cls(text, tuple(steps))


def _fields_of(msg: Any) -> list[str]:
    return [f.name for f in dataclasses.fields(msg) if not f.name.startswith("__")]


def _is_message(value: Any) -> bool:
    return dataclasses.is_dataclass(value) and not isinstance(value, type)


def resolve(msg: Any, path: FieldPath) -> Any:
    """Return the value at `path` in `msg`; raise UsageError naming what is valid where it fails.

    An index past an array's end raises IndexError (a later message may be shorter).
    """
    value = msg
    where = msg.__msgtype__
    for step in path.steps:
        if not _is_message(value):
            raise UsageError(f"invalid field '{path.text}': {where} is not a message, it has no "
                             f"field '{step.name}'")
        names = _fields_of(value)
        if step.name not in names:
            raise UsageError(f"invalid field '{path.text}': {where} ({value.__msgtype__}) has no "
                             f"field '{step.name}'; its fields: {', '.join(names)}")
        value = getattr(value, step.name)
        where = f"{where}.{step.name}"
        for index in step.indices:
            if _is_message(value) or isinstance(value, (str, int, float)):
                raise UsageError(f"invalid field '{path.text}': {where} is not an array, it "
                                 f"takes no [{index}]")
            value = value[index]
            where = f"{where}[{index}]"
    return value


def numbers_of(value: Any, path: FieldPath) -> list[float]:
    """Return the number(s) a resolved value holds; raise UsageError for anything else."""
    import numpy as np

    if isinstance(value, (bool, int, float, np.number, np.bool_)):
        return [float(value)]
    if isinstance(value, np.ndarray) and value.dtype.kind in "biuf":
        return [float(v) for v in value.ravel()]
    if isinstance(value, (list, tuple)) and all(
            isinstance(v, (bool, int, float, np.number)) for v in value):
        return [float(v) for v in value]
    if _is_message(value):
        kind = value.__msgtype__
    elif isinstance(value, (list, tuple)) and value:
        first = value[0]
        kind = f"an array of {first.__msgtype__ if _is_message(first) else type(first).__name__}"
    else:
        kind = "an empty array" if isinstance(value, (list, tuple)) else type(value).__name__
    hint = f"; its fields: {', '.join(_fields_of(value))}" if _is_message(value) else ""
    raise UsageError(f"field '{path.text}' is {kind}, not a number or an array of numbers{hint}")


@dataclass
class Series:
    """One line of the plot: its label and its (time s, value) points."""

    label: str
    times_s: list[float] = dataclasses.field(default_factory=list)
    values: list[float] = dataclasses.field(default_factory=list)


def _stamp_s(msg: Any) -> float:
    header = getattr(msg, "header", None)
    if header is None:
        raise UsageError(f"--header-stamp: {msg.__msgtype__} has no header; its fields: "
                         f"{', '.join(_fields_of(msg))}")
    return float(header.stamp.sec) + float(header.stamp.nanosec) * 1e-9


def read_series(bag: Path, topic: str, fields: Sequence[str],
                header_stamp: bool = False) -> tuple[str, list[Series]]:
    """Return the topic's type and one series per number the fields name, over the whole bag.

    A message in which an index is past the array's end leaves a gap in that series.
    """
    from rosbags.highlevel import AnyReader
    from rosbags.highlevel.anyreader import AnyReaderError

    from ar4sim.msgs.store import default_store

    paths = [FieldPath.parse(f) for f in fields]
    if not bag.exists():
        raise UsageError(f"no bag at {bag} (give a rosbag2 directory or an .mcap file)")
    try:
        reader = AnyReader([bag], default_typestore=default_store().rosbags_typestore)
        reader.open()
    except (AnyReaderError, OSError, ValueError) as exc:
        raise CommandFailedError(f"cannot read the bag {bag}: {exc}") from exc
    try:
        connections = [c for c in reader.connections if c.topic == topic]
        if not connections:
            listed = ", ".join(f"{c.topic} ({c.msgtype})" for c in
                               sorted(reader.connections, key=lambda c: c.topic))
            raise UsageError(f"topic '{topic}' is not in {bag}; its topics: {listed or '(none)'}")
        msgtype = connections[0].msgtype
        start_ns = reader.start_time
        series: dict[tuple[int, int], Series] = {}
        count = 0
        for connection, timestamp, raw in reader.messages(connections=connections):
            msg = reader.deserialize(raw, connection.msgtype)
            t_s = _stamp_s(msg) if header_stamp else (timestamp - start_ns) * 1e-9
            for number_of_path, path in enumerate(paths):
                try:
                    numbers = numbers_of(resolve(msg, path), path)
                except IndexError:
                    if count == 0:
                        raise UsageError(f"field '{path.text}': an index is past the end of its "
                                         f"array in the first message") from None
                    continue
                for i, number in enumerate(numbers):
                    label = path.text if len(numbers) == 1 else f"{path.text}[{i}]"
                    line = series.setdefault((number_of_path, i), Series(label))
                    line.times_s.append(t_s)
                    line.values.append(number)
            count += 1
    finally:
        reader.close()
    if count == 0:
        raise CommandFailedError(f"topic '{topic}' of {bag} holds no messages")
    return msgtype, list(series.values())


def draw(series: Sequence[Series], output: Path, title: str, x_label: str) -> None:
    """Write the series as lines into a PNG at `output`."""
    import matplotlib

    matplotlib.use("Agg")  # no display: a file only
    from matplotlib.figure import Figure

    figure = Figure(figsize=(9, 4.5), dpi=100, layout="tight")
    axes = figure.add_subplot()
    for line in series:
        axes.plot(line.times_s, line.values, label=line.label, linewidth=1.2)
    axes.set_title(title)
    axes.set_xlabel(x_label)
    axes.grid(True, alpha=0.3)
    if series:
        axes.legend(loc="best", fontsize="small")
    figure.savefig(output, format="png")


def as_array(line: Series) -> np.ndarray:
    """Return a series as an (N, 2) array of (time s, value), for tools and tests."""
    import numpy as np

    return np.column_stack([line.times_s, line.values])


def default_output(bag: Path, topic: str) -> Path:
    """Return `<bag name>_<topic>.png` in the working directory (`/left/x` → `left_x`)."""
    stem = bag.name[: -len(".mcap")] if bag.name.endswith(".mcap") else bag.name
    return Path(f"{stem}_{topic.strip('/').replace('/', '_') or 'root'}.png")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `plot` verb."""
    parser = sub.add_parser(
        "plot", help="draw numeric fields of a bag's topic over time into a PNG",
        description="Draw numeric fields of one topic of a bag (rosbag2 directory or .mcap) "
                    "over time into a PNG.")
    parser.add_argument("bag", type=Path, metavar="BAG",
                        help="a rosbag2 directory (mcap or sqlite3) or an .mcap file")
    parser.add_argument("-t", "--topic", required=True, help="the topic to plot, e.g. "
                        "/left/joint_states")
    parser.add_argument("-f", "--field", action="append", required=True, metavar="FIELD",
                        dest="fields",
                        help="a field path: position[0], feedback.positions[2], "
                             "header.stamp.sec; an array of numbers draws every element "
                             "(repeat --field for more lines)")
    parser.add_argument("--header-stamp", action="store_true",
                        help="x axis: each message's header.stamp (s) instead of the time "
                             "since the bag's start")
    parser.add_argument("-o", "--output", type=Path, default=None,
                        help="the PNG to write (default: <bag name>_<topic>.png here)")
    parser.add_argument("--title", default=None, help="the plot's title (default: the topic)")
    parser.set_defaults(func=_graph.command(_plot))


def _plot(args: argparse.Namespace) -> int:
    bag: Path = args.bag
    output: Path = args.output or default_output(bag, args.topic)
    if output.suffix.lower() != ".png":
        raise UsageError(f"--output {output}: the plot is written as PNG; name a .png file")
    msgtype, series = read_series(bag, args.topic, args.fields, args.header_stamp)
    x_label = "header.stamp (s)" if args.header_stamp else "time since the bag's start (s)"
    try:
        draw(series, output, args.title or f"{args.topic} ({msgtype})", x_label)
    except OSError as exc:
        raise CommandFailedError(f"cannot write {output}: {exc}") from exc
    points = max(len(s.values) for s in series)
    _graph.print_line(f"wrote {output}: {len(series)} line(s) of {args.topic}, up to {points} "
                      "point(s) each")
    return 0
