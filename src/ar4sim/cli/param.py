"""`ar4sim param`: list, get, set, describe, load and dump, over the nodes' parameter services.

Syntax and output are those of `ros2 param`; `dump` prints a params file (`/node:` →
`ros__parameters:` → nested names) that `--params-file` reads back.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

from ar4sim.cli import _graph
from ar4sim.cli._graph import (
    EXIT_FAILURE,
    EXIT_OK,
    CommandFailedError,
    UsageError,
    command,
    print_line,
)
from ar4sim.cli.node import node_names, wait_for_node
from ar4sim.cli.service import call_service

if TYPE_CHECKING:
    from ar4sim.graph import Context, Node

DEFAULT_SERVICE_TIMEOUT_S = 5.0
"""How long to wait for a node's parameter services (ros2 waits as long)."""

# rcl_interfaces/msg/ParameterType value: (what `param get` prints before it, type name).
PARAMETER_LABELS: dict[int, tuple[str, str]] = {
    0: ("Parameter not set.", "not set"),
    1: ("Boolean value is:", "boolean"),
    2: ("Integer value is:", "integer"),
    3: ("Double value is:", "double"),
    4: ("String value is:", "string"),
    5: ("Byte values are:", "byte array"),
    6: ("Boolean values are:", "boolean array"),
    7: ("Integer values are:", "integer array"),
    8: ("Double values are:", "double array"),
    9: ("String values are:", "string array"),
}


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `param` verb and its sub-verbs."""
    parser = sub.add_parser("param", help="read and change node parameters (as `ros2 param`)")
    verbs = _graph.add_verb_parsers(parser, "param_verb")

    p = verbs.add_parser("list", help="print the parameter names of one node or of all")
    p.add_argument("node_name", nargs="?", help="full node name (default: every node)")
    p.add_argument("--filter", help="only names matching this regular expression")
    p.add_argument("--param-type", action="store_true", help="also print each type")
    p.add_argument("--include-hidden-nodes", action="store_true", help="hidden nodes too")
    _add_timeout(p)
    p.set_defaults(func=command(_list))

    p = verbs.add_parser("get", help="print a parameter's value")
    p.add_argument("node_name", help="full node name (e.g. '/left/controller_manager')")
    p.add_argument("parameter_name", help="parameter name (e.g. 'update_rate')")
    p.add_argument("--hide-type", action="store_true", help="print only the value")
    _add_timeout(p)
    p.set_defaults(func=command(_get))

    p = verbs.add_parser("set", help="set a parameter; VALUE is YAML (1, 2.5, true, [1, 2], text)")
    p.add_argument("node_name", help="full node name")
    p.add_argument("parameter_name", help="parameter name")
    p.add_argument("value", help="new value as YAML")
    _add_timeout(p)
    p.set_defaults(func=command(_set))

    p = verbs.add_parser("describe", help="print the type, description and limits of parameters")
    p.add_argument("node_name", help="full node name")
    p.add_argument("parameter_names", nargs="+", help="parameter names")
    _add_timeout(p)
    p.set_defaults(func=command(_describe))

    p = verbs.add_parser("load", help="set a node's parameters from a params file")
    p.add_argument("node_name", help="full node name")
    p.add_argument("parameter_file", help="params file (`/node: ros__parameters: ...`)")
    p.add_argument(
        "--no-use-wildcard",
        action="store_true",
        help="leave out the sections whose node pattern has a wildcard ('/**')",
    )
    _add_timeout(p)
    p.set_defaults(func=command(_load))

    p = verbs.add_parser("dump", help="print a node's parameters as a params file")
    p.add_argument("node_name", help="full node name")
    _add_timeout(p)
    p.set_defaults(func=command(_dump))


def _add_timeout(parser: argparse.ArgumentParser) -> None:
    _graph.add_timeout_argument(
        parser, "the node and its parameter services", default=DEFAULT_SERVICE_TIMEOUT_S
    )


# ---------------------------------------------------------------------- conversions


def value_from_text(text: str) -> Any:
    """Return the value `ros2 param set` makes of `text`: YAML scalars and lists, else the text."""
    import yaml

    from ar4sim.graph.parameters import ParameterError, ParameterType

    try:
        loaded = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    if isinstance(loaded, bool | int | float | str):
        return loaded
    if isinstance(loaded, list) and loaded:
        try:
            kind = ParameterType.from_value(loaded)
        except ParameterError:
            return text
        return loaded if kind is not ParameterType.BYTE_ARRAY else text
    return text


def value_fields(text: str) -> dict[str, Any]:
    """Return the rcl_interfaces/msg/ParameterValue fields `ros2 param set` sends for `text`."""
    from ar4sim.graph.parameters import Parameter, parameter_value_to_dict

    return parameter_value_to_dict(Parameter("value", value_from_text(text)))


def value_to_python(value: Any) -> Any:
    """Return the Python value of a ParameterValue message (None where not set)."""
    from ar4sim.graph.parameters import ParameterError, parameter_from_fields

    try:
        return parameter_from_fields("value", value).value
    except ParameterError as exc:
        raise CommandFailedError(
            f"the node answered a parameter value ar4sim cannot read: {exc}"
        ) from exc


def nest(flat: dict[str, Any]) -> dict[str, Any]:
    """Return dotted parameter names as nested mappings ('a.b': 1 → {'a': {'b': 1}})."""
    tree: dict[str, Any] = {}
    for name, value in flat.items():
        head, *rest = name.split(".")
        node = tree
        while rest:
            node = node.setdefault(head, {})
            head, *rest = rest
        node[head] = value
    return tree


# ------------------------------------------------------------------------- services


class _ParameterClient:
    """Calls to one node's parameter services."""

    def __init__(self, node: Node, target: str, timeout_s: float) -> None:
        self._node = node
        self._target = target.rstrip("/")
        self._timeout_s = timeout_s
        self._store = _graph.message_store()

    def call(self, service: str, values: dict[str, Any]) -> Any:
        """Return the response of `<node>/<service>` to a request filled from `values`."""
        type_name = f"rcl_interfaces/srv/{_SERVICE_TYPES[service]}"
        request = _graph.fill(self._store, f"{type_name}_Request", values, "request")
        name = f"{self._target}/{service}"
        client = self._node.create_client(type_name, name)
        try:
            try:
                _graph.wait_until(
                    lambda: True if client.service_is_ready() else None,
                    self._timeout_s,
                    f"parameter service {name}",
                    notice=f"waiting for the parameter service {name}",
                )
            except _graph.WaitTimeoutError as exc:
                raise _graph.WaitTimeoutError(
                    f"{exc} (is {self._target} a node with parameter services?)"
                ) from None
            return call_service(client, request, self._timeout_s)
        finally:
            self._node.destroy_client(client)

    def names(self) -> list[str]:
        """Return the sorted parameter names of the node."""
        response = self.call("list_parameters", {})
        return sorted(str(n) for n in response.result.names)

    def values(self, names: list[str]) -> list[Any]:
        """Return the ParameterValue messages of `names`."""
        return list(self.call("get_parameters", {"names": names}).values)

    def descriptors(self, names: list[str]) -> list[Any]:
        """Return the ParameterDescriptor messages of `names`."""
        return list(self.call("describe_parameters", {"names": names}).descriptors)

    def types(self, names: list[str]) -> dict[str, int]:
        """Return the ParameterType of each of `names`."""
        return {str(d.name): int(d.type) for d in self.descriptors(names)}


_SERVICE_TYPES = {
    "list_parameters": "ListParameters",
    "get_parameters": "GetParameters",
    "set_parameters": "SetParameters",
    "describe_parameters": "DescribeParameters",
}


def _absolute_node(name: str) -> str:
    return name if name.startswith("/") else "/" + name


def _session(ctx: Context) -> Node:
    return _graph.cli_node(ctx, "param")


@contextmanager
def _parameter_client(target: str, timeout_s: float) -> Iterator[_ParameterClient]:
    """Yield a client of node `target`'s parameter services once the graph shows the node."""
    with _graph.open_context(needs_store=True) as ctx:
        wait_for_node(ctx, target, timeout_s)
        node = _session(ctx)
        try:
            yield _ParameterClient(node, target, timeout_s)
        finally:
            node.destroy_node()


# ----------------------------------------------------------------------------- verbs


def _list(args: argparse.Namespace) -> int:
    pattern = None
    if args.filter is not None:
        try:
            pattern = re.compile(args.filter)
        except re.error as exc:
            raise UsageError(
                f"--filter '{args.filter}' is not a regular expression: {exc}"
            ) from None
    with _graph.open_context(needs_store=True) as ctx:
        if args.node_name:
            targets = [_absolute_node(args.node_name)]
            wait_for_node(ctx, targets[0], args.timeout)
        else:
            _graph.discover(ctx, _graph.DEFAULT_SPIN_TIME_S)
            targets = node_names(ctx, args.include_hidden_nodes)
        node = _session(ctx)
        failed = False
        try:
            for target in targets:
                client = _ParameterClient(node, target, args.timeout)
                try:
                    names = client.names()
                except _graph.CliError as exc:
                    if args.node_name:
                        raise
                    print(f"error: {exc}", file=sys.stderr, flush=True)
                    failed = True
                    continue
                if pattern is not None:
                    names = [n for n in names if pattern.match(n)]
                if not args.node_name and names:
                    print_line(f"{target}:")
                types = client.types(names) if args.param_type and names else {}
                for name in names:
                    if args.param_type:
                        kind = PARAMETER_LABELS.get(types.get(name, 0), ("", "unknown"))[1]
                        print_line(f"  {name} (type: {kind})")
                    else:
                        print_line(f"  {name}")
        finally:
            node.destroy_node()
    return EXIT_FAILURE if failed else EXIT_OK


def _get(args: argparse.Namespace) -> int:
    target = _absolute_node(args.node_name)
    with _parameter_client(target, args.timeout) as client:
        values = client.values([args.parameter_name])
    if not values or int(values[0].type) == 0:
        raise CommandFailedError(
            f"parameter '{args.parameter_name}' is not set on {target}"
            f" (`ar4sim param list {target}` lists its parameters)"
        )
    value = values[0]
    python = value_to_python(value)
    label = PARAMETER_LABELS[int(value.type)][0]
    print_line(str(python) if args.hide_type else f"{label} {python}")
    return EXIT_OK


def _set(args: argparse.Namespace) -> int:
    target = _absolute_node(args.node_name)
    parameter = {"name": args.parameter_name, "value": value_fields(args.value)}
    with _parameter_client(target, args.timeout) as client:
        response = client.call("set_parameters", {"parameters": [parameter]})
    result = response.results[0]
    reason = f": {result.reason}" if result.reason else ""
    if result.successful:
        print_line(f"Set parameter successful{reason}")
        return EXIT_OK
    print(f"Setting parameter failed{reason}", file=sys.stderr, flush=True)
    return EXIT_FAILURE


def describe_text(descriptor: Any) -> str:
    """Return a ParameterDescriptor as `ros2 param describe` prints it."""
    lines = [
        f"Parameter name: {descriptor.name}",
        f"  Type: {PARAMETER_LABELS.get(int(descriptor.type), ('', 'unknown'))[1]}",
    ]
    if descriptor.description:
        lines.append(f"  Description: {descriptor.description}")
    lines.append("  Constraints:")
    if descriptor.read_only:
        lines.append("    Read only: true")
    ranges = list(descriptor.floating_point_range) + list(descriptor.integer_range)
    if ranges:
        lines.append(f"    Min value: {ranges[0].from_value}")
        lines.append(f"    Max value: {ranges[0].to_value}")
        if ranges[0].step:
            lines.append(f"    Step: {ranges[0].step}")
    if descriptor.additional_constraints:
        lines.append(f"    Additional constraints: {descriptor.additional_constraints}")
    return "\n".join(lines)


def _describe(args: argparse.Namespace) -> int:
    target = _absolute_node(args.node_name)
    with _parameter_client(target, args.timeout) as client:
        wanted = list(args.parameter_names)
        descriptors = client.descriptors(wanted)
        # A node answers no descriptor at all when one name is unknown: say which.
        missing = (
            [] if len(descriptors) == len(wanted) else sorted(set(wanted) - set(client.names()))
        )
    if missing or len(descriptors) != len(wanted):
        raise CommandFailedError(
            f"parameter(s) {', '.join(missing or wanted)} not declared on {target}"
            f" (`ar4sim param list {target}` lists its parameters)"
        )
    for descriptor in descriptors:
        print_line(describe_text(descriptor))
    return EXIT_OK


def file_parameters(path: str, target: str, use_wildcard: bool) -> dict[str, Any]:
    """Return the parameters a params file gives node `target`, as `ros2 param load` reads it."""
    from ar4sim.graph.param_files import ParamFileError, load_params_file, parameters_for_node

    try:
        sections = load_params_file(path)
    except ParamFileError as exc:
        raise UsageError(str(exc)) from None
    if not use_wildcard:
        sections = {k: v for k, v in sections.items() if "*" not in k}
    found = parameters_for_node([sections], target)
    if not found:
        raise UsageError(
            f"{path} has no parameters for {target}; its sections: {', '.join(sections) or 'none'}"
        )
    return found


def _load(args: argparse.Namespace) -> int:
    from ar4sim.graph.parameters import Parameter, ParameterError, parameter_value_to_dict

    target = _absolute_node(args.node_name)
    values = file_parameters(args.parameter_file, target, not args.no_use_wildcard)
    try:
        parameters = [
            {"name": name, "value": parameter_value_to_dict(Parameter(name, value))}
            for name, value in values.items()
        ]
    except ParameterError as exc:
        raise UsageError(f"{args.parameter_file}: {exc}") from None
    with _parameter_client(target, args.timeout) as client:
        response = client.call("set_parameters", {"parameters": parameters})
    failed = False
    for name, result in zip(values, response.results, strict=False):
        reason = f": {result.reason}" if result.reason else ""
        if result.successful:
            print_line(f"Set parameter {name} successful{reason}")
        else:
            failed = True
            print(f"Set parameter {name} failed{reason}", file=sys.stderr, flush=True)
    return EXIT_FAILURE if failed else EXIT_OK


def _dump(args: argparse.Namespace) -> int:
    import yaml

    target = _absolute_node(args.node_name)
    with _parameter_client(target, args.timeout) as client:
        names = client.names()
        values = client.values(names) if names else []
    flat = {name: value_to_python(value) for name, value in zip(names, values, strict=False)}
    print_line(yaml.safe_dump({target: {"ros__parameters": nest(flat)}}, default_flow_style=False))
    return EXIT_OK
