"""What the graph verbs share: joining the graph, bounded waits, names, and message text.

The verbs (`topic`, `service`, `action`, `node`, `param`, `interface`) print what ros2cli prints.
Their errors are `CliError`s, each with the exit code the command ends with; `command` turns one
into a single `error: …` line on stderr instead of a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import difflib
import functools
import io
import math
import os
import re
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any, TextIO, TypeVar

if TYPE_CHECKING:
    from ar4sim.graph import Context, Node
    from ar4sim.msgs.store import TypeStore

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130

DEFAULT_TRUNCATE_LENGTH = 128
"""Strings and arrays longer than this are cut in printed messages, as ros2 does."""

DEFAULT_SPIN_TIME_S = 0.5
"""How long a listing waits for discovery (ros2 without its daemon waits the same)."""

DISCOVERY_WAIT_S = 4 * DEFAULT_SPIN_TIME_S
"""How long discovery may take on a loaded machine (`discover`'s bound): a command that cannot
go on without a name waits this long for it by default, and a longer wait says what it waits for
once this has passed."""

_POLL_S = 0.02

T = TypeVar("T")


class CliError(Exception):
    """A command failed in a way the user can act on; `exit_code` is what the command returns."""

    exit_code = EXIT_FAILURE


class UsageError(CliError):
    """The command line was wrong: an unknown type, malformed YAML values, a bad name."""

    exit_code = EXIT_USAGE


class WaitTimeoutError(CliError):
    """What the command waited for did not appear within its --timeout."""


class CommandFailedError(CliError):
    """The graph answered, but not with what the command needed (no such node, a failed call)."""


def command(
    body: Callable[[argparse.Namespace], int], *, interrupted: int = EXIT_INTERRUPTED
) -> Callable[[argparse.Namespace], int]:
    """Return `body` wrapped so that errors print one line and Ctrl-C ends with `interrupted`."""

    @functools.wraps(body)
    def run(args: argparse.Namespace) -> int:
        try:
            return body(args)
        except CliError as exc:
            _print_error(str(exc))
            return exc.exit_code
        except KeyboardInterrupt:
            return interrupted
        except (BrokenPipeError, StdoutClosedError):
            return stdout_closed()
        except Exception as exc:
            code = _layer_error_code(exc)
            if code is None:
                raise
            _print_error(str(exc))
            return code

    return run


class StdoutClosedError(BaseException):
    """Standard output's reader went away (`| head`): the command ends, quietly.

    A BaseException, as KeyboardInterrupt is: an executor keeps going after a callback's
    Exception, and an echo callback that went on writing would print one traceback per message.
    """


class ClosedPipeGuard(io.TextIOBase):
    """Standard output that raises StdoutClosedError where the stream raises BrokenPipeError."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream

    def write(self, text: str) -> int:
        """Write `text` to the stream."""
        try:
            return self.stream.write(text)
        except BrokenPipeError as exc:
            raise StdoutClosedError from exc

    def flush(self) -> None:
        """Flush the stream."""
        try:
            self.stream.flush()
        except BrokenPipeError as exc:
            raise StdoutClosedError from exc

    def fileno(self) -> int:
        """Return the stream's file descriptor."""
        return self.stream.fileno()

    def isatty(self) -> bool:
        """Return whether the stream is a terminal."""
        return self.stream.isatty()

    def writable(self) -> bool:
        """Return True: standard output is written."""
        return True

    @property
    def encoding(self) -> str:  # type: ignore[override]
        """Return the stream's encoding."""
        return self.stream.encoding


@contextlib.contextmanager
def guarded_stdout() -> Iterator[None]:
    """Route `sys.stdout` through a ClosedPipeGuard while the block runs (every verb's output)."""
    if isinstance(sys.stdout, ClosedPipeGuard):
        yield
        return
    original = sys.stdout
    sys.stdout = ClosedPipeGuard(original)  # type: ignore[assignment]
    try:
        yield
    finally:
        sys.stdout = original


def stdout_closed() -> int:
    """Stop writing to a standard output whose reader went away; return the exit code (0).

    ros2 has no handling of its own (the error ends it with a traceback); a command whose
    output was cut short by `| head` did what was asked, so it ends quietly with 0, and what is
    still buffered, or printed later, goes to the null device instead of raising again.
    """
    stream = sys.stdout.stream if isinstance(sys.stdout, ClosedPipeGuard) else sys.stdout
    try:
        fd = stream.fileno()
    except (OSError, ValueError):
        return EXIT_OK  # not a real file (a test's capture): nothing to silence
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
    finally:
        os.close(devnull)
    return EXIT_OK


def _layer_error_code(exc: Exception) -> int | None:
    """Return the exit code for an error of the graph or messages layer, None for any other.

    Their messages already say what was wrong; a bad name or value given on the command line
    can surface as one of them (a node name for `-n`, a parameter value of a file).
    """
    graph_errors = sys.modules.get("ar4sim.graph.errors")
    if graph_errors is not None and isinstance(exc, graph_errors.GraphError):
        names = sys.modules.get("ar4sim.graph.names")
        usage = names is not None and isinstance(exc, names.InvalidNameError)
        return EXIT_USAGE if usage else EXIT_FAILURE
    msgs_errors = sys.modules.get("ar4sim.msgs.errors")
    if msgs_errors is not None and isinstance(exc, msgs_errors.MessageError):
        return EXIT_FAILURE
    return None


def _print_error(text: str) -> None:
    sys.stdout.flush()
    print(f"error: {text}", file=sys.stderr, flush=True)


def print_line(text: str = "", end: str = "\n") -> None:
    """Print `text` and flush, so that a pipe or a test reading our stdout sees it at once."""
    print(text, end=end, flush=True)


# ------------------------------------------------------------------------- arguments


def _number(text: str, kind: type[float] | type[int], ok: Callable[[Any], bool], want: str) -> Any:
    try:
        value = kind(text)
    except ValueError:
        value = None
    if value is None or not ok(value):
        raise argparse.ArgumentTypeError(f"expected {want}, got '{text}'")
    return value


def positive_float(text: str) -> float:
    """Return `text` as a finite float > 0 (an argparse type)."""
    value: float = _number(text, float, lambda v: 0.0 < v < math.inf, "a number > 0")
    return value


def positive_int(text: str) -> int:
    """Return `text` as an int > 0 (an argparse type)."""
    value: int = _number(text, int, lambda v: v > 0, "a whole number > 0")
    return value


def nonnegative_int(text: str) -> int:
    """Return `text` as an int >= 0 (an argparse type)."""
    value: int = _number(text, int, lambda v: v >= 0, "a whole number >= 0")
    return value


def add_timeout_argument(
    parser: argparse.ArgumentParser,
    what: str,
    default: float | None = None,
    shown: str | None = None,
) -> None:
    """Add `--timeout S`: how long to wait for `what` before failing (None: forever).

    `shown` replaces the help's "(default: …)" where the command reads None its own way.
    """
    if shown is None:
        shown = "wait forever" if default is None else f"default: {default:g}"
    parser.add_argument(
        "--timeout",
        metavar="S",
        type=positive_float,
        default=default,
        help=f"seconds to wait for {what} before giving up with an error ({shown})",
    )


def add_spin_time_argument(parser: argparse.ArgumentParser) -> None:
    """Add `--spin-time S`: how long a listing waits for discovery."""
    parser.add_argument(
        "--spin-time",
        "--timeout",
        dest="spin_time",
        metavar="S",
        type=positive_float,
        default=DEFAULT_SPIN_TIME_S,
        help="seconds to wait for the graph to be discovered (default: %(default)s)",
    )


def add_verb_parsers(
    parser: argparse.ArgumentParser, dest: str
) -> argparse._SubParsersAction[argparse.ArgumentParser]:
    """Return the sub-verb parsers of `parser`, with help printed when no sub-verb is given."""
    sub = parser.add_subparsers(dest=dest, metavar="VERB")

    def missing(_: argparse.Namespace) -> int:
        parser.print_help(sys.stderr)
        return EXIT_USAGE

    parser.set_defaults(func=missing)
    return sub


def add_values_argument(parser: argparse.ArgumentParser, dest: str, example: str) -> None:
    """Add the YAML VALUES positional (default '{}') and `--stdin`, which reads them instead."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        dest, nargs="?", default="{}", help=f"values as YAML (e.g. '{example}'; default: {{}})"
    )
    group.add_argument("--stdin", action="store_true", help="read the values from stdin")


def values_text(args: argparse.Namespace, dest: str) -> str:
    """Return the YAML values the command line gave: the positional, or all of stdin."""
    if args.stdin:
        return sys.stdin.read()
    text: str = getattr(args, dest)
    return text


# ----------------------------------------------------------------------------- graph


@contextlib.contextmanager
def open_context(*, needs_store: bool = False) -> Iterator[Context]:
    """Yield a graph Context joined to the router this host runs (ROS_DOMAIN_ID, AR4SIM_ROUTER).

    A command is a visitor: it holds the meeting point only while nobody else does, and never
    takes it over from a process that left. A command that will publish, subscribe or call says
    `needs_store`: the message store then loads while the session opens. One that only reads
    the graph (`list`, `info`, `type`) does not pay for it.
    """
    from ar4sim.graph import Context, GraphError

    if needs_store:
        _warm_message_store()
    try:
        ctx = Context(visitor=True)
    except GraphError as exc:
        raise CommandFailedError(f"cannot join the graph: {exc}") from exc
    try:
        yield ctx
    finally:
        ctx.close()


def _warm_message_store() -> None:
    """Start loading the message store (numpy, rosbags, the cached definitions) in a thread.

    Opening the session and asking the graph who is there mostly waits on the network with the
    interpreter lock free; a command needs the store right after, and a short one such as
    `topic echo /clock --once` spends a third of its time loading it. A thread that is still
    importing when the command gets there makes it wait for that import, not start another.
    """

    def load() -> None:
        try:
            message_store()
        except Exception:  # noqa: BLE001 - the command's own call reports it
            pass

    threading.Thread(target=load, name="message store", daemon=True).start()


def cli_node(ctx: Context, role: str, name: str | None = None) -> Node:
    """Return the node a command acts through: hidden (`_ar4sim_<role>_<pid>`), no parameters.

    As ros2cli names its own nodes: a leading '_' keeps it out of `node list`, the process id
    keeps two commands apart.
    """
    from ar4sim.graph import Node

    return Node(ctx, name or f"_ar4sim_{role}_{os.getpid()}", start_parameter_services=False)


class WaitNotice:
    """One stderr line saying what a command waits for, once the wait outlasts discovery.

    Said only after `after_s`, so that a wait that discovery ends at once prints nothing; said
    once, so that a long wait is not a stream of lines.
    """

    def __init__(
        self,
        text: str,
        timeout_s: float | None = None,
        after_s: float = DISCOVERY_WAIT_S,
        note: str = "",
    ) -> None:
        bound = "" if timeout_s is None else f" (up to {timeout_s:g} s)"
        self.text = f"{text}{bound}..." + (f" ({note})" if note else "")
        self._due_s = time.monotonic() + after_s
        self.said = False

    def still_waiting(self) -> None:
        """Print the line if it is due and was not printed yet."""
        if not self.said and time.monotonic() >= self._due_s:
            self.said = True
            sys.stdout.flush()
            print(self.text, file=sys.stderr, flush=True)


def wait_until(
    found: Callable[[], T | None],
    timeout_s: float | None,
    what: str,
    poll_s: float = _POLL_S,
    notice: str | None = None,
    note: str = "",
) -> T:
    """Return the first non-None `found()`; raise WaitTimeoutError naming `what` after timeout_s.

    With `notice`, a wait that outlasts discovery says so once on stderr, with `note` after it
    (see WaitNotice).
    """
    deadline = None if timeout_s is None else time.monotonic() + timeout_s
    waiting = None if notice is None else WaitNotice(notice, timeout_s, note=note)
    while True:
        value = found()
        if value is not None:
            return value
        if deadline is not None and time.monotonic() >= deadline:
            raise WaitTimeoutError(f"no {what} appeared within {float(timeout_s or 0.0)} s")
        if waiting is not None:
            waiting.still_waiting()
        time.sleep(poll_s)


def wait_for_name(
    found: Callable[[], T | None],
    known: Callable[[], Iterable[str]],
    kind: str,
    name: str,
    timeout_s: float | None,
    hint: str,
    unknown: str | None = None,
) -> T:
    """Return `found()` once the graph shows `kind` `name`; else raise CommandFailedError.

    The error is `unknown` (default: "unknown <kind> '<name>'"), the known names closest to
    `name`, and `hint` (which command lists them); a wait that outlasts discovery says once on
    stderr what it waits for.
    """
    what = f"{kind} {name}"
    # The graph is read when the Context opens: a typo's close matches are known at once.
    note = closest_text(name, known())
    try:
        return wait_until(
            found, timeout_s, what, notice=f"waiting for {what} to appear", note=note
        )
    except WaitTimeoutError:
        text = unknown_name_text(unknown or f"unknown {kind} '{name}'", name, known(), hint)
        raise CommandFailedError(text) from None


def close_names(name: str, known: Iterable[str]) -> list[str]:
    """Return the names of `known` closest to `name` (at most three), hidden ones only for one."""
    candidates = [k for k in known if k != name and (is_hidden(name) or not is_hidden(k))]
    return difflib.get_close_matches(name, candidates, n=3, cutoff=0.6)


def closest_text(name: str, known: Iterable[str]) -> str:
    """Return "closest known: a, b" for the names of `known` close to `name`, or ''.

    '' too where `name` is itself known: a name the graph has is no typo.
    """
    known = list(known)
    close = [] if name in known else close_names(name, known)
    return f"closest known: {', '.join(close)}" if close else ""


def unknown_name_text(unknown: str, name: str, known: Iterable[str], hint: str) -> str:
    """Return the error line for a name the graph lacks: what, the closest known names, a hint."""
    close = closest_text(name, known)
    return f"{unknown}{'; ' + close if close else ''} ({hint})"


def discover(ctx: Context, spin_time_s: float) -> None:
    """Wait until the graph shows what the domain holds, for at least `spin_time_s`.

    It also waits (up to four times as long) until every token a liveliness query finds has
    reached the graph, so that on a loaded machine, where discovery is slow, a listing is not
    made of half a graph.
    """
    from ar4sim.graph.liveliness import EntityToken

    floor = time.monotonic() + spin_time_s
    deadline = time.monotonic() + 4 * spin_time_s
    wanted: set[tuple[str, int, int, str]] = set()
    try:
        replies = ctx.session.liveliness().get(ctx.graph.key_expr, timeout=4 * spin_time_s)
        for reply in replies:
            sample = reply.ok
            token = EntityToken.parse(str(sample.key_expr)) if sample is not None else None
            if token is not None:
                wanted.add((token.zid, token.node_id, token.entity_id, token.kind.value))
    except Exception:  # noqa: BLE001 - the query only shortens the wait; the floor still holds
        wanted = set()

    def seen() -> bool:
        return wanted <= {(t.zid, t.node_id, t.entity_id, t.kind.value) for t in ctx.graph.tokens()}

    while time.monotonic() < deadline and (time.monotonic() < floor or not seen()):
        time.sleep(_POLL_S)


def settle(spin_time_s: float, ready: Callable[[], bool | None] | None = None) -> None:
    """Give discovery `spin_time_s` to fill the graph, returning early once `ready()` holds."""
    deadline = time.monotonic() + spin_time_s
    while time.monotonic() < deadline:
        if ready is not None and ready():
            return
        time.sleep(_POLL_S)


# ----------------------------------------------------------------------------- names

_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def absolute_name(name: str, kind: str = "topic") -> str:
    """Return `name` made absolute (the command's node sits in `/`), or raise UsageError."""
    full = name if name.startswith("/") else "/" + name
    tokens = full[1:].split("/")
    if full == "/" or not all(_TOKEN.match(token) for token in tokens):
        raise UsageError(
            f"invalid {kind} name '{name}': a name is '/'-separated tokens of letters, digits and"
            " '_' that do not start with a digit (e.g. '/left/joint_states')"
        )
    return full


def is_hidden(name: str) -> bool:
    """Return True where a token of `name` starts with '_' (hidden, as ROS 2 defines it)."""
    return any(token.startswith("_") for token in name.split("/"))


def node_full_name(namespace: str, name: str) -> str:
    """Return '/ns/name' from a namespace and a node name."""
    return namespace.rstrip("/") + "/" + name


# -------------------------------------------------------------------------- messages


def message_store() -> TypeStore:
    """Return the store of every interface ar4sim knows."""
    from ar4sim.msgs.store import default_store

    return default_store()


def _article(noun: str) -> str:
    return "an" if noun[0] in "aeiou" else "a"


def unknown_type_text(exc: Exception, noun: str, kind: str) -> str:
    """Return the error line for an unknown type: the name, the closest known ones, a hint."""
    name = getattr(exc, "name", "?")
    close: tuple[str, ...] = getattr(exc, "suggestions", ())
    found = f"; closest known: {', '.join(close)}" if close else ""
    return (
        f"unknown {noun} type '{name}'{found} (`ar4sim interface list` shows the known types;"
        f" {_article(noun)} {noun} type is written pkg/{kind}/Name)"
    )


def resolve_type(store: TypeStore, name: str, kind: str) -> str:
    """Return the full name of interface `name` of `kind` (msg|srv|action), or raise UsageError."""
    from ar4sim.msgs.errors import UnknownTypeError

    noun = {"msg": "message", "srv": "service", "action": "action"}[kind]
    parts = name.split("/")
    # `pkg/Name` means the kind the command needs, as ros2 reads it.
    full = f"{parts[0]}/{kind}/{parts[1]}" if len(parts) == 2 and all(parts) else name
    try:
        resolved = store.resolve_name(full)
        found = store.kind(resolved)
    except UnknownTypeError as exc:
        raise UsageError(unknown_type_text(exc, noun, kind)) from None
    if found != kind or resolved not in store.names(kind):
        raise UsageError(
            f"'{name}' is not {_article(noun)} {noun} type (`ar4sim interface list` shows the"
            f" known types; {_article(noun)} {noun} type is written pkg/{kind}/Name)"
        )
    return resolved


def parse_values(text: str, what: str) -> dict[str, Any]:
    """Return the YAML mapping `text` (VALUES, GOAL…), or raise UsageError saying what is wrong."""
    import yaml

    try:
        loaded = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise UsageError(
            f'{what} is not valid YAML{where}: {problem}; expected a mapping such as "{{data: hi}}"'
        ) from exc
    if loaded is None:
        return {}
    if not isinstance(loaded, dict):
        raise UsageError(
            f'{what} must be a YAML mapping of field names to values (e.g. "{{data: hi}}"),'
            f" got {type(loaded).__name__} {text!r}"
        )
    return loaded


def fill(store: TypeStore, type_name: str, values: dict[str, Any], what: str) -> Any:
    """Return a `type_name` message filled from `values`, or raise UsageError naming the field."""
    from ar4sim.msgs.errors import MessageError
    from ar4sim.msgs.yaml import fill_message

    try:
        return fill_message(store, type_name, values)
    except MessageError as exc:
        raise UsageError(f"{what} does not fit {type_name}: {exc}") from exc


def message_fields(msg: Any) -> list[tuple[str, Any]]:
    """Return the (name, value) pairs of a message, in definition order."""
    import dataclasses

    return [
        (field.name, getattr(msg, field.name))
        for field in dataclasses.fields(msg)
        if field.name != "__msgtype__"
    ]


def _is_message(value: object) -> bool:
    return hasattr(value, "__msgtype__")


def to_plain(value: Any, truncate_length: int | None = None) -> Any:
    """Return a field value as plain YAML-able data, cut as ros2 echo cuts strings and arrays."""
    import numpy as np
    import yaml

    if _is_message(value):
        return yaml.safe_load(message_to_yaml(value, truncate_length))
    if isinstance(value, bytes):
        value = list(value)
    if isinstance(value, str):
        if truncate_length is not None and len(value) > truncate_length:
            return value[:truncate_length] + "..."
        return value
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, list | tuple):
        if truncate_length is not None and len(value) > truncate_length:
            return [to_plain(item, truncate_length) for item in value[:truncate_length]] + ["..."]
        return [to_plain(item, truncate_length) for item in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def dump_yaml(data: Any) -> str:
    """Return `data` as block YAML with keys in their given order, as ros2 prints messages."""
    import yaml

    return yaml.safe_dump(
        data, allow_unicode=True, width=sys.maxsize, default_flow_style=False, sort_keys=False
    )


def message_to_yaml(
    value: Any,
    truncate_length: int | None = None,
    *,
    no_arr: bool = False,
    no_str: bool = False,
    flow_style: bool = False,
) -> str:
    """Return a message (or one field's value) as the YAML text ros2 echo prints.

    `no_arr`/`no_str` replace a message's arrays/strings by a summary; `flow_style` writes
    `{a: 1}` collections; a value that is not a message gets only the cutting.
    """
    if _is_message(value):
        from ar4sim.msgs.yaml import to_yaml

        return to_yaml(
            value,
            truncate_length=truncate_length,
            no_arr=no_arr,
            no_str=no_str,
            flow_style=flow_style,
        )
    return dump_yaml(to_plain(value, truncate_length))


def message_to_csv(value: Any, truncate_length: int | None = None) -> str:
    """Return a message (or a value) as the comma-separated line `ros2 topic echo --csv` prints.

    Every field, nested ones flattened in order; arrays give one value per element, cut
    after `truncate_length` elements with '...'.
    """
    import numpy as np

    if _is_message(value):
        return ",".join(message_to_csv(item, truncate_length) for _, item in message_fields(value))
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, list | tuple):
        cut = truncate_length is not None and len(value) > truncate_length
        items = [message_to_csv(item, truncate_length) for item in value[:truncate_length]]
        return ",".join([*items, "..."] if cut else items)
    return str(to_plain(value, truncate_length))


def message_repr(value: Any) -> str:
    """Return `value` written as rclpy writes a message: `std_msgs.msg.String(data='hi')`."""
    import numpy as np

    if _is_message(value):
        # The repr of the rosidl-style class is the one ros2 prints (constants are no fields).
        from ar4sim.rclpy.rosidl import from_store, interface_class

        try:
            return repr(from_store(interface_class(value.__msgtype__), value))
        except (LookupError, TypeError):
            pass  # a type of another store: written out field by field below
        type_name = value.__msgtype__.replace("/", ".")
        inner = ", ".join(f"{name}={message_repr(item)}" for name, item in message_fields(value))
        return f"{type_name}({inner})"
    if isinstance(value, np.ndarray):
        return repr(value.tolist())
    if isinstance(value, list | tuple):
        return "[" + ", ".join(message_repr(item) for item in value) + "]"
    if isinstance(value, np.generic):
        return repr(value.item())
    return repr(value)


def select_field(msg: Any, path: Sequence[str], spec: str) -> Any:
    """Return the field of `msg` at dotted `path`, or raise UsageError listing the valid names."""
    value = msg
    for depth, name in enumerate(path):
        if not _is_message(value):
            raise UsageError(
                f"invalid field '{spec}': '{'.'.join(path[:depth])}' is not a message, it has no"
                f" field '{name}'"
            )
        names = [field for field, _ in message_fields(value)]
        if name not in names:
            raise UsageError(
                f"invalid field '{spec}': {value.__msgtype__} has no field '{name}'; its fields:"
                f" {', '.join(names)}"
            )
        value = getattr(value, name)
    return value
