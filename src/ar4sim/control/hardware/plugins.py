"""Hardware plugins by the name a `<hardware><plugin>` tag gives, as factories."""

from __future__ import annotations

from collections.abc import Callable, Mapping

from ar4sim.control.errors import DescriptionError
from ar4sim.control.hardware.component import HardwareComponent
from ar4sim.control.hardware.generic_system import GenericSystem

HardwareFactory = Callable[[], HardwareComponent]

MOCK_GENERIC_SYSTEM = "mock_components/GenericSystem"


def builtin_hardware() -> dict[str, HardwareFactory]:
    """Return the plugins that need no simulator: the mock generic system."""
    return {MOCK_GENERIC_SYSTEM: GenericSystem}


def create_component(plugin_name: str, factories: Mapping[str, HardwareFactory]) -> (
    HardwareComponent
):
    """Return a new component for `plugin_name`, or raise listing the plugins that exist."""
    factory = factories.get(plugin_name)
    if factory is None:
        known = ", ".join(sorted(factories)) or "(none)"
        raise DescriptionError(
            f"no hardware plugin '{plugin_name}'; available: {known} "
            "(a simulated world adds gz_ros2_control/GazeboSimSystem)"
        )
    return factory()
