"""`ar4sim topic`: list, info, type, find, echo, pub and hz, with the output of `ros2 topic`."""

from __future__ import annotations

import argparse
import functools
import math
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ar4sim.cli import _graph
from ar4sim.cli._graph import (
    EXIT_OK,
    CommandFailedError,
    UsageError,
    WaitTimeoutError,
    command,
    print_line,
)

if TYPE_CHECKING:
    from ar4sim.graph import Context, QoSProfile
    from ar4sim.graph.introspection import Endpoint

_ROUTE_GRACE_S = 0.2
"""Pause between seeing the subscriptions `pub -w` waits for and the first message."""

DEFAULT_WINDOW_SIZE = 10000
"""Messages `hz` averages over, as ros2 (and rostopic before it) does."""

# The presets of ar4sim.graph.qos, named here so that building the parser imports no graph code.
QOS_PROFILES = (
    "system_default",
    "sensor_data",
    "services_default",
    "parameter_events",
    "action_status_default",
    "default",
)
QOS_RELIABILITY = ("reliable", "best_effort", "system_default")
QOS_DURABILITY = ("volatile", "transient_local", "system_default")
QOS_HISTORY = ("keep_last", "keep_all", "system_default")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `topic` verb and its sub-verbs."""
    parser = sub.add_parser("topic", help="inspect and use topics (as `ros2 topic`)")
    verbs = _graph.add_verb_parsers(parser, "topic_verb")

    p = verbs.add_parser("list", help="print the topics of the graph")
    p.add_argument("-t", "--show-types", action="store_true", help="also print each topic's type")
    p.add_argument("-c", "--count-topics", action="store_true", help="print only how many")
    p.add_argument("--include-hidden-topics", action="store_true", help="list hidden topics too")
    p.add_argument("-v", "--verbose", action="store_true", help="print publisher/subscriber counts")
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_list))

    p = verbs.add_parser("info", help="print a topic's type and its endpoints")
    p.add_argument("topic_name", help="topic name (e.g. '/chatter')")
    p.add_argument(
        "-v", "--verbose", action="store_true", help="print each endpoint's node, GID and QoS"
    )
    _graph.add_timeout_argument(p, "the topic", default=_graph.DEFAULT_SPIN_TIME_S)
    p.set_defaults(func=command(_info))

    p = verbs.add_parser("type", help="print a topic's type")
    p.add_argument("topic_name", help="topic name (e.g. '/chatter')")
    _graph.add_timeout_argument(p, "the topic", default=_graph.DEFAULT_SPIN_TIME_S)
    p.set_defaults(func=command(_type))

    p = verbs.add_parser("find", help="print the topics of a message type")
    p.add_argument("topic_type", help="message type (e.g. 'sensor_msgs/msg/JointState')")
    p.add_argument("-c", "--count-topics", action="store_true", help="print only how many")
    p.add_argument("--include-hidden-topics", action="store_true", help="find hidden topics too")
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_find))

    p = verbs.add_parser("echo", help="print the messages of a topic as YAML")
    p.add_argument("topic_name", help="topic name (e.g. '/chatter')")
    p.add_argument(
        "message_type", nargs="?", help="message type (default: the type the graph shows)"
    )
    _add_qos_arguments(p, "subscribe", "sensor_data")
    p.add_argument("--once", action="store_true", help="print the first message, then exit")
    p.add_argument("--field", help="print only this field; '.' selects sub-fields (a.b.c)")
    p.add_argument(
        "-f", "--full-length", action="store_true", help="print strings and arrays uncut"
    )
    p.add_argument(
        "-l",
        "--truncate-length",
        type=_graph.nonnegative_int,
        default=_graph.DEFAULT_TRUNCATE_LENGTH,
        help="cut strings and arrays after this many items (default: %(default)s)",
    )
    p.add_argument("--no-arr", action="store_true", help="print arrays as a summary")
    p.add_argument("--no-str", action="store_true", help="print strings as a summary")
    p.add_argument("--flow-style", action="store_true", help="print collections as {a: 1}")
    p.add_argument(
        "--csv",
        action="store_true",
        help="print one line of comma-separated values per message",
    )
    p.add_argument(
        "--filter",
        dest="filter_expr",
        metavar="EXPR",
        help="print only messages for which this Python expression of m (the message) is true",
    )
    _graph.add_timeout_argument(p, "a message (with messages flowing: how long to echo)")
    p.set_defaults(func=command(_echo, interrupted=EXIT_OK))

    p = verbs.add_parser("pub", help="publish a message, once or at a rate")
    p.add_argument("topic_name", help="topic name (e.g. '/chatter')")
    p.add_argument("message_type", help="message type (e.g. 'std_msgs/msg/String')")
    _graph.add_values_argument(p, "values", "{data: hi}")
    p.add_argument("-r", "--rate", type=_graph.positive_float, default=1.0, help="Hz (default: 1)")
    p.add_argument(
        "-p", "--print", type=int, default=1, metavar="N", help="print every N-th message"
    )
    repeat = p.add_mutually_exclusive_group()
    repeat.add_argument("-1", "--once", action="store_true", help="publish one message, exit")
    repeat.add_argument(
        "-t", "--times", type=_graph.nonnegative_int, default=0, help="publish N times, exit"
    )
    p.add_argument(
        "-w",
        "--wait-matching-subscriptions",
        type=_graph.nonnegative_int,
        default=None,
        metavar="N",
        help="first wait for N subscriptions (default: 1 with --once/--times, else 0)",
    )
    p.add_argument(
        "--max-wait-time-secs",
        "--timeout",
        dest="timeout",
        type=_graph.positive_float,
        default=None,
        metavar="S",
        help="seconds to wait for the subscriptions of -w before giving up (default: forever)",
    )
    p.add_argument(
        "--keep-alive",
        type=_graph.positive_float,
        default=0.1,
        metavar="S",
        help="seconds to stay up after the last message (default: %(default)s)",
    )
    p.add_argument("-n", "--node-name", help="name of the publishing node")
    _add_qos_arguments(p, "publish", "default")
    p.set_defaults(func=command(_pub, interrupted=EXIT_OK))

    p = verbs.add_parser("hz", help="print the rate a topic is published at")
    p.add_argument("topic_name", help="topic name (e.g. '/chatter')")
    p.add_argument(
        "-w",
        "--window",
        dest="window_size",
        type=_graph.positive_int,
        default=DEFAULT_WINDOW_SIZE,
        metavar="N",
        help="messages to average over (default: %(default)s)",
    )
    _graph.add_timeout_argument(p, "a message (with messages flowing: how long to measure)")
    p.set_defaults(func=command(_hz, interrupted=EXIT_OK))


# ------------------------------------------------------------------------------ QoS


def _add_qos_arguments(parser: argparse.ArgumentParser, action: str, default: str) -> None:
    parser.add_argument(
        "--qos-profile",
        choices=QOS_PROFILES,
        default=default,
        help=f"QoS preset to {action} with (default: {default})",
    )
    parser.add_argument("--qos-depth", type=int, metavar="N", help="queue depth")
    parser.add_argument("--qos-history", choices=QOS_HISTORY, help="history policy")
    parser.add_argument("--qos-reliability", choices=QOS_RELIABILITY, help="reliability policy")
    parser.add_argument("--qos-durability", choices=QOS_DURABILITY, help="durability policy")


def _qos_from_args(args: argparse.Namespace, publishers: list[Any] | None) -> QoSProfile:
    """Return the QoS the arguments ask for; echo matches the publishers where none is named."""
    from dataclasses import replace

    from ar4sim.graph.qos import (
        DurabilityPolicy,
        HistoryPolicy,
        QoSPresetProfiles,
        ReliabilityPolicy,
    )

    profile = QoSPresetProfiles.get_from_short_key(args.qos_profile)
    if publishers:
        # As ros2 echo: ask for what every publisher offers, so that it connects to all of them.
        offered = [info.qos.resolved() for info in publishers if info.qos is not None]
        reliable = all(q.reliability == ReliabilityPolicy.RELIABLE for q in offered)
        latched = all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered)
        profile = replace(
            profile,
            reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
            durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
        )
    changes: dict[str, Any] = {}
    if args.qos_reliability:
        changes["reliability"] = ReliabilityPolicy[args.qos_reliability.upper()]
    if args.qos_durability:
        changes["durability"] = DurabilityPolicy[args.qos_durability.upper()]
    if args.qos_history:
        changes["history"] = HistoryPolicy[args.qos_history.upper()]
    if args.qos_depth is not None and args.qos_depth >= 0:
        changes["depth"] = args.qos_depth
    return replace(profile, **changes) if changes else profile


# ----------------------------------------------------------------------------- verbs


def _topics(ctx: Context, include_hidden: bool) -> list[tuple[str, list[str]]]:
    return [
        (name, types)
        for name, types in ctx.graph.topics(include_actions=include_hidden).items()
        if include_hidden or not _graph.is_hidden(name)
    ]


def _list(args: argparse.Namespace) -> int:
    with _graph.open_context() as ctx:
        _graph.discover(ctx, args.spin_time)
        topics = _topics(ctx, args.include_hidden_topics)
        counts = {
            name: (len(ctx.graph.publishers(name)), len(ctx.graph.subscriptions(name)))
            for name, _ in topics
        }
    if args.count_topics:
        print_line(str(len(topics)))
        return EXIT_OK
    if args.verbose:
        for is_pub, title, noun in (
            (True, "Published", "publisher"),
            (False, "Subscribed", "subscriber"),
        ):
            lines = [f"{title} topics:"]
            for name, types in topics:
                count = counts[name][0 if is_pub else 1]
                if count:
                    plural = "s" if count > 1 else ""
                    lines.append(f" * {name} [{', '.join(types)}] {count} {noun}{plural}")
            print_line("\n".join(lines) + "\n")
        return EXIT_OK
    for name, types in topics:
        print_line(f"{name} [{', '.join(types)}]" if args.show_types else name)
    return EXIT_OK


def _find(args: argparse.Namespace) -> int:
    with _graph.open_context() as ctx:
        _graph.discover(ctx, args.spin_time)
        found = [n for n, t in _topics(ctx, args.include_hidden_topics) if args.topic_type in t]
    if args.count_topics:
        print_line(str(len(found)))
        return EXIT_OK
    for name in found:
        print_line(name)
    return EXIT_OK


_LIST_HINT = "`ar4sim topic list` lists them"
_ECHO_HINT = _LIST_HINT + "; with the message type after the name, echo waits for a publisher"


def _wait_for_topic(
    ctx: Context,
    name: str,
    timeout_s: float | None,
    unknown: str | None = None,
    hint: str = _LIST_HINT,
) -> list[str]:
    """Return the types of topic `name` once the graph shows it; fail, naming close ones, if not."""
    return _graph.wait_for_name(
        lambda: ctx.graph.topics(include_actions=True).get(name),
        lambda: ctx.graph.topics(include_actions=True),
        "topic",
        name,
        timeout_s,
        hint,
        unknown,
    )


def _info(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.topic_name)
    with _graph.open_context() as ctx:
        types = _wait_for_topic(ctx, name, args.timeout)
        publishers = ctx.graph.publishers(name)
        subscribers = ctx.graph.subscriptions(name)
    end = "\n\n" if args.verbose else "\n"
    print_line(f"Type: {types[0] if len(types) == 1 else types}", end=end)
    print_line(f"Publisher count: {len(publishers)}", end=end)
    if args.verbose:
        for info in publishers:
            print_line(_endpoint_text(info, "PUBLISHER"), end=end)
    print_line(f"Subscription count: {len(subscribers)}", end=end)
    if args.verbose:
        for info in subscribers:
            print_line(_endpoint_text(info, "SUBSCRIPTION"), end=end)
    return EXIT_OK


def _endpoint_text(info: Endpoint, kind: str) -> str:
    """Return an endpoint as rclpy's TopicEndpointInfo prints it (rmw_zenoh has no GID to show)."""
    from ar4sim.graph.qos import HistoryPolicy, QoSProfile

    qos = (info.qos or QoSProfile()).resolved()
    history = qos.history.name
    if qos.history == HistoryPolicy.KEEP_LAST:
        history = f"{history} ({qos.depth})"
    namespace, _, node_name = info.node.rpartition("/")
    return "\n".join(
        [
            f"Node name: {node_name}",
            f"Node namespace: {namespace or '/'}",
            f"Topic type: {info.type_name}",
            f"Topic type hash: {info.type_hash}",
            f"Endpoint type: {kind}",
            "QoS profile:",
            f"  Reliability: {qos.reliability.name}",
            f"  History (Depth): {history}",
            f"  Durability: {qos.durability.name}",
            "  Lifespan: Infinite",
            "  Deadline: Infinite",
            f"  Liveliness: {qos.liveliness.name}",
            "  Liveliness lease duration: Infinite",
        ]
    )


def _type(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.topic_name)
    with _graph.open_context() as ctx:
        types = _wait_for_topic(ctx, name, args.timeout)
    for type_name in types:
        print_line(type_name)
    return EXIT_OK


def _topic_type(
    ctx: Context, name: str, given: str | None, timeout_s: float | None, hint: str = _LIST_HINT
) -> str:
    """Return the message type to use on `name`: the given one, else the one the graph shows.

    Without a type, a topic the graph does not show after `timeout_s` (None: the discovery
    time) is an error, as ros2 cannot determine the type either; any endpoint's type will do,
    so a topic that only has subscriptions is echoed once a publisher comes.
    """
    store = _graph.message_store()
    if given is not None:
        type_name = _graph.resolve_type(store, given, "msg")
        _refuse_other_type(ctx, name, type_name)
        return type_name
    types = _wait_for_topic(
        ctx,
        name,
        _graph.DISCOVERY_WAIT_S if timeout_s is None else timeout_s,
        f"cannot determine the type of topic '{name}': the graph has no such topic",
        hint,
    )
    # Where there are publishers, theirs is the type that arrives.
    types = _publisher_types(ctx, name) or types
    if len(types) > 1:
        raise CommandFailedError(
            f"topic {name} carries more than one type ({', '.join(types)}); name the one to use"
        )
    return _graph.resolve_type(store, types[0], "msg")


def _refuse_other_type(ctx: Context, name: str, type_name: str) -> None:
    """Fail where `name` is published only as other types: their data would never match."""
    offered = _publisher_types(ctx, name) or [type_name]
    if type_name not in offered:
        raise UsageError(
            f"topic {name} is published as {', '.join(offered)}, not {type_name}"
            f" (`ar4sim topic type {name}` prints it)"
        )


def _publisher_types(ctx: Context, name: str) -> list[str] | None:
    types = sorted({info.type_name for info in ctx.graph.publishers(name)})
    return types or None


def _echo(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.topic_name)
    path: list[str] | None = None
    if args.field is not None:
        path = [part for part in args.field.split(".") if part]
        if not path:
            raise UsageError(
                f"invalid field '{args.field}': expected names such as 'pose.position'"
            )
    truncate = None if args.full_length else args.truncate_length
    keep = _filter(args.filter_expr) if args.filter_expr else None
    render: Callable[[Any], str]
    if args.csv:
        render = functools.partial(_render_csv, truncate_length=truncate)
    else:
        render = functools.partial(
            _render_yaml,
            to_yaml=functools.partial(
                _graph.message_to_yaml,
                truncate_length=truncate,
                no_arr=args.no_arr,
                no_str=args.no_str,
                flow_style=args.flow_style,
            ),
        )
    started = time.monotonic()
    with _graph.open_context(needs_store=True) as ctx:
        from ar4sim.graph import SingleThreadedExecutor

        type_name = _topic_type(ctx, name, args.message_type, args.timeout, _ECHO_HINT)
        qos = _qos_from_args(args, ctx.graph.publishers(name))
        # As ros2, a named type waits for a publisher however long it takes; it says so, and
        # names the topics a typo may have meant (looked up before our own subscription is one).
        no_publisher = _graph.WaitNotice(
            f"waiting for a publisher of {name} [{type_name}]",
            args.timeout,
            note=_graph.closest_text(name, ctx.graph.topics(include_actions=True)),
        )
        node = _graph.cli_node(ctx, "echo")
        printer = _EchoPrinter(path, args.field, render, keep, args.once)
        node.create_subscription(type_name, name, printer.on_message, qos)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        try:
            while True:
                executor.spin_once(timeout_s=0.05)
                if printer.error is not None:
                    raise printer.error
                if args.once and printer.count:
                    break
                if not printer.count:
                    # Publishers are discovered while we wait: one of another type ends it.
                    _refuse_other_type(ctx, name, type_name)
                    if not ctx.graph.publishers(name):
                        no_publisher.still_waiting()
                if args.timeout is not None and time.monotonic() - started >= args.timeout:
                    if printer.count:
                        break
                    raise WaitTimeoutError(
                        f"no message on {name} arrived within {float(args.timeout)} s"
                    )
        finally:
            executor.shutdown()
            node.destroy_node()
    return EXIT_OK


def _filter(expr: str) -> Callable[[Any], bool]:
    """Return the test of `--filter EXPR`: the expression, with `m` the message (as ros2 does)."""
    import builtins

    try:
        code = compile(expr, "--filter", "eval")
    except SyntaxError as exc:
        raise UsageError(f"--filter '{expr}' is not a Python expression: {exc.msg}") from None

    def keep(message: Any) -> bool:
        return bool(eval(code, {"__builtins__": builtins}, {"m": message}))

    return keep


def _render_yaml(value: Any, to_yaml: Callable[[Any], str]) -> str:
    import numpy as np

    if hasattr(value, "__msgtype__") or isinstance(value, list | tuple | np.ndarray):
        return to_yaml(value) + "---\n"
    # ros2 prints a single value as Python prints it, not as YAML.
    return f"{_graph.to_plain(value)}\n---\n"


def _render_csv(value: Any, truncate_length: int | None) -> str:
    return _graph.message_to_csv(value, truncate_length) + "\n"


@dataclass
class _EchoPrinter:
    """Print each message (or one field of it) that passes the filter, as `render` writes it."""

    path: list[str] | None
    spec: str | None
    render: Callable[[Any], str]
    keep: Callable[[Any], bool] | None = None
    once: bool = False
    count: int = 0
    error: UsageError | None = None

    def on_message(self, msg: Any) -> None:
        """Print `msg`; a bad --field or --filter is kept for the main loop to report."""
        if self.error is not None or (self.once and self.count):
            return
        value = msg
        try:
            if self.path is not None:
                value = _graph.select_field(msg, self.path, self.spec or "")
            if self.keep is not None and not self.keep(value):
                return
        except UsageError as exc:
            self.error = exc
            return
        except Exception as exc:  # the user's --filter expression failed on this message
            self.error = UsageError(f"--filter failed on a message: {type(exc).__name__}: {exc}")
            return
        sys.stdout.write(self.render(value))
        sys.stdout.flush()
        self.count += 1


def _pub(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.topic_name)
    store = _graph.message_store()
    type_name = _graph.resolve_type(store, args.message_type, "msg")
    values = _graph.parse_values(_graph.values_text(args, "values"), "VALUES")
    stamps = expand_stamps(store, type_name, values)
    msg = _graph.fill(store, type_name, values, "VALUES")
    times = 1 if args.once else args.times
    wait_for = args.wait_matching_subscriptions
    if wait_for is None:
        wait_for = 1 if times else 0
    if wait_for == 0 and args.timeout is not None:
        raise UsageError("--timeout/--max-wait-time-secs only applies with -w, --once or --times")
    period_s = 1.0 / args.rate
    with _graph.open_context(needs_store=True) as ctx:
        node = _graph.cli_node(ctx, "pub", args.node_name)
        try:
            publisher = node.create_publisher(type_name, name, _qos_from_args(args, None))
            if wait_for:
                _wait_for_subscriptions(publisher, name, wait_for, args.timeout)
            print_line("publisher: beginning loop")
            count = 0
            next_s = time.monotonic()
            while times == 0 or count < times:
                count += 1
                _stamp(store, msg, stamps)
                if args.print and count % args.print == 0:
                    print_line(f"publishing #{count}: {_graph.message_repr(msg)}\n")
                publisher.publish(msg)
                if times and count >= times:
                    break
                next_s += period_s
                time.sleep(max(0.0, next_s - time.monotonic()))
            # Let the last message reach the wire before the session closes.
            time.sleep(args.keep_alive)
        finally:
            node.destroy_node()
    return EXIT_OK


_HEADER = "std_msgs/msg/Header"
_TIME = "builtin_interfaces/msg/Time"


def expand_stamps(store: Any, type_name: str, values: dict[str, Any]) -> list[list[str]]:
    """Replace `header: auto` and `stamp: now` in `values`; return the paths to stamp each time.

    As `ros2 topic pub` does: `auto` for a Header means its stamp is the time of each publish
    (frame_id stays ''), `now` for a Time means the same for that Time.
    """
    from rosbags.interfaces import Nodetype

    paths: list[list[str]] = []
    fields = dict(store.fields(type_name))
    for key, value in values.items():
        desc = fields.get(key)
        if desc is None or desc[0] != Nodetype.NAME:
            continue
        if desc[1] == _HEADER and value == "auto":
            values[key] = {}
            paths.append([key, "stamp"])
        elif desc[1] == _TIME and value == "now":
            values[key] = {}
            paths.append([key])
        elif isinstance(value, dict):
            paths.extend([key, *inner] for inner in expand_stamps(store, desc[1], value))
    return paths


def _stamp(store: Any, msg: Any, paths: list[list[str]]) -> None:
    if not paths:
        return
    sec, nanosec = divmod(time.time_ns(), 1_000_000_000)
    for path in paths:
        owner = msg
        for name in path[:-1]:
            owner = getattr(owner, name)
        setattr(owner, path[-1], store.new(_TIME, sec=sec, nanosec=nanosec))


def _wait_for_subscriptions(
    publisher: Any, name: str, wanted: int, timeout_s: float | None
) -> None:
    print_line(f"Waiting for at least {wanted} matching subscription(s)...")
    try:
        _graph.wait_until(
            lambda: True if publisher.get_subscription_count() >= wanted else None,
            timeout_s,
            f"{wanted} matching subscription(s) on {name}",
        )
    except WaitTimeoutError as exc:
        got = publisher.get_subscription_count()
        raise WaitTimeoutError(f"{exc} (found {got})") from None
    # A subscription's liveliness token can reach us before its Zenoh subscriber's route does;
    # a message sent in between would be lost, and with --once there is no second one.
    time.sleep(_ROUTE_GRACE_S)


@dataclass
class RateMeter:
    """The arrival-interval statistics of `ros2 topic hz`, over a window of recent messages."""

    window_size: int = DEFAULT_WINDOW_SIZE
    _last_ns: int | None = None
    _intervals_ns: list[int] = field(default_factory=list)
    _last_printed_ns: int = 0
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def add(self, now_ns: int) -> None:
        """Record a message arriving at `now_ns` (monotonic nanoseconds)."""
        with self._lock:
            if self._last_ns is None or now_ns < self._last_ns:
                self._intervals_ns.clear()
            else:
                self._intervals_ns.append(now_ns - self._last_ns)
                if len(self._intervals_ns) > self.window_size:
                    del self._intervals_ns[0]
            self._last_ns = now_ns

    def due(self) -> tuple[float, float, float, float, int] | None:
        """Return (rate Hz, min s, max s, std dev s, window) once per second of messages."""
        with self._lock:
            if not self._intervals_ns or self._last_ns is None:
                return None
            if self._last_printed_ns == 0:
                self._last_printed_ns = self._last_ns
                return None
            if self._last_ns < self._last_printed_ns + 1_000_000_000:
                return None
            self._last_printed_ns = self._last_ns
            return self.stats()

    def stats(self) -> tuple[float, float, float, float, int]:
        """Return (rate Hz, min s, max s, std dev s, window) of the intervals recorded."""
        times = self._intervals_ns
        n = len(times)
        mean = sum(times) / n
        std_dev = math.sqrt(sum((x - mean) ** 2 for x in times) / n)
        rate = 1e9 / mean if mean > 0 else 0.0
        return rate, min(times) * 1e-9, max(times) * 1e-9, std_dev * 1e-9, n


def format_rate(rate: float, min_s: float, max_s: float, std_s: float, window: int) -> str:
    """Return the two lines `ros2 topic hz` prints for one report."""
    return (
        f"average rate: {rate:.3f}\n"
        f"\tmin: {min_s:.3f}s max: {max_s:.3f}s std dev: {std_s:.5f}s window: {window}"
    )


def _hz(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.topic_name)
    started = time.monotonic()
    with _graph.open_context(needs_store=True) as ctx:
        from ar4sim.graph import SingleThreadedExecutor
        from ar4sim.graph.qos import qos_profile_sensor_data

        type_name = _topic_type(ctx, name, None, args.timeout)
        if _publisher_types(ctx, name) is None:
            _graph.settle(
                _graph.DEFAULT_SPIN_TIME_S, lambda: _publisher_types(ctx, name) is not None
            )
        if _publisher_types(ctx, name) is None:
            print_line(f"WARNING: topic [{name}] does not appear to be published yet")
        meter = RateMeter(args.window_size)
        node = _graph.cli_node(ctx, "hz")
        node.create_subscription(
            type_name, name, lambda _msg: meter.add(time.monotonic_ns()), qos_profile_sensor_data
        )
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        heard = False
        try:
            while True:
                executor.spin_once(timeout_s=0.05)
                report = meter.due()
                if report is not None:
                    heard = True
                    print_line(format_rate(*report))
                if args.timeout is not None and time.monotonic() - started >= args.timeout:
                    break
        finally:
            executor.shutdown()
            node.destroy_node()
    if not heard:
        raise WaitTimeoutError(
            f"no rate on {name} could be measured within {float(args.timeout or 0.0)} s"
            " (a report needs about a second of messages)"
        )
    return EXIT_OK
