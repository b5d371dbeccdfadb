"""`ar4sim node`: list and info, with the syntax and output of `ros2 node`."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from ar4sim.cli import _graph
from ar4sim.cli._graph import EXIT_OK, CommandFailedError, command, print_line

if TYPE_CHECKING:
    from ar4sim.graph import Context
    from ar4sim.graph.introspection import Endpoint

NamesAndTypes = list[tuple[str, list[str]]]

# How rcl_action names an action's topics: ros2 finds actions by their feedback topic.
FEEDBACK_SUFFIX = "/_action/feedback"
FEEDBACK_TYPE_SUFFIX = "_FeedbackMessage"


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `node` verb and its sub-verbs."""
    parser = sub.add_parser("node", help="inspect the nodes of the graph (as `ros2 node`)")
    verbs = _graph.add_verb_parsers(parser, "node_verb")

    p = verbs.add_parser("list", help="print the nodes of the graph")
    p.add_argument("-a", "--all", action="store_true", help="list hidden nodes too")
    p.add_argument("-c", "--count-nodes", action="store_true", help="print only how many")
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_list))

    p = verbs.add_parser("info", help="print a node's topics, services and actions")
    p.add_argument("node_name", help="full node name (e.g. '/left/robot_state_publisher')")
    p.add_argument(
        "--include-hidden", action="store_true", help="show hidden topics and services too"
    )
    _graph.add_timeout_argument(p, "the node", default=_graph.DEFAULT_SPIN_TIME_S)
    p.set_defaults(func=command(_info))


def node_names(ctx: Context, include_hidden: bool) -> list[str]:
    """Return the full names of the nodes the graph shows, sorted, hidden ones only if asked."""
    return sorted(
        info.fully_qualified_name
        for info in ctx.graph.nodes()
        if include_hidden or not info.name.startswith("_")
    )


def _names_and_types(endpoints: list[Endpoint]) -> NamesAndTypes:
    by_name: dict[str, set[str]] = {}
    for endpoint in endpoints:
        by_name.setdefault(endpoint.name, set()).add(endpoint.type_name)
    return [(name, sorted(types)) for name, types in sorted(by_name.items())]


def _actions(endpoints: list[Endpoint]) -> NamesAndTypes:
    """Return the actions whose feedback topic is among `endpoints`, with their types."""
    by_name: dict[str, set[str]] = {}
    for endpoint in endpoints:
        if endpoint.name.endswith(FEEDBACK_SUFFIX) and endpoint.type_name.endswith(
            FEEDBACK_TYPE_SUFFIX
        ):
            action = endpoint.name[: -len(FEEDBACK_SUFFIX)]
            by_name.setdefault(action, set()).add(endpoint.type_name[: -len(FEEDBACK_TYPE_SUFFIX)])
    return [(name, sorted(types)) for name, types in sorted(by_name.items())]


def wait_for_node(ctx: Context, full_name: str, timeout_s: float | None) -> None:
    """Return once node `full_name` is in the graph; else raise CommandFailedError naming it."""
    _graph.wait_for_name(
        lambda: True if full_name in node_names(ctx, include_hidden=True) else None,
        lambda: node_names(ctx, include_hidden=True),
        "node",
        full_name,
        timeout_s,
        "`ar4sim node list` lists them",
        f"unable to find node '{full_name}' within {float(timeout_s or 0.0)} s",
    )


def _list(args: argparse.Namespace) -> int:
    with _graph.open_context() as ctx:
        _graph.discover(ctx, args.spin_time)
        names = node_names(ctx, args.all)
    if args.count_nodes:
        print_line(str(len(names)))
        return EXIT_OK
    if len(set(names)) < len(names):
        print(
            "WARNING: Be aware that there are nodes in the graph that share an exact name, which"
            " can have unintended side effects.",
            file=sys.stderr,
        )
    for name in names:
        print_line(name)
    return EXIT_OK


def _info(args: argparse.Namespace) -> int:
    full_name = args.node_name if args.node_name.startswith("/") else "/" + args.node_name
    with _graph.open_context() as ctx:
        wait_for_node(ctx, full_name, args.timeout)
        _graph.discover(ctx, _graph.DEFAULT_SPIN_TIME_S / 5)
        info = ctx.graph.node(full_name)
        if info is None:
            raise CommandFailedError(f"node '{full_name}' left the graph")
        sections: list[tuple[str, NamesAndTypes]] = [
            ("Subscribers", _names_and_types(info.subscriptions)),
            ("Publishers", _names_and_types(info.publishers)),
            ("Service Servers", _names_and_types(info.services)),
            ("Service Clients", _names_and_types(info.clients)),
            ("Action Servers", _actions(info.publishers)),
            ("Action Clients", _actions(info.subscriptions)),
        ]
        count = node_names(ctx, include_hidden=True).count(full_name)
    if count > 1:
        print(
            f'There are {count} nodes in the graph with the exact name "{full_name}". You are'
            " seeing information about only one of them.",
            file=sys.stderr,
        )
    print_line(full_name)
    for title, entries in sections:
        print_line(f"  {title}:")
        shown = [(n, t) for n, t in entries if args.include_hidden or not _graph.is_hidden(n)]
        # ros2 prints an empty line for an empty section; kept so that parsers of its output work.
        print_line("\n".join(f"    {n}: {', '.join(t)}" for n, t in shown))
    return EXIT_OK
