"""The controller manager's services: names relative to the manager node, and their types."""

from __future__ import annotations

_SRV = "controller_manager_msgs/srv/"

SERVICES: dict[str, str] = {
    "list_controllers": _SRV + "ListControllers",
    "list_controller_types": _SRV + "ListControllerTypes",
    "list_hardware_components": _SRV + "ListHardwareComponents",
    "list_hardware_interfaces": _SRV + "ListHardwareInterfaces",
    "load_controller": _SRV + "LoadController",
    "configure_controller": _SRV + "ConfigureController",
    "switch_controller": _SRV + "SwitchController",
    "unload_controller": _SRV + "UnloadController",
    "set_hardware_component_state": _SRV + "SetHardwareComponentState",
}

SET_PARAMETERS = ("set_parameters", "rcl_interfaces/srv/SetParameters")
DEFAULT_MANAGER_NAME = "controller_manager"


def manager_service(manager: str, service: str) -> str:
    """Return the full name of `service` of the manager node named `manager` (absolute)."""
    return f"{manager.rstrip('/')}/{service}"


def resolve_manager_name(manager: str, namespace: str) -> str:
    """Return `manager` made absolute: a relative name is put under `namespace`."""
    if manager.startswith("/"):
        return manager
    ns = namespace.rstrip("/")
    return f"{ns}/{manager}" if ns else f"/{manager}"
