"""`ar4sim action`: list, type, info and send_goal, with the syntax and output of ros2 action.

Exit codes follow ros2: `send_goal` ends with 0 once the goal finished, whatever its status
(SUCCEEDED, ABORTED, CANCELED) and also when the server rejected it; what happened is in the
printed lines. It fails (1) when no server appears or no result comes within --timeout, and with
2 on bad input. Ctrl-C while the goal runs cancels it first, as ros2 does.
"""

from __future__ import annotations

import argparse
import time
from typing import TYPE_CHECKING, Any, TypeVar

from ar4sim.cli import _graph
from ar4sim.cli._graph import (
    EXIT_OK,
    CommandFailedError,
    UsageError,
    WaitTimeoutError,
    command,
    print_line,
)
from ar4sim.cli.node import FEEDBACK_SUFFIX, FEEDBACK_TYPE_SUFFIX

if TYPE_CHECKING:
    from ar4sim.graph import ClientGoalHandle, Context, Future, SingleThreadedExecutor
    from ar4sim.graph.introspection import Endpoint

T = TypeVar("T")

# Indents ros2 puts before the first line of the YAML it prints (only the first: kept as it prints).
_GOAL_INDENT = "     "
_RESULT_INDENT = "    "


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `action` verb and its sub-verbs."""
    parser = sub.add_parser("action", help="inspect actions and send goals (as `ros2 action`)")
    verbs = _graph.add_verb_parsers(parser, "action_verb")

    p = verbs.add_parser("list", help="print the actions of the graph")
    p.add_argument("-t", "--show-types", action="store_true", help="also print each type")
    p.add_argument("-c", "--count-actions", action="store_true", help="print only how many")
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_list))

    p = verbs.add_parser("info", help="print an action's clients and servers")
    p.add_argument("action_name", help="action name (e.g. '/fibonacci')")
    p.add_argument("-t", "--show-types", action="store_true", help="also print each type")
    p.add_argument("-c", "--count", action="store_true", help="print only the counts")
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_info))

    p = verbs.add_parser("type", help="print an action's type")
    p.add_argument("action_name", help="action name (e.g. '/fibonacci')")
    _graph.add_timeout_argument(p, "the action", default=_graph.DEFAULT_SPIN_TIME_S)
    p.set_defaults(func=command(_type))

    p = verbs.add_parser("send_goal", help="send a goal and print its feedback and result")
    p.add_argument("action_name", help="action name (e.g. '/fibonacci')")
    p.add_argument("action_type", help="action type (e.g. 'example_interfaces/action/Fibonacci')")
    _graph.add_values_argument(p, "goal", "{order: 5}")
    p.add_argument("-f", "--feedback", action="store_true", help="print feedback messages")
    _graph.add_timeout_argument(p, "the server, and then for the result")
    p.set_defaults(func=command(_send_goal))


def _list(args: argparse.Namespace) -> int:
    with _graph.open_context() as ctx:
        _graph.discover(ctx, args.spin_time)
        actions = list(ctx.graph.actions().items())
    if args.count_actions:
        print_line(str(len(actions)))
        return EXIT_OK
    for name, types in actions:
        print_line(f"{name} [{', '.join(types)}]" if args.show_types else name)
    return EXIT_OK


def _type(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.action_name, "action")
    with _graph.open_context() as ctx:
        types = _graph.wait_for_name(
            lambda: ctx.graph.actions().get(name),
            ctx.graph.actions,
            "action",
            name,
            args.timeout,
            "`ar4sim action list` lists them",
        )
    for type_name in types:
        print_line(type_name)
    return EXIT_OK


def _info(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.action_name, "action")
    with _graph.open_context() as ctx:
        _graph.discover(ctx, args.spin_time)
        clients, servers = _clients_and_servers(ctx, name)
    print_line(f"Action: {name}")
    for title, entries in (("Action clients", clients), ("Action servers", servers)):
        print_line(f"{title}: {len(entries)}")
        if args.count:
            continue
        for node_name, types in entries:
            suffix = f" [{', '.join(types)}]" if args.show_types else ""
            print_line(f"    {node_name}{suffix}")
    return EXIT_OK


def _clients_and_servers(
    ctx: Context, name: str
) -> tuple[list[tuple[str, list[str]]], list[tuple[str, list[str]]]]:
    """Return the (node, types) of the clients and the servers of action `name`."""
    topic = name + FEEDBACK_SUFFIX

    def by_node(endpoints: list[Endpoint]) -> list[tuple[str, list[str]]]:
        nodes: dict[str, set[str]] = {}
        for endpoint in endpoints:
            action_type = endpoint.type_name.removesuffix(FEEDBACK_TYPE_SUFFIX)
            nodes.setdefault(endpoint.node, set()).add(action_type)
        return [(node, sorted(types)) for node, types in sorted(nodes.items())]

    return by_node(ctx.graph.subscriptions(topic)), by_node(ctx.graph.publishers(topic))


def _send_goal(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.action_name, "action")
    store = _graph.message_store()
    type_name = _graph.resolve_type(store, args.action_type, "action")
    values = _graph.parse_values(_graph.values_text(args, "goal"), "GOAL")
    goal = _graph.fill(store, f"{type_name}_Goal", values, "GOAL")
    with _graph.open_context(needs_store=True) as ctx:
        from ar4sim.graph import ActionClient, GoalStatus, SingleThreadedExecutor

        # Looked up before our own client is an action of that name.
        close = _graph.closest_text(name, ctx.graph.actions())
        node = _graph.cli_node(ctx, "send_goal")
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        client = ActionClient(node, type_name, name)
        handle: ClientGoalHandle | None = None
        try:
            # ros2's line, and where the name looks like a typo, what it may have meant.
            print_line(
                "Waiting for an action server to become available..."
                + (f" ({close})" if close else "")
            )

            def ready() -> bool | None:
                # A server of another type would never answer: say so instead of waiting.
                others = sorted(set(ctx.graph.actions().get(name, [])) - {type_name})
                if others:
                    raise UsageError(
                        f"action {name} is served as {', '.join(others)}, not {type_name}"
                        f" (`ar4sim action type {name}` prints it)"
                    )
                return True if client.server_is_ready() else None

            _graph.wait_until(ready, args.timeout, f"action server for {name}")
            print_line("Sending goal:\n" + _GOAL_INDENT + _graph.message_to_yaml(goal))
            feedback = _print_feedback if args.feedback else None
            future = client.send_goal_async(goal, feedback_callback=feedback)
            deadline = None if args.timeout is None else time.monotonic() + args.timeout
            handle = _spin_until(executor, future, deadline, f"answer to the goal sent to {name}")
            if not handle.accepted:
                print_line("Goal was rejected.")
                handle = None
                return EXIT_OK
            print_line(f"Goal accepted with ID: {handle.goal_id.hex()}\n")
            result = _spin_until(
                executor, handle.get_result_async(), deadline, f"result of the goal on {name}"
            )
            handle = None
            print_line("Result:\n" + _RESULT_INDENT + _graph.message_to_yaml(result.result))
            print_line(f"Goal finished with status: {_status_name(int(result.status))}")
            return EXIT_OK
        finally:
            if handle is not None and handle.status in (GoalStatus.ACCEPTED, GoalStatus.EXECUTING):
                _cancel(executor, handle)
            executor.shutdown()
            node.destroy_node()


def _status_name(status: int) -> str:
    from ar4sim.graph import GoalStatus

    try:
        return GoalStatus(status).name
    except ValueError:
        return "UNKNOWN"


def _spin_until(
    executor: SingleThreadedExecutor, future: Future[T], deadline: float | None, what: str
) -> T:
    """Spin until `future` is done and return its result; raise a CliError past `deadline`."""
    while not future.done():
        if deadline is not None and time.monotonic() >= deadline:
            raise WaitTimeoutError(f"no {what} arrived within the --timeout")
        executor.spin_once(timeout_s=0.05)
    error = future.exception()
    result = future.result() if error is None else None
    if result is None:
        raise CommandFailedError(f"the {what} failed: {error or 'no answer'}")
    return result


def _print_feedback(feedback: Any) -> None:
    print_line("Feedback:\n" + _RESULT_INDENT + _graph.message_to_yaml(feedback.feedback))


def _cancel(executor: SingleThreadedExecutor, handle: ClientGoalHandle) -> None:
    """Cancel a goal still running when the command ends (Ctrl-C, --timeout), as ros2 does."""
    print_line("Canceling goal...")
    future = handle.cancel_goal_async()
    deadline = time.monotonic() + 5.0
    while not future.done() and time.monotonic() < deadline:
        executor.spin_once(timeout_s=0.05)
    answer = future.result() if future.done() and future.exception() is None else None
    if answer is not None and answer.goals_canceling:
        print_line("Goal canceled.")
    else:
        print_line("The server did not confirm the cancel.")
