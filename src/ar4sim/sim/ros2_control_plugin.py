"""gz_ros2_control's plugin: a controller manager for a spawned robot, driven by the world.

A URDF that carries `<gazebo><plugin name="gz_ros2_control::GazeboSimROS2ControlPlugin">` with
`<parameters>` (controller files) and `<ros><namespace>` gets one ControllerManager: its
parameters come from the files' `controller_manager` section for that namespace, its hardware
is the MuJoCo-backed systems of `ar4sim.sim.hardware` bound to the robot, and its cycle runs at
its update_rate in simulated time as a BEFORE_STEP hook of the world.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ar4sim.sim.control_loop import ControlLoop
from ar4sim.sim.errors import SpawnError
from ar4sim.sim.hardware import sim_hardware
from ar4sim.sim.sdf import ModelInfo
from ar4sim.sim.world import HookHandle, HookStage, World

if TYPE_CHECKING:
    from ar4sim.control.controller_manager import ControllerManager
    from ar4sim.control.hardware.plugins import HardwareFactory
    from ar4sim.description.urdf import GazeboPlugin

# Plugin names of gz_ros2_control (Gazebo Sim) and its Ignition-era spelling.
PLUGIN_NAMES = (
    "gz_ros2_control::GazeboSimROS2ControlPlugin",
    "ign_ros2_control::IgnitionROS2ControlPlugin",
)
CONTROLLER_MANAGER_NAME = "controller_manager"


@dataclass(frozen=True)
class PluginConfig:
    """What the plugin block says: the ROS namespace and the controller parameter files."""

    namespace: str
    parameter_files: tuple[str, ...]


MakeManager = Callable[[str, "PluginConfig", dict[str, object], dict[str, "HardwareFactory"]], Any]
"""Build a robot's manager from (URDF, plugin config, manager parameters, hardware); return an
object whose `.manager` is the ControllerManager (a node that serves it, say)."""


@dataclass
class RobotControl:
    """A robot's controller manager, the world hook that drives it, and who serves it."""

    model: ModelInfo
    config: PluginConfig
    manager: ControllerManager
    loop: ControlLoop
    hook: HookHandle
    reset_hook: HookHandle
    owner: Any = None
    """What `make_manager` returned (None when the manager is bare)."""

    @property
    def node_name(self) -> str:
        """Return the manager's fully qualified node name, e.g. `/left/controller_manager`."""
        ns = self.config.namespace.rstrip("/")
        return f"{ns}/{CONTROLLER_MANAGER_NAME}"


def find_plugin(urdf: str) -> PluginConfig | None:
    """Return the gz_ros2_control plugin block of a URDF text, or None where it has none."""
    from ar4sim.description.urdf import parse_urdf

    plugins: tuple[GazeboPlugin, ...] = parse_urdf(urdf, "<robot_description>").gazebo_plugins
    for plugin in plugins:
        if plugin.name in PLUGIN_NAMES or "ros2_control" in plugin.filename:
            namespace = (plugin.namespace or "").strip()
            if namespace and not namespace.startswith("/"):
                namespace = "/" + namespace
            files = tuple(p.strip() for p in plugin.parameters if p and p.strip())
            return PluginConfig(namespace.rstrip("/"), files)
    return None


def manager_parameters(config: PluginConfig) -> dict[str, object]:
    """Return the controller manager's parameters from the plugin's files (later files win)."""
    from ar4sim.control.errors import ControlError
    from ar4sim.control.parameter_files import read_parameter_file

    fqn = f"{config.namespace}/{CONTROLLER_MANAGER_NAME}"
    values: dict[str, object] = {}
    for path in config.parameter_files:
        try:
            values.update(read_parameter_file(path, fqn))
        except ControlError as exc:
            raise SpawnError(f"gz_ros2_control parameters '{path}': {exc}") from exc
    # Each controller gets its section of the same files, as the plugin passes them on.
    for key in list(values):
        if key.endswith(".type"):
            name = key[: -len(".type")]
            values.setdefault(f"{name}.params_file", list(config.parameter_files))
    return values


def attach_controller_manager(
    world: World,
    model: ModelInfo,
    urdf: str,
    config: PluginConfig,
    make_manager: MakeManager | None = None,
) -> RobotControl:
    """Create the robot's controller manager with simulated hardware and hook it into the world.

    Without `make_manager` the manager is a bare ControllerManager (no graph).
    """
    from ar4sim.control.controller_manager import ControllerManager
    from ar4sim.control.errors import ControlError
    from ar4sim.control.hardware.component_parser import parse_joint_limits

    parameters = manager_parameters(config)
    hardware = sim_hardware(world, parse_joint_limits(urdf), model.joint_prefix)
    owner: Any = None
    try:
        if make_manager is None:
            manager = ControllerManager(
                urdf, parameters=parameters, hardware=hardware, namespace=config.namespace
            )
        else:
            owner = make_manager(urdf, config, parameters, hardware)
            manager = owner.manager
    except ControlError as exc:
        raise SpawnError(f"controller manager of '{model.name}': {exc}") from exc
    loop = ControlLoop(manager.cycle, manager.update_rate, f"{config.namespace}/controller_manager")
    hook = world.add_hook(HookStage.BEFORE_STEP, loop, loop.name, next_due_ns=loop.next_due_ns)
    reset_hook = world.add_hook(HookStage.RESET, loop.reset, f"{loop.name} reset")
    return RobotControl(model, config, manager, loop, hook, reset_hook, owner)


def detach_controller_manager(world: World, robot: RobotControl) -> None:
    """Stop driving the robot's manager and shut its owner down (when it has one)."""
    world.remove_hook(robot.hook)
    world.remove_hook(robot.reset_hook)
    shutdown = getattr(robot.owner, "shutdown", None)
    if shutdown is not None:
        shutdown()
