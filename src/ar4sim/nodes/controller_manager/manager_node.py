"""The `controller_manager` node: a `ControllerManager` on the graph.

It offers the manager's services (`~/list_controllers`, `~/load_controller`,
`~/switch_controller` …), creates one node per loaded controller in its own namespace, and takes
the robot description from its argument or from the `robot_description` topic (transient local,
first message only). It never drives the loop: the world calls `manager.cycle` (or `advance`)
in simulated time, or `start_wall_clock()` runs it standalone.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Mapping, Sequence
from typing import Any

from ar4sim.control.controller_manager import ControllerFailure, ControllerManager
from ar4sim.control.controller_types import BASE_CLASS, ControllerTypes
from ar4sim.control.errors import ControlError
from ar4sim.control.hardware.plugins import HardwareFactory
from ar4sim.control.lifecycle import LifecycleState
from ar4sim.control.wall_clock_driver import WallClockDriver
from ar4sim.nodes.controller_manager.controllers.base import ControllerNode
from ar4sim.nodes.controller_manager.controllers.catalog import controller_node
from ar4sim.nodes.controller_manager.conversions import stamp_s
from ar4sim.nodes.controller_manager.service_names import DEFAULT_MANAGER_NAME, SERVICES


def _flat_overrides(cli_args: Sequence[str], fqn: str) -> dict[str, Any]:
    from ar4sim.graph.ros_args import parse_ros_args

    return dict(parse_ros_args(list(cli_args)).parameter_overrides(fqn))


class ControllerManagerNode:
    """The manager node of one robot."""

    def __init__(
        self,
        graph: Any,
        robot_description: str | None = None,
        *,
        cli_args: Sequence[str] = (),
        name: str = DEFAULT_MANAGER_NAME,
        namespace: str = "",
        parameters: Mapping[str, Any] | None = None,
        hardware: Mapping[str, HardwareFactory] | None = None,
        controller_types: ControllerTypes | None = None,
    ) -> None:
        from ar4sim.graph import MultiThreadedExecutor, Node

        self.store = graph.store
        self.graph = graph
        self._cli_args = list(cli_args)
        self.node = Node(graph, name, namespace=namespace, cli_args=self._cli_args,
                         allow_undeclared_parameters=True,
                         automatically_declare_parameters_from_overrides=True)
        self.log = self.node.get_logger()
        self._own = dict(parameters or {})
        self._set_own_parameters()
        if not self.node.has_parameter("update_rate"):
            self.node.declare_parameter("update_rate", 100)
        self.manager = ControllerManager(
            parameters=self._node_parameters(),
            controller_parameters=self._controller_overrides,
            hardware=hardware,
            controller_types=controller_types,
            namespace=self.node.get_namespace(),
            # Under the node's own name, so each arm's loads and activations say whose they are.
            logger=logging.getLogger(f"ar4sim.{self.log.name}"),
        )
        self.manager.on_failure = self._report_failure
        self._controller_nodes: dict[str, ControllerNode] = {}
        self._lock = threading.Lock()
        self.description_ready = threading.Event()
        if robot_description:
            self._load_description(robot_description)
        else:
            from ar4sim.graph import QoSProfile
            from ar4sim.graph.qos import DurabilityPolicy

            qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
            self._description_sub = self.node.create_subscription(
                "std_msgs/msg/String", "robot_description", self._on_description, qos)
        for service, srv_type in SERVICES.items():
            self.node.create_service(srv_type, f"~/{service}", getattr(self, f"_srv_{service}"))
        self.executor = MultiThreadedExecutor(num_threads=4)
        self.executor.add_node(self.node)
        self._spin_thread: threading.Thread | None = None
        self._driver: WallClockDriver | None = None

    def _report_failure(self, failure: ControllerFailure) -> None:
        self.log.error(f"controller '{failure.name}' deactivated at t={failure.time_s:.3f} s: "
                       f"{failure.reason}")

    # parameters -----------------------------------------------------------------------------
    def _set_own_parameters(self) -> None:
        """Put the given parameters on the node, so that `ros2 param` shows what is used."""
        from ar4sim.graph import GraphError, Parameter

        for key, value in list(self._own.items()):
            try:
                if self.node.has_parameter(key):
                    self.node.set_parameters([Parameter(key, value)])
                else:
                    self.node.declare_parameter(key, value)
            except GraphError as exc:
                # an empty list has no parameter type: the manager still reads it from _own
                self.log.debug(f"parameter {key} kept off the node: {exc}")
            else:
                del self._own[key]

    def _node_parameters(self) -> dict[str, Any]:
        values: dict[str, Any] = dict(self._own)
        for name in self.node.parameter_store.names():
            values[name] = self.node.get_parameter(name).value
        return values

    def _controller_overrides(self, name: str) -> dict[str, Any]:
        return _flat_overrides(self._cli_args, self.manager.fully_qualified(name))

    def _on_description(self, msg: Any) -> None:
        if self.description_ready.is_set():
            return
        self._load_description(str(msg.data))

    def _load_description(self, urdf: str) -> None:
        try:
            self.manager.load_robot_description(urdf)
        except ControlError as exc:
            self.log.error(f"robot_description rejected: {exc}")
            return
        names = [r.info.name for r in self.manager.resource_manager.components()]
        self.log.info(f"hardware components: {', '.join(names) or '(none)'}")
        self.description_ready.set()

    # running --------------------------------------------------------------------------------
    def spin_in_background(self) -> None:
        """Serve the services and actions from executor threads."""
        if self._spin_thread is None:
            self._spin_thread = threading.Thread(target=self.executor.spin, daemon=True,
                                                 name=f"{self.node.get_name()}-executor")
            self._spin_thread.start()

    def start_wall_clock(self) -> None:
        """Drive the loop from the wall clock (standalone use, no world)."""
        if self._driver is None:
            self._driver = WallClockDriver(self.manager)
            self._driver.start()

    def shutdown(self) -> None:
        """Stop the loop driver and executor, destroy the controller nodes and the node."""
        if self._driver is not None:
            self._driver.stop()
            self._driver = None
        # deactivating ends every goal, so no action's execute callback is left waiting
        active = [r.name for r in self.manager.controllers() if r.state is LifecycleState.ACTIVE]
        if active:
            self.manager.switch_controllers([], active, strictness=2)
        with self._lock:
            nodes = list(self._controller_nodes.values())
        for cnode in nodes:
            cnode.wait_idle(1.0)
        self.executor.shutdown()
        if self._spin_thread is not None:
            self._spin_thread.join(timeout=2.0)
            self._spin_thread = None
        with self._lock:
            for cnode in self._controller_nodes.values():
                cnode.close()
            self._controller_nodes.clear()
        self.node.destroy_node()

    # controllers ----------------------------------------------------------------------------
    def load_controller(self, name: str, controller_type: str | None = None) -> None:
        """Load controller `name` and create its node; raise ControlError on failure."""
        self.manager.parameters.update(self._node_parameters())
        record = self.manager.load_controller(name, controller_type)
        from ar4sim.graph import Node

        # every declared parameter shows on the node (`ros2 param list`), except empty lists,
        # which have no parameter type
        overrides = {k: v for k, v in record.controller.params.items() if v != []}
        overrides.update(record.controller.raw_parameters)
        # ros2_control hands its own use_sim_time to every controller node
        overrides["use_sim_time"] = bool(self.node.get_parameter("use_sim_time").value)
        cnode = None
        try:
            cnode = Node(self.graph, name, namespace=self.node.get_namespace(),
                         parameter_overrides=overrides,
                         automatically_declare_parameters_from_overrides=True)
            built = controller_node(cnode, record.controller, self.store)
        except Exception as exc:  # the graph's errors, bad parameter values: report, undo
            if cnode is not None:
                cnode.destroy_node()
            self.manager.unload_controller(name)
            raise ControlError(f"cannot create the node of controller '{name}': {exc}") from exc
        with self._lock:
            self._controller_nodes[name] = built
        self.executor.add_node(cnode)

    def unload_controller(self, name: str) -> None:
        """Unload controller `name` and destroy its node."""
        self.manager.unload_controller(name)
        with self._lock:
            cnode = self._controller_nodes.pop(name, None)
        if cnode is not None:
            self.executor.remove_node(cnode.node)
            cnode.close()

    # services -------------------------------------------------------------------------------
    def _srv_list_controllers(self, request: Any, response: Any) -> Any:
        states = []
        for record in self.manager.controllers():
            commands, state_ifaces = self.manager.required_interfaces(record)
            states.append(self.store.new(
                "controller_manager_msgs/msg/ControllerState",
                name=record.name, state=record.state.label, type=record.type,
                update_rate=record.controller.update_rate,
                claimed_interfaces=list(record.claimed),
                required_command_interfaces=commands,
                required_state_interfaces=state_ifaces,
            ))
        response.controller = states
        return response

    def _srv_list_controller_types(self, request: Any, response: Any) -> Any:
        names = self.manager.types.names()
        response.types = names
        response.base_classes = [BASE_CLASS] * len(names)
        return response

    def _hardware_interface(self, name: str, command: bool) -> Any:
        rm = self.manager.resource_manager
        available = rm.is_command_available(name) if command else rm.is_state_available(name)
        return self.store.new("controller_manager_msgs/msg/HardwareInterface", name=name,
                              data_type="double", is_available=available,
                              is_claimed=command and rm.is_claimed(name))

    def _srv_list_hardware_components(self, request: Any, response: Any) -> Any:
        out = []
        for record in self.manager.resource_manager.components():
            state = self.store.new("lifecycle_msgs/msg/State", id=record.state.value,
                                   label=record.state.label)
            out.append(self.store.new(
                "controller_manager_msgs/msg/HardwareComponentState",
                name=record.info.name, type=record.info.type, is_async=record.info.is_async,
                rw_rate=self.manager.update_rate, class_type=record.info.plugin_name,
                plugin_name=record.info.plugin_name, state=state,
                command_interfaces=[self._hardware_interface(n, True)
                                    for n in record.command_interfaces],
                state_interfaces=[self._hardware_interface(n, False)
                                  for n in record.state_interfaces],
            ))
        response.component = out
        return response

    def _srv_list_hardware_interfaces(self, request: Any, response: Any) -> Any:
        rm = self.manager.resource_manager
        response.command_interfaces = [self._hardware_interface(n, True)
                                       for n in rm.command_interface_names()]
        response.state_interfaces = [self._hardware_interface(n, False)
                                     for n in rm.state_interface_names()]
        return response

    def _guarded(self, what: str, action: Any) -> bool:
        try:
            action()
        except ControlError as exc:
            self.log.error(f"{what}: {exc}")
            return False
        return True

    def _srv_load_controller(self, request: Any, response: Any) -> Any:
        name = str(request.name)
        response.ok = self._guarded(f"load_controller '{name}'",
                                    lambda: self.load_controller(name))
        return response

    def _srv_configure_controller(self, request: Any, response: Any) -> Any:
        name = str(request.name)
        response.ok = self._guarded(f"configure_controller '{name}'",
                                    lambda: self.manager.configure_controller(name))
        return response

    def _srv_unload_controller(self, request: Any, response: Any) -> Any:
        name = str(request.name)
        response.ok = self._guarded(f"unload_controller '{name}'",
                                    lambda: self.unload_controller(name))
        return response

    def _srv_switch_controller(self, request: Any, response: Any) -> Any:
        result = self.manager.switch_controllers(
            [str(n) for n in request.activate_controllers],
            [str(n) for n in request.deactivate_controllers],
            int(request.strictness), bool(request.activate_asap), stamp_s(request.timeout))
        if not result.ok:
            self.log.error(f"switch_controller failed: {result.message}")
        response.ok = result.ok
        if hasattr(response, "message"):
            response.message = result.message
        return response

    def _srv_set_hardware_component_state(self, request: Any, response: Any) -> Any:
        target_label = str(request.target_state.label)
        try:
            target = (LifecycleState.from_label(target_label) if target_label
                      else LifecycleState(int(request.target_state.id)))
            reached = self.manager.resource_manager.set_component_state(str(request.name),
                                                                        target)
            response.ok = reached is target
        except (ControlError, ValueError) as exc:
            self.log.error(f"set_hardware_component_state: {exc}")
            response.ok = False
            reached = LifecycleState.UNKNOWN
        response.state = self.store.new("lifecycle_msgs/msg/State", id=reached.value,
                                        label=reached.label)
        return response
