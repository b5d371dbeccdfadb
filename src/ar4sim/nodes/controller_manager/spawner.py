"""`ros2 run controller_manager spawner`: load, configure and activate controllers on a manager.

Waits for the manager's services (for `--controller-manager-timeout` seconds, 0 = forever),
skips a controller already loaded, passes `-p` parameter files as `<name>.params_file` (and the
file's `type` as `<name>.type`), then loads, configures and — unless `--inactive` or
`--load-only` — activates with a STRICT switch, one by one or all at once with
`--activate-as-group`. With `--unload-on-kill` it stays until stopped, then deactivates and
unloads what it started. Exit code 0 on success, 1 on any failure, with the reason logged.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.nodes.controller_manager.load_turns import LoadTurns, turns_for
from ar4sim.nodes.controller_manager.service_names import (
    DEFAULT_MANAGER_NAME,
    SERVICES,
    SET_PARAMETERS,
    manager_service,
    resolve_manager_name,
)

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext

STRICT = 2
EXIT_OK = 0
EXIT_FAILURE = 1
NAMED_ARGS = ("controller_name", "controller_manager", "params_file")
_WAIT_LOG_PERIOD_S = 10.0
_CALL_TRIES = 3


class SpawnerError(Exception):
    """The spawner cannot do what it was asked; the message says why and what to do."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise SpawnerError(f"spawner: {message}\n{self.format_usage()}")


def build_parser() -> argparse.ArgumentParser:
    """Return the spawner's argument parser (the options of Jazzy's spawner)."""
    p = _Parser(prog="spawner", description="Load, configure and activate controllers.")
    p.add_argument("controller_names", nargs="*", help="names of the controllers")
    p.add_argument("-c", "--controller-manager", default=DEFAULT_MANAGER_NAME,
                   help="name of the controller manager node (relative names are put in the "
                        "spawner's namespace)")
    p.add_argument("-p", "--param-file", action="append", default=[],
                   help="controller parameter file (repeatable)")
    p.add_argument("-n", "--namespace", default="", help="namespace of the manager (deprecated)")
    p.add_argument("--load-only", action="store_true", help="only load the controllers")
    p.add_argument("--inactive", action="store_true", help="load and configure, do not activate")
    p.add_argument("-u", "--unload-on-kill", action="store_true",
                   help="stay until stopped, then deactivate and unload the controllers")
    p.add_argument("--controller-manager-timeout", type=float, default=0.0,
                   help="seconds to wait for the manager (0 = forever)")
    p.add_argument("--switch-timeout", type=float, default=5.0,
                   help="seconds a switch may take")
    p.add_argument("--service-call-timeout", type=float, default=10.0,
                   help="seconds to wait for each service response")
    p.add_argument("--activate-as-group", action="store_true",
                   help="activate all controllers in one switch")
    p.add_argument("--switch-asap", dest="switch_asap", action="store_true", default=True,
                   help="switch in the next control cycle (default)")
    p.add_argument("--no-switch-asap", dest="switch_asap", action="store_false",
                   help="switch outside the control cycle")
    p.add_argument("--controller-ros-args", action="append", default=[],
                   help="ROS arguments for the controller nodes (not supported; ignored)")
    return p


def parse_arguments(argv: Sequence[str], named_args: dict[str, str] | None = None) -> (
    argparse.Namespace
):
    """Return the spawner's options from `argv` (ROS args removed) and XML `<arg>`s."""
    from ar4sim.graph.ros_args import remove_ros_args

    args = build_parser().parse_args(remove_ros_args(list(argv)))
    named = dict(named_args or {})
    unknown = sorted(set(named) - set(NAMED_ARGS))
    if unknown:
        raise SpawnerError(f"spawner: unknown <arg> name(s) {unknown}; valid: "
                           + ", ".join(NAMED_ARGS))
    if named.get("controller_name"):
        args.controller_names.append(named["controller_name"])
    if named.get("controller_manager"):
        args.controller_manager = named["controller_manager"]
    if named.get("params_file"):
        args.param_file.append(named["params_file"])
    if not args.controller_names:
        raise SpawnerError("spawner: name at least one controller (e.g. spawner "
                           "joint_state_broadcaster)")
    for option in ("controller_manager_timeout", "switch_timeout", "service_call_timeout"):
        if getattr(args, option) < 0:
            raise SpawnerError(f"spawner: --{option.replace('_', '-')} must be ≥ 0")
    return args


def controller_sections(path: str, controller_fqn: str) -> dict[str, Any] | None:
    """Return the parameters file `path` gives the controller node, or None when no section."""
    from ar4sim.graph import GraphError
    from ar4sim.graph.param_files import load_params_file, node_pattern_matches

    try:
        sections = load_params_file(path)
    except GraphError as exc:
        raise SpawnerError(f"--param-file {path}: {exc}") from exc
    found: dict[str, Any] | None = None
    for pattern, params in sections.items():
        if node_pattern_matches(pattern, controller_fqn):
            found = {**(found or {}), **params}
    return found


class Spawner:
    """One spawner run against one manager."""

    def __init__(
        self, node: Any, args: argparse.Namespace, run: RunContext, turn: tuple[LoadTurns, int]
    ) -> None:
        self.node = node
        self.args = args
        self.run = run
        self.store = node.context.store
        self.log = node.get_logger()
        namespace = args.namespace or node.get_namespace()
        self.manager = resolve_manager_name(args.controller_manager, namespace)
        self._clients: dict[str, Any] = {}
        self._turns, self._ticket = turn

    def release_turn(self) -> None:
        """Let the next spawner of this manager load (done after loading, and on every exit)."""
        self._turns.release(self._ticket)

    def _client(self, service: str, srv_type: str) -> Any:
        if service not in self._clients:
            self._clients[service] = self.node.create_client(
                srv_type, manager_service(self.manager, service))
        return self._clients[service]

    def _wait(self, client: Any, service: str) -> None:
        timeout = self.args.controller_manager_timeout
        full = manager_service(self.manager, service)
        started = time.monotonic()
        next_log = started + _WAIT_LOG_PERIOD_S
        while not self.run.shutdown.is_set():
            if client.wait_for_service(0.2):
                return
            now = time.monotonic()
            if timeout > 0 and now - started >= timeout:
                raise SpawnerError(
                    f"Could not contact service {full} within {timeout:g} s: is the controller "
                    f"manager '{self.manager}' running? (-c names it)")
            if now >= next_log:
                self.log.info(f"waiting for service {full} ...")
                next_log = now + _WAIT_LOG_PERIOD_S
        raise SpawnerError("stopped while waiting for the controller manager")

    def call(self, service: str, wait_only: bool = False, **fields: Any) -> Any:
        """Call manager service `service` with request `fields`; return the response.

        With `wait_only`, return None once the service is there, calling nothing.
        """
        srv_type = SERVICES[service] if service in SERVICES else SET_PARAMETERS[1]
        client = self._client(service, srv_type)
        self._wait(client, service)
        if wait_only:
            return None
        from ar4sim.graph import ServiceCallError, ServiceTimeoutError

        request = client.new_request(**fields)
        for _ in range(_CALL_TRIES):
            try:
                return client.call(request, timeout_s=self.args.service_call_timeout)
            except ServiceTimeoutError:
                self.log.warning(f"no response from {manager_service(self.manager, service)}, "
                                 "retrying")
            except ServiceCallError as exc:
                raise SpawnerError(f"calling {manager_service(self.manager, service)} failed: "
                                   f"{exc}") from exc
        raise SpawnerError(f"no response from {manager_service(self.manager, service)} after "
                           f"{_CALL_TRIES} tries of {self.args.service_call_timeout:g} s")

    def set_manager_parameters(self, values: dict[str, Any]) -> None:
        """Set parameters on the manager node (`<name>.params_file`, `<name>.type`)."""
        from ar4sim.graph.parameters import Parameter, parameter_to_msg

        msgs = [parameter_to_msg(self.store, Parameter(k, v)) for k, v in values.items()]
        response = self.call(SET_PARAMETERS[0], parameters=msgs)
        failed = [f"{k}: {r.reason}" for k, r in zip(values, response.results, strict=False)
                  if not r.successful]
        if failed:
            raise SpawnerError("the controller manager refused parameters: " + "; ".join(failed))

    def loaded(self) -> dict[str, str]:
        """Return name → state of the controllers the manager has loaded."""
        return {c.name: c.state for c in self.call("list_controllers").controller}

    def load(self, name: str) -> None:
        """Load controller `name` (passing parameter files), unless it is loaded already."""
        if name in self.loaded():
            self.log.warning(f"Controller already loaded, skipping load_controller: {name}")
            return
        files, ctype = [], None
        fqn = f"{self.manager.rsplit('/', 1)[0]}/{name}"
        for path in self.args.param_file:
            section = controller_sections(path, fqn)
            if section is None:
                self.log.warning(f"parameter file {path} has no section for {fqn}")
                continue
            files.append(path)
            if isinstance(section.get("type"), str):
                ctype = section["type"]
        params: dict[str, Any] = {}
        if files:
            params[f"{name}.params_file"] = files
        if ctype:
            params[f"{name}.type"] = ctype
        if params:
            self.set_manager_parameters(params)
        if not self.call("load_controller", name=name).ok:
            raise SpawnerError(f"Failed loading controller {name} (see the controller manager's "
                               "log: is '<name>.type' set in its parameters?)")
        self.log.info(f"Loaded {name}")

    def configure(self, name: str) -> None:
        """Configure controller `name`."""
        if not self.call("configure_controller", name=name).ok:
            raise SpawnerError(f"Failed to configure controller {name}")

    def switch(self, activate: list[str], deactivate: list[str]) -> None:
        """Switch with STRICT strictness; raise on failure."""
        from ar4sim.nodes.controller_manager.conversions import duration_msg

        response = self.call(
            "switch_controller", activate_controllers=activate,
            deactivate_controllers=deactivate, strictness=STRICT,
            activate_asap=self.args.switch_asap,
            timeout=duration_msg(self.store, self.args.switch_timeout))
        if not response.ok:
            what = "activate" if activate else "deactivate"
            raise SpawnerError(f"Failed to {what} controller(s) {activate or deactivate}: "
                               f"{getattr(response, 'message', '')}")

    def spawn(self) -> None:
        """Do the whole run."""
        names = list(self.args.controller_names)
        self.call("load_controller", wait_only=True)
        if not self._turns.wait_turn(self._ticket, self.run.shutdown):
            raise SpawnerError("stopped while waiting for the spawners started before this one")
        for index, name in enumerate(names):
            self.load(name)
            if index == len(names) - 1:
                self.release_turn()
            if self.args.load_only:
                continue
            state = self.loaded().get(name, "")
            if state == "unconfigured":
                self.configure(name)
            if not self.args.inactive and not self.args.activate_as_group and state != "active":
                self.switch([name], [])
                self.log.info(f"Configured and activated {name}")
        if self.args.activate_as_group and not self.args.inactive and not self.args.load_only:
            current = self.loaded()
            pending = [n for n in names if current.get(n) != "active"]
            if pending:
                self.switch(pending, [])
                self.log.info(f"Activated {pending} as a group")

    def unload_on_kill(self) -> None:
        """Wait until stopped, then deactivate and unload the controllers."""
        self.run.shutdown.wait()
        names = list(self.args.controller_names)
        self.run.shutdown.clear()  # the calls below need the waits to work again
        try:
            active = [n for n in names if self.loaded().get(n) == "active"]
            if active and not self.args.inactive:
                self.switch([], active)
            for name in names:
                if not self.call("unload_controller", name=name).ok:
                    raise SpawnerError(f"Failed to unload controller {name}")
            self.log.info(f"Deactivated and unloaded {names}")
        finally:
            self.run.shutdown.set()


def main(run: RunContext) -> int:
    """Run the spawner; return 0 on success, 1 on failure."""
    from ar4sim.graph import Node

    try:
        args = parse_arguments(run.argv, run.named_args)
    except SpawnerError as exc:
        print(str(exc))
        return EXIT_FAILURE
    turns, ticket = run.prepared if run.prepared is not None else _take_turn(args, run)
    try:
        node = Node(run.graph, f"spawner_{args.controller_names[0]}", cli_args=run.argv)
    except BaseException:
        turns.release(ticket)
        raise
    try:
        spawner = Spawner(node, args, run, (turns, ticket))
        spawner.spawn()
        if args.unload_on_kill:
            spawner.unload_on_kill()
        return EXIT_OK
    except SpawnerError as exc:
        node.get_logger().error(str(exc))
        return EXIT_FAILURE
    finally:
        turns.release(ticket)
        node.destroy_node()


def prepare(run: RunContext) -> None:
    """Take this spawner's turn to load, in the order the launch starts its spawners.

    Called in the launch's thread before main's thread starts: threads started one after
    another reach main in any order, the launch's calls here come in its own order.
    """
    try:
        args = parse_arguments(run.argv, run.named_args)
    except SpawnerError:
        return  # main says what is wrong
    run.prepared = _take_turn(args, run)


def _take_turn(args: argparse.Namespace, run: RunContext) -> tuple[LoadTurns, int]:
    manager = resolve_manager_name(args.controller_manager, _namespace(args, run.argv))
    turns = turns_for(run.graph, manager)
    return turns, turns.take_ticket()


def _namespace(args: argparse.Namespace, argv: Sequence[str]) -> str:
    """Return the namespace the spawner's node will have: `-n`, else what its ROS args say."""
    if args.namespace:
        return str(args.namespace)
    from ar4sim.graph.errors import GraphError
    from ar4sim.graph.ros_args import parse_ros_args

    try:
        ros_args = parse_ros_args(list(argv))
    except GraphError:
        return "/"  # the node itself says what is wrong with them
    node_name = ros_args.remapped_node_name(f"spawner_{args.controller_names[0]}")
    return ros_args.remapped_namespace("/", node_name)
