"""`ar4sim lifecycle`: nodes, get, set and list, with the syntax and output of `ros2 lifecycle`."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from ar4sim.cli import _graph
from ar4sim.cli._graph import EXIT_FAILURE, EXIT_OK, CommandFailedError, command, print_line

if TYPE_CHECKING:
    from ar4sim.graph import Context

_GET_STATE = "lifecycle_msgs/srv/GetState"
_HINT = "`ar4sim lifecycle nodes` lists the managed nodes"


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `lifecycle` verb and its sub-verbs."""
    parser = sub.add_parser("lifecycle", help="drive managed nodes (as `ros2 lifecycle`)")
    verbs = _graph.add_verb_parsers(parser, "lifecycle_verb")

    p = verbs.add_parser("nodes", help="print the nodes that have a lifecycle")
    p.add_argument("-a", "--all", action="store_true", help="list hidden nodes too")
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_nodes))

    p = verbs.add_parser("get", help="print the state of one managed node, or of all")
    p.add_argument("node_name", nargs="?", help="node name (e.g. '/lc_talker'); all if left out")
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_get))

    p = verbs.add_parser("set", help="ask a managed node for a transition")
    p.add_argument("node_name", help="node name (e.g. '/lc_talker')")
    p.add_argument("transition", help="transition label or id (e.g. 'configure' or 1)")
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_set))

    p = verbs.add_parser("list", help="print the transitions a managed node offers now")
    p.add_argument("node_name", help="node name (e.g. '/lc_talker')")
    p.add_argument("-a", "--all", action="store_true", help="print the whole transition graph")
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_list))


def lifecycle_nodes(ctx: Context, include_hidden: bool = False) -> list[str]:
    """Return the full names of the nodes that serve `<node>/get_state` (lifecycle_msgs)."""
    found = [
        name.removesuffix("/get_state")
        for name, types in ctx.graph.service_names_and_types()
        if name.endswith("/get_state") and _GET_STATE in types
    ]
    return sorted(n for n in found if include_hidden or not _graph.is_hidden(n))


def _node(ctx: Context, name: str) -> str:
    full = _graph.absolute_name(name, "node")
    known = lifecycle_nodes(ctx, include_hidden=True)
    if full not in known:
        # A loaded machine may not have told this process of the node's services yet: give
        # discovery its time before calling the name unknown (and the known ones complete).
        ctx.graph.wait_for(lambda _g: full in lifecycle_nodes(ctx, include_hidden=True),
                           _graph.DISCOVERY_WAIT_S)
        known = lifecycle_nodes(ctx, include_hidden=True)
    if full not in known:
        unknown = f"node '{full}' is not a managed node here"
        raise CommandFailedError(_graph.unknown_name_text(unknown, full, known, _HINT))
    return full


def _call(ctx: Context, node_name: str, service: str, srv_type: str, **fields: Any) -> Any:
    from ar4sim.cli.service import call_service

    node = _graph.cli_node(ctx, "lifecycle")
    try:
        client = node.create_client(srv_type, f"{node_name}/{service}")
        if not client.wait_for_service(_graph.DISCOVERY_WAIT_S):
            raise CommandFailedError(f"service {node_name}/{service} is not there to answer")
        request = client.new_request()
        for key, value in fields.items():
            setattr(request, key, value)
        return call_service(client, request, _graph.DISCOVERY_WAIT_S)
    finally:
        node.destroy_node()


def _nodes(args: argparse.Namespace) -> int:
    with _graph.open_context() as ctx:
        _graph.discover(ctx, args.spin_time)
        for name in lifecycle_nodes(ctx, args.all):
            print_line(name)
    return EXIT_OK


def _get(args: argparse.Namespace) -> int:
    with _graph.open_context(needs_store=True) as ctx:
        _graph.discover(ctx, args.spin_time)
        names = [_node(ctx, args.node_name)] if args.node_name else lifecycle_nodes(ctx)
        for name in names:
            state = _call(ctx, name, "get_state", _GET_STATE).current_state
            text = f"{state.label} [{state.id}]"
            print_line(text if args.node_name else f"{name}: {text}")
    return EXIT_OK


def _transitions(ctx: Context, node_name: str, whole: bool) -> list[Any]:
    service = "get_transition_graph" if whole else "get_available_transitions"
    response = _call(ctx, node_name, service, "lifecycle_msgs/srv/GetAvailableTransitions")
    return list(response.available_transitions)


def _set(args: argparse.Namespace) -> int:
    with _graph.open_context(needs_store=True) as ctx:
        _graph.discover(ctx, args.spin_time)
        name = _node(ctx, args.node_name)
        offered = _transitions(ctx, name, whole=False)
        chosen = [
            d.transition
            for d in offered
            if args.transition in (d.transition.label, str(d.transition.id))
        ]
        if not chosen:
            print_line("Unknown transition requested, available ones are:")
            for description in offered:
                print_line(f"- {description.transition.label} [{description.transition.id}]")
            return EXIT_FAILURE
        # The id picks one transition where several share a label (the three 'shutdown's).
        transition = ctx.store.new("lifecycle_msgs/msg/Transition", id=chosen[0].id, label="")
        response = _call(ctx, name, "change_state", "lifecycle_msgs/srv/ChangeState",
                         transition=transition)  # fmt: skip
    if response.success:
        print_line("Transitioning successful")
        return EXIT_OK
    print_line("Transitioning failed")
    return EXIT_FAILURE


def _list(args: argparse.Namespace) -> int:
    with _graph.open_context(needs_store=True) as ctx:
        _graph.discover(ctx, args.spin_time)
        for d in _transitions(ctx, _node(ctx, args.node_name), whole=args.all):
            print_line(f"- {d.transition.label} [{d.transition.id}]")
            print_line(f"\tStart: {d.start_state.label}")
            print_line(f"\tGoal: {d.goal_state.label}")
    return EXIT_OK
