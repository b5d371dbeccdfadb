"""`ar4sim control`: controller manager services, with the syntax and output of `ros2 control`.

Every sub-verb takes `-c/--controller-manager` (default `/controller_manager`) and waits up to
`--timeout` seconds for the manager's service; listings print one entry per line.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from ar4sim.cli import _graph
from ar4sim.cli._graph import EXIT_OK, CommandFailedError, WaitTimeoutError, command, print_line

if TYPE_CHECKING:
    from ar4sim.graph import Context

DEFAULT_TIMEOUT_S = 5.0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `control` verb and its sub-verbs."""
    parser = sub.add_parser("control", help="talk to controller managers (as `ros2 control`)")
    verbs = _graph.add_verb_parsers(parser, "control_verb")

    def add(name: str, help_text: str, func: Any) -> argparse.ArgumentParser:
        p = verbs.add_parser(name, help=help_text)
        p.add_argument(
            "-c",
            "--controller-manager",
            default="/controller_manager",
            help="name of the controller manager node (default: %(default)s)",
        )
        _graph.add_timeout_argument(p, "the controller manager", default=DEFAULT_TIMEOUT_S)
        p.set_defaults(func=command(func))
        return p

    p = add(
        "list_controllers", "print the loaded controllers: name, type, state", _list_controllers
    )
    p.add_argument(
        "-v", "--verbose", action="store_true", help="also print claimed and required interfaces"
    )
    add(
        "list_controller_types",
        "print the controller types and their base classes",
        _list_controller_types,
    )
    add(
        "list_hardware_components",
        "print the hardware components and their interfaces",
        _list_hardware_components,
    )
    add(
        "list_hardware_interfaces",
        "print the command and state interfaces",
        _list_hardware_interfaces,
    )
    p = add(
        "load_controller",
        "load a controller (its type from the manager's parameters)",
        _load_controller,
    )
    p.add_argument("controller_name")
    p.add_argument(
        "--set-state",
        choices=["inactive", "active"],
        help="then configure (inactive) or configure and activate (active)",
    )
    p = add(
        "set_controller_state",
        "configure, activate or deactivate a controller",
        _set_controller_state,
    )
    p.add_argument("controller_name")
    p.add_argument("state", choices=["inactive", "active"])
    p = add(
        "switch_controllers",
        "activate and deactivate controllers in one switch",
        _switch_controllers,
    )
    p.add_argument("--activate", nargs="*", default=[], help="controllers to activate")
    p.add_argument("--deactivate", nargs="*", default=[], help="controllers to deactivate")
    p.add_argument("--strict", action="store_true", help="fail the whole switch on any error")
    p.add_argument("--activate-asap", action="store_true", help="switch in the next cycle")
    p.add_argument(
        "--switch-timeout",
        type=_graph.positive_float,
        default=5.0,
        help="seconds the switch may take (default: %(default)s)",
    )
    p = add("unload_controller", "unload a controller", _unload_controller)
    p.add_argument("controller_name")
    p = add(
        "set_hardware_component_state",
        "move a hardware component through its lifecycle",
        _set_hardware_component_state,
    )
    p.add_argument("hardware_component_name")
    p.add_argument("state", choices=["unconfigured", "inactive", "active", "finalized"])


def _call(ctx: Context, args: argparse.Namespace, service: str, **fields: Any) -> Any:
    from ar4sim.graph import Node, ServiceCallError, ServiceTimeoutError
    from ar4sim.nodes.controller_manager.service_names import SERVICES, manager_service

    manager = _graph.absolute_name(args.controller_manager, "node")
    srv_type = SERVICES[service]
    node = Node(ctx, "_ar4sim_control")
    try:
        client = node.create_client(srv_type, manager_service(manager, service))
        _graph.wait_for_name(
            lambda: True if client.service_is_ready() else None,
            lambda: _managers(ctx),
            "controller manager",
            manager,
            args.timeout,
            "is it running? -c names it; `ar4sim node list` lists the nodes",
            f"controller manager {manager} not found: no service "
            f"{manager_service(manager, service)} within {args.timeout:g} s",
        )
        try:
            return client.call(client.new_request(**fields), timeout_s=args.timeout)
        except ServiceTimeoutError as exc:
            raise WaitTimeoutError(str(exc)) from exc
        except ServiceCallError as exc:
            raise CommandFailedError(str(exc)) from exc
    finally:
        node.destroy_node()


def _managers(ctx: Context) -> list[str]:
    """Return the controller managers the graph shows: the nodes serving list_controllers."""
    suffix = "/list_controllers"
    return [
        name.removesuffix(suffix)
        for name in ctx.graph.services()
        # Servers only: our own client has the name asked for.
        if name.endswith(suffix) and ctx.graph.service_servers(name)
    ]


def _with_graph(args: argparse.Namespace, service: str, **fields: Any) -> Any:
    with _graph.open_context(needs_store=True) as ctx:
        return _call(ctx, args, service, **fields)


def format_controllers(controllers: list[Any], verbose: bool = False) -> list[str]:
    """Return the lines `ros2 control list_controllers` prints: name, type, state."""
    if not controllers:
        return []
    wn = max(len(c.name) for c in controllers)
    wt = max(len(c.type) for c in controllers)
    lines = []
    for c in controllers:
        lines.append(f"{c.name:<{wn}}  {c.type:<{wt}}  {c.state}")
        if verbose:
            lines.append("\tclaimed interfaces:")
            lines += [f"\t\t{i}" for i in c.claimed_interfaces]
            lines.append("\trequired command interfaces:")
            lines += [f"\t\t{i}" for i in c.required_command_interfaces]
            lines.append("\trequired state interfaces:")
            lines += [f"\t\t{i}" for i in c.required_state_interfaces]
    return lines


def _interface_line(iface: Any, indent: str) -> str:
    flags = (" [available]" if iface.is_available else " [unavailable]") + (
        " [claimed]" if iface.is_claimed else " [unclaimed]"
    )
    return f"{indent}{iface.name}{flags}"


def _list_controllers(args: argparse.Namespace) -> int:
    response = _with_graph(args, "list_controllers")
    for line in format_controllers(list(response.controller), args.verbose):
        print_line(line)
    return EXIT_OK


def _list_controller_types(args: argparse.Namespace) -> int:
    response = _with_graph(args, "list_controller_types")
    width = max([len(t) for t in response.types] + [0])
    for ctype, base in zip(response.types, response.base_classes, strict=False):
        print_line(f"{ctype:<{width}}  {base}")
    return EXIT_OK


def _list_hardware_components(args: argparse.Namespace) -> int:
    response = _with_graph(args, "list_hardware_components")
    for k, comp in enumerate(response.component, start=1):
        print_line(f"Hardware Component {k}")
        print_line(f"\tname: {comp.name}")
        print_line(f"\ttype: {comp.type}")
        print_line(f"\tplugin name: {comp.plugin_name}")
        print_line(f"\tstate: id={comp.state.id} label={comp.state.label}")
        print_line("\tcommand interfaces")
        for iface in comp.command_interfaces:
            print_line(_interface_line(iface, "\t\t"))
        print_line("\tstate interfaces")
        for iface in comp.state_interfaces:
            print_line(_interface_line(iface, "\t\t"))
    return EXIT_OK


def _list_hardware_interfaces(args: argparse.Namespace) -> int:
    response = _with_graph(args, "list_hardware_interfaces")
    print_line("command interfaces")
    for iface in sorted(response.command_interfaces, key=lambda i: i.name):
        print_line(_interface_line(iface, "\t"))
    print_line("state interfaces")
    for iface in sorted(response.state_interfaces, key=lambda i: i.name):
        print_line(f"\t{iface.name}")
    return EXIT_OK


def _switch(
    ctx: Context,
    args: argparse.Namespace,
    activate: list[str],
    deactivate: list[str],
    strict: bool,
    asap: bool,
    timeout_s: float,
) -> Any:
    from ar4sim.nodes.controller_manager.conversions import duration_msg

    return _call(
        ctx,
        args,
        "switch_controller",
        activate_controllers=activate,
        deactivate_controllers=deactivate,
        strictness=2 if strict else 1,
        activate_asap=asap,
        timeout=duration_msg(_graph.message_store(), timeout_s),
    )


def _state_of(ctx: Context, args: argparse.Namespace, name: str) -> str:
    for c in _call(ctx, args, "list_controllers").controller:
        if c.name == name:
            return str(c.state)
    raise CommandFailedError(f"controller '{name}' is not loaded in {args.controller_manager}")


def _to_state(ctx: Context, args: argparse.Namespace, name: str, target: str) -> None:
    state = _state_of(ctx, args, name)
    if target == "inactive":
        if state == "unconfigured":
            if not _call(ctx, args, "configure_controller", name=name).ok:
                raise CommandFailedError(f"Error configuring {name}")
            print_line(f"Successfully configured {name}")
        elif state == "active":
            if not _switch(ctx, args, [], [name], True, True, 5.0).ok:
                raise CommandFailedError(f"Error deactivating {name}")
            print_line(f"Successfully deactivated {name}")
        else:
            raise CommandFailedError(f"cannot set {name} ({state}) to inactive")
    else:
        if state == "active":
            raise CommandFailedError(f"{name} is already active")
        if state == "unconfigured":
            _to_state(ctx, args, name, "inactive")
        if not _switch(ctx, args, [name], [], True, True, 5.0).ok:
            raise CommandFailedError(f"Error activating {name}")
        print_line(f"Successfully activated {name}")


def _load_controller(args: argparse.Namespace) -> int:
    with _graph.open_context(needs_store=True) as ctx:
        if not _call(ctx, args, "load_controller", name=args.controller_name).ok:
            raise CommandFailedError(
                f"Error loading controller {args.controller_name}, check "
                "the controller manager logs"
            )
        print_line(f"Successfully loaded controller {args.controller_name}")
        if args.set_state:
            _to_state(ctx, args, args.controller_name, args.set_state)
    return EXIT_OK


def _set_controller_state(args: argparse.Namespace) -> int:
    with _graph.open_context(needs_store=True) as ctx:
        _to_state(ctx, args, args.controller_name, args.state)
    return EXIT_OK


def _switch_controllers(args: argparse.Namespace) -> int:
    with _graph.open_context(needs_store=True) as ctx:
        response = _switch(
            ctx,
            args,
            args.activate,
            args.deactivate,
            args.strict,
            args.activate_asap,
            args.switch_timeout,
        )
    if not response.ok:
        raise CommandFailedError(
            "Error switching controllers, check the controller manager "
            f"logs: {getattr(response, 'message', '')}"
        )
    print_line("Successfully switched controllers")
    return EXIT_OK


def _unload_controller(args: argparse.Namespace) -> int:
    if not _with_graph(args, "unload_controller", name=args.controller_name).ok:
        raise CommandFailedError(
            f"Error unloading controller {args.controller_name}, check the controller manager logs"
        )
    print_line(f"Successfully unloaded controller {args.controller_name}")
    return EXIT_OK


def _set_hardware_component_state(args: argparse.Namespace) -> int:
    store = _graph.message_store()
    target = store.new("lifecycle_msgs/msg/State", label=args.state)
    response = _with_graph(
        args, "set_hardware_component_state", name=args.hardware_component_name, target_state=target
    )
    if not response.ok:
        raise CommandFailedError(
            f"Error setting {args.hardware_component_name} to {args.state}: it is "
            f"{response.state.label or 'unknown'} (check the controller manager logs)"
        )
    print_line(f"Successfully set {args.hardware_component_name} to state {args.state}")
    return EXIT_OK
