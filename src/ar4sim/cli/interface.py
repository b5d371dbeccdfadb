"""`ar4sim interface`: list, packages, package, proto and show, as `ros2 interface` prints them."""

from __future__ import annotations

import argparse
import sys

from ar4sim.cli import _graph
from ar4sim.cli._graph import EXIT_OK, CommandFailedError, UsageError, command, print_line

_SECTIONS = (("msg", "Messages"), ("srv", "Services"), ("action", "Actions"))


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `interface` verb and its sub-verbs."""
    parser = sub.add_parser("interface", help="list and show interface types (as `ros2 interface`)")
    verbs = _graph.add_verb_parsers(parser, "interface_verb")

    p = verbs.add_parser("list", help="print every message, service and action type")
    _add_kind_filters(p)
    p.set_defaults(func=command(_list))

    p = verbs.add_parser("packages", help="print the packages that hold interfaces")
    _add_kind_filters(p)
    p.set_defaults(func=command(_packages))

    p = verbs.add_parser("package", help="print the interfaces of one package")
    p.add_argument("package_name", help="package name (e.g. 'control_msgs')")
    _add_kind_filters(p)
    p.set_defaults(func=command(_package))

    p = verbs.add_parser("proto", help="print a default message as YAML, to edit and send")
    p.add_argument("type", help="message, service (its request) or action (its goal) type")
    p.add_argument("--no-quotes", action="store_true", help="leave out the enclosing quotes")
    p.set_defaults(func=command(_proto))

    p = verbs.add_parser("show", help="print an interface definition, nested types expanded")
    p.add_argument("type", help="type (e.g. 'std_msgs/msg/Header'); '-' reads it from stdin")
    comments = p.add_mutually_exclusive_group()
    comments.add_argument(
        "--all-comments",
        action="store_true",
        help="accepted as ros2 does; nested types carry no comments here, so it shows the default",
    )
    comments.add_argument(
        "--no-comments", action="store_true", help="print no comments and no blank lines"
    )
    p.set_defaults(func=command(_show))


def _add_kind_filters(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("-m", "--only-msgs", action="store_true", help="only message types")
    parser.add_argument("-s", "--only-srvs", action="store_true", help="only service types")
    parser.add_argument("-a", "--only-actions", action="store_true", help="only action types")


def _kinds(args: argparse.Namespace) -> list[str]:
    """Return the kinds the -m/-s/-a flags select (all three when none is given)."""
    wanted = {"msg": args.only_msgs, "srv": args.only_srvs, "action": args.only_actions}
    return [kind for kind, _ in _SECTIONS if wanted[kind] or not any(wanted.values())]


def _packages(args: argparse.Namespace) -> int:
    store = _graph.message_store()
    packages = {name.split("/")[0] for kind in _kinds(args) for name in store.names(kind)}
    for package in sorted(packages):
        print_line(package)
    return EXIT_OK


def _package(args: argparse.Namespace) -> int:
    store = _graph.message_store()
    every = [name for kind in _kinds(args) for name in store.names(kind)]
    if not any(name.split("/")[0] == args.package_name for name in store.names()):
        known = sorted({name.split("/")[0] for name in store.names()})
        raise CommandFailedError(
            f"unknown package '{args.package_name}'; packages with interfaces: {', '.join(known)}"
        )
    for name in sorted(n for n in every if n.split("/")[0] == args.package_name):
        print_line(name)
    return EXIT_OK


def _proto(args: argparse.Namespace) -> int:
    from ar4sim.msgs.errors import UnknownTypeError

    store = _graph.message_store()
    try:
        name = store.resolve_name(args.type)
        kind = store.kind(name)
    except UnknownTypeError as exc:
        raise UsageError(_graph.unknown_type_text(exc, "interface", "msg")) from None
    # As ros2: a service's prototype is its request, an action's its goal.
    message = {"msg": name, "srv": f"{name}_Request", "action": f"{name}_Goal"}[kind]
    text = _graph.message_to_yaml(store.new(message))
    print_line(text if args.no_quotes else f'"{text}"')
    return EXIT_OK


def _list(args: argparse.Namespace) -> int:
    store = _graph.message_store()
    titles = dict(_SECTIONS)
    for kind in _kinds(args):
        print_line(f"{titles[kind]}:")
        for name in store.names(kind):
            print_line(f"    {name}")
    return EXIT_OK


def _show(args: argparse.Namespace) -> int:
    from ar4sim.msgs.errors import UnknownTypeError

    name = args.type
    if name == "-":
        name = sys.stdin.readline().strip()
        if not name:
            raise UsageError("'-' reads the type from stdin, but stdin gave an empty line")
    if len(name.split("/")) != 3:
        raise UsageError(
            f"invalid name '{name}': expected three parts separated by '/'"
            " (e.g. 'std_msgs/msg/String', 'std_srvs/srv/Trigger')"
        )
    store = _graph.message_store()
    kind = name.split("/")[1]
    noun = {"msg": "message", "srv": "service", "action": "action"}.get(kind, "interface")
    if name in store and name not in store.names():
        # Derived types (X_Request, X_Goal …) are known but are not interfaces of their own.
        owner = name.rsplit("_", 1)[0]
        raise UsageError(
            f"'{name}' is a part of {owner}, not an interface of its own;"
            f" `ar4sim interface show {owner}` shows it"
        )
    try:
        text = store.definition(name)
    except UnknownTypeError as exc:
        raise UsageError(_graph.unknown_type_text(exc, noun, kind)) from None
    if args.no_comments or args.all_comments:
        text = _filter_comments(text, keep_nested=args.all_comments)
    sys.stdout.write(text)
    sys.stdout.flush()
    return EXIT_OK


def _filter_comments(text: str, keep_nested: bool) -> str:
    """Return `text` without comments or blank lines (--no-comments); --all-comments keeps all."""
    if keep_nested:
        # Nested types carry no comments in the rendered text: all there is, is already shown.
        return text
    lines = []
    for line in text.splitlines():
        body = line.split("#", 1)[0].rstrip()
        if body.strip():
            lines.append(body)
    return "\n".join(lines) + "\n"
