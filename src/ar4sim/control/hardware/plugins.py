"""Hardware plugins by the name a `<hardware><plugin>` tag gives, as factories."""

from __future__ import annotations

from collections.abc import Callable, Mapping

from ar4sim.control.errors import DescriptionError
from ar4sim.control.hardware.component import HardwareComponent
from ar4sim.control.hardware.generic_system import GenericSystem

HardwareFactory = Callable[[], HardwareComponent]

MOCK_GENERIC_SYSTEM = "mock_components/GenericSystem"


AR4_ARM = "annin_ar4_driver/ARHardwareInterface"
AR4_GRIPPER = "annin_ar4_driver/ARServoGripperHWInterface"


def _ar4_arm() -> HardwareComponent:
    # imported on use: the real-arm drivers pull in pyserial, which nothing else needs
    from ar4sim.control.hardware.ar4.arm import ARHardwareInterface

    return ARHardwareInterface()


def _ar4_gripper() -> HardwareComponent:
    from ar4sim.control.hardware.ar4.gripper import ARServoGripperHWInterface

    return ARServoGripperHWInterface()


def builtin_hardware() -> dict[str, HardwareFactory]:
    """Return the plugins that need no simulator: the mock system and the real AR4 drivers."""
    return {MOCK_GENERIC_SYSTEM: GenericSystem, AR4_ARM: _ar4_arm, AR4_GRIPPER: _ar4_gripper}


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
