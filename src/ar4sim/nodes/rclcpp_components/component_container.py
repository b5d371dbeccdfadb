"""`rclcpp_components component_container`: load nodes into one process on request.

ROS 2's container loads C++ component classes through the composition_interfaces services
`~/_container/load_node`, `~/_container/unload_node` and `~/_container/list_nodes`. This one
answers the same services and loads, as the Python equivalent, ar4sim's registered
executables: the request's plugin names an executable of its package (`talker`, or
`demo_nodes::talker`), which then runs in a thread of this process on this process's graph,
with the request's name, namespace, remaps and parameters. A plugin that is not a registered
executable (a C++ class such as `composition::Talker`) is refused, naming what can be loaded.
"""

from __future__ import annotations

import os
import tempfile
import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.graph import Node
    from ar4sim.nodes.registry import Executable, ExecutableRegistry, RunContext

STOP_TIMEOUT_S = 5.0
"""How long an unloaded node's thread may take to end before it is left behind."""
NAME_WAIT_S = 2.0
"""How long a load waits for a node without a requested name to appear, to learn its name."""


@dataclass
class _Loaded:
    full_name: str
    run: RunContext
    thread: threading.Thread
    params_file: str | None


def resolve_plugin(registry: ExecutableRegistry, package: str, plugin: str) -> Executable:
    """Return the registered executable `plugin` of `package` names; ValueError saying why not.

    `plugin` is an executable name (`talker`) or `package::executable`, as C++ plugins are
    spelt.
    """
    name = plugin
    if "::" in plugin:
        scope, _, name = plugin.rpartition("::")
        if scope != package:
            name = plugin  # a C++ class of another namespace: no match below
    if (package, name) in registry:
        return registry.get(package, name)
    offered = registry.executables(package)
    where = (
        f"package '{package}' has: {', '.join(offered)}"
        if offered
        else f"package '{package}' has no registered executables; packages that have: "
        f"{', '.join(registry.packages())}"
    )
    raise ValueError(
        f"cannot load plugin '{plugin}' of package '{package}': this container loads ar4sim's "
        f"registered executables as composable nodes (not C++ component classes); {where}"
    )


def _value(parameter_msg: Any) -> Any:
    from ar4sim.graph.parameters import parameter_from_fields

    return parameter_from_fields(parameter_msg.name, parameter_msg.value).value


class ComponentContainer:
    """The services of one container node and the composable nodes it has loaded."""

    def __init__(self, node: Node, run: RunContext, registry: ExecutableRegistry) -> None:
        self.node = node
        self.run = run
        self.registry = registry
        self._lock = threading.Lock()
        self._loaded: dict[int, _Loaded] = {}
        self._next_id = 1
        node.create_service(
            "composition_interfaces/srv/LoadNode", "~/_container/load_node", self._load
        )
        node.create_service(
            "composition_interfaces/srv/UnloadNode", "~/_container/unload_node", self._unload
        )
        node.create_service(
            "composition_interfaces/srv/ListNodes", "~/_container/list_nodes", self._list
        )

    # -- the services ----------------------------------------------------------------------
    def _load(self, request: Any, response: Any) -> Any:
        try:
            entry = resolve_plugin(self.registry, request.package_name, request.plugin_name)
            unique_id, full_name = self.load(entry, request)
        except (ValueError, OSError) as exc:
            response.success = False
            response.error_message = str(exc)
            self.node.get_logger().error(str(exc))
            return response
        response.success = True
        response.full_node_name = full_name
        response.unique_id = unique_id
        self.node.get_logger().info(f"Loaded node '{full_name}' ({entry.target})")
        return response

    def _unload(self, request: Any, response: Any) -> Any:
        with self._lock:
            loaded = self._loaded.pop(int(request.unique_id), None)
        if loaded is None:
            response.success = False
            response.error_message = f"no node with unique_id {request.unique_id} is loaded"
            return response
        self._stop(loaded)
        response.success = True
        return response

    def _list(self, request: Any, response: Any) -> Any:
        with self._lock:
            items = sorted(self._loaded.items())
        response.full_node_names = [loaded.full_name for _, loaded in items]
        response.unique_ids = [unique_id for unique_id, _ in items]
        return response

    # -- loading ---------------------------------------------------------------------------
    def load(self, entry: Executable, request: Any) -> tuple[int, str]:
        """Start `entry` as the node `request` describes; return its id and full name."""
        from ar4sim.nodes.registry import RunContext

        namespace = request.node_namespace or ""
        argv = ["--ros-args"]
        if request.node_name:
            argv += ["-r", f"__node:={request.node_name}"]
        if namespace and namespace != "/":
            argv += ["-r", f"__ns:={namespace}"]
        for rule in request.remap_rules:
            argv += ["-r", rule]
        params_file = self._params_file(request.parameters)
        if params_file is not None:
            argv += ["--params-file", params_file]
        for extra in request.extra_arguments:
            # Nodes of one process always share messages in process; nothing else is read.
            if extra.name != "use_intra_process_comms":
                self.node.get_logger().warning(
                    f"extra argument '{extra.name}' is not one this container reads "
                    "(it reads use_intra_process_comms); ignored"
                )
        run = RunContext(argv=argv, graph=self.run.graph)
        entry.prepare_run(run)
        before = {id(n) for n in self.run.graph.nodes()}
        main = entry.load()
        thread = threading.Thread(
            target=self._main, args=(main, run), name=f"component:{entry.name}", daemon=True
        )
        thread.start()
        full_name = self._full_name(request, before, run, thread)
        with self._lock:
            unique_id = self._next_id
            self._next_id += 1
            self._loaded[unique_id] = _Loaded(full_name, run, thread, params_file)
        return unique_id, full_name

    def _main(self, main: Any, run: RunContext) -> None:
        try:
            main(run)
        except Exception as exc:  # a failing component must not take the container down
            self.node.get_logger().error(f"a loaded node failed: {type(exc).__name__}: {exc}")

    def _full_name(
        self, request: Any, before: set[int], run: RunContext, thread: threading.Thread
    ) -> str:
        """Return the loaded node's full name: as requested, else as it appears on the graph."""
        namespace = request.node_namespace or "/"
        if request.node_name:
            return namespace.rstrip("/") + "/" + request.node_name
        run.ready.wait(NAME_WAIT_S)
        for node in self.run.graph.nodes():
            if id(node) not in before and node is not self.node:
                return str(node.get_fully_qualified_name())
        if not thread.is_alive():
            raise ValueError(f"plugin '{request.plugin_name}' ended before it made a node")
        return namespace.rstrip("/") + "/" + request.plugin_name.rpartition("::")[2]

    def _params_file(self, parameters: Any) -> str | None:
        import yaml

        if not parameters:
            return None
        values = {p.name: _value(p) for p in parameters}
        handle = tempfile.NamedTemporaryFile(
            "w", prefix="component_params_", suffix=".yaml", delete=False, encoding="utf-8"
        )
        with handle:
            yaml.safe_dump({"/**": {"ros__parameters": values}}, handle)
        return handle.name

    def _stop(self, loaded: _Loaded) -> None:
        loaded.run.shutdown.set()
        loaded.thread.join(STOP_TIMEOUT_S)
        if loaded.thread.is_alive():
            self.node.get_logger().warning(
                f"node '{loaded.full_name}' did not stop within {STOP_TIMEOUT_S} s; left behind"
            )
        if loaded.params_file is not None:
            try:
                os.unlink(loaded.params_file)
            except FileNotFoundError:
                pass

    def stop_all(self) -> None:
        """Stop every loaded node."""
        with self._lock:
            loaded, self._loaded = list(self._loaded.values()), {}
        for item in loaded:
            self._stop(item)


def main(run: RunContext) -> int:
    """Serve the container's services until shutdown, then stop the loaded nodes."""
    from ar4sim.graph import Node
    from ar4sim.nodes.catalog import default_registry
    from ar4sim.nodes.demo_nodes.spin import spin_until_shutdown

    node = Node(run.graph, "ComponentManager", cli_args=run.argv)
    container = ComponentContainer(node, run, default_registry())
    try:
        return spin_until_shutdown(node, run)
    finally:
        container.stop_all()
