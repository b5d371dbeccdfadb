"""`ar4sim service`: list, type, find and call, with the syntax and output of `ros2 service`."""

from __future__ import annotations

import argparse
import time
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
    from ar4sim.graph import Context
    from ar4sim.graph.client import Client


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `service` verb and its sub-verbs."""
    parser = sub.add_parser("service", help="inspect and call services (as `ros2 service`)")
    verbs = _graph.add_verb_parsers(parser, "service_verb")

    p = verbs.add_parser("list", help="print the services of the graph")
    p.add_argument("-t", "--show-types", action="store_true", help="also print each type")
    p.add_argument("-c", "--count-services", action="store_true", help="print only how many")
    p.add_argument(
        "--include-hidden-services", action="store_true", help="list hidden services too"
    )
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_list))

    p = verbs.add_parser("type", help="print a service's type")
    p.add_argument("service_name", help="service name (e.g. '/add_two_ints')")
    _graph.add_timeout_argument(p, "the service", default=_graph.DEFAULT_SPIN_TIME_S)
    p.set_defaults(func=command(_type))

    p = verbs.add_parser("find", help="print the services of a service type")
    p.add_argument("service_type", help="service type (e.g. 'std_srvs/srv/Trigger')")
    p.add_argument("-c", "--count-services", action="store_true", help="print only how many")
    p.add_argument(
        "--include-hidden-services", action="store_true", help="find hidden services too"
    )
    _graph.add_spin_time_argument(p)
    p.set_defaults(func=command(_find))

    p = verbs.add_parser("call", help="call a service and print its response")
    p.add_argument("service_name", help="service name (e.g. '/add_two_ints')")
    p.add_argument("service_type", help="service type (e.g. 'example_interfaces/srv/AddTwoInts')")
    _graph.add_values_argument(p, "values", "{a: 1, b: 2}")
    p.add_argument(
        "-r", "--rate", type=_graph.positive_float, default=None, help="repeat the call at N Hz"
    )
    _graph.add_timeout_argument(p, "the server, and then for each response")
    p.set_defaults(func=command(_call))


def service_names_and_types(ctx: Context, include_hidden: bool) -> list[tuple[str, list[str]]]:
    """Return the (name, types) of the services the graph shows, hidden ones only if asked."""
    return [
        (name, types)
        for name, types in ctx.graph.service_names_and_types()
        if include_hidden or not _graph.is_hidden(name)
    ]


def _list(args: argparse.Namespace) -> int:
    with _graph.open_context() as ctx:
        _graph.discover(ctx, args.spin_time)
        services = service_names_and_types(ctx, args.include_hidden_services)
    if args.count_services:
        print_line(str(len(services)))
        return EXIT_OK
    for name, types in services:
        print_line(f"{name} [{', '.join(types)}]" if args.show_types else name)
    return EXIT_OK


def _find(args: argparse.Namespace) -> int:
    with _graph.open_context() as ctx:
        _graph.discover(ctx, args.spin_time)
        services = service_names_and_types(ctx, args.include_hidden_services)
    found = [name for name, types in services if args.service_type in types]
    if args.count_services:
        print_line(str(len(found)))
        return EXIT_OK
    for name in found:
        print_line(name)
    return EXIT_OK


def _type(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.service_name, "service")

    with _graph.open_context() as ctx:
        found = _graph.wait_for_name(
            lambda: dict(ctx.graph.service_names_and_types()).get(name),
            lambda: dict(ctx.graph.service_names_and_types()),
            "service",
            name,
            args.timeout,
            "`ar4sim service list` lists them",
        )
    for type_name in found:
        print_line(type_name)
    return EXIT_OK


def _call(args: argparse.Namespace) -> int:
    name = _graph.absolute_name(args.service_name, "service")
    store = _graph.message_store()
    type_name = _graph.resolve_type(store, args.service_type, "srv")
    values = _graph.parse_values(_graph.values_text(args, "values"), "VALUES")
    request = _graph.fill(store, f"{type_name}_Request", values, "VALUES")
    period_s = None if args.rate is None else 1.0 / args.rate
    with _graph.open_context(needs_store=True) as ctx:
        # Looked up before our own client is a service of that name.
        close = _graph.closest_text(name, dict(ctx.graph.service_names_and_types()))
        node = _graph.cli_node(ctx, "requester")
        try:
            client = node.create_client(type_name, name)
            started = time.monotonic()

            def ready() -> bool | None:
                _refuse_other_type(ctx, name, type_name)
                return True if client.service_is_ready() else None

            # A fresh session needs a moment to discover the graph (ros2 asks its daemon).
            _graph.settle(min(_graph.DEFAULT_SPIN_TIME_S, args.timeout or 1e9), ready)
            if not ready():
                # ros2's line, and where the name looks like a typo, what it may have meant.
                print_line(
                    "waiting for service to become available..." + (f" ({close})" if close else "")
                )
                left = None if args.timeout is None else args.timeout - (time.monotonic() - started)
                try:
                    _graph.wait_until(ready, left, f"server for {name}")
                except WaitTimeoutError:
                    raise WaitTimeoutError(
                        f"no server for {name} appeared within {float(args.timeout or 0.0)} s"
                    ) from None
            while True:
                print_line(f"requester: making request: {_graph.message_repr(request)}\n")
                last_call_s = time.monotonic()
                response = call_service(client, request, args.timeout)
                print_line(f"response:\n{_graph.message_repr(response)}\n")
                if period_s is None:
                    break
                time.sleep(max(0.0, last_call_s + period_s - time.monotonic()))
        finally:
            node.destroy_node()
    return EXIT_OK


def _refuse_other_type(ctx: Context, name: str, type_name: str) -> None:
    """Fail at once where the servers of `name` serve another type: no answer would ever come."""
    others = sorted({e.type_name for e in ctx.graph.service_servers(name)} - {type_name})
    if others:
        raise UsageError(
            f"service {name} is served as {', '.join(others)}, not {type_name}"
            f" (`ar4sim service type {name}` prints it)"
        )


def call_service(client: Client, request: Any, timeout_s: float | None) -> Any:
    """Return the response to `request`; a timeout or a server's error becomes a CliError."""
    from ar4sim.graph import ServiceCallError, ServiceTimeoutError

    try:
        # No --timeout: as long as the graph waits for any answer (its query timeout).
        return client.call(request, timeout_s=timeout_s)
    except ServiceTimeoutError as exc:
        raise WaitTimeoutError(
            f"no response from {client.service_name} arrived"
            + (f" within {float(timeout_s)} s" if timeout_s is not None else f": {exc}")
        ) from None
    except ServiceCallError as exc:
        raise CommandFailedError(str(exc)) from None
