"""Build a controller manager over mock hardware and step it in simulated time."""

from __future__ import annotations

from collections.abc import Mapping

from ar4sim.control.controller_manager import ControllerManager

from .ar4_urdf import ARM_JOINTS, ar4_urdf

JTC = "joint_trajectory_controller/JointTrajectoryController"


def jtc_params(**overrides: object) -> dict[str, object]:
    """Return AR4-driver-like trajectory controller parameters."""
    params: dict[str, object] = {
        "joints": list(ARM_JOINTS),
        "command_interfaces": ["position", "velocity"],
        "state_interfaces": ["position", "velocity"],
        "allow_nonzero_velocity_at_trajectory_end": True,
        "constraints.stopped_velocity_tolerance": 0.02,
        "constraints.goal_time": 0.0,
    }
    for j in ARM_JOINTS:
        params[f"constraints.{j}.trajectory"] = 0.2
        params[f"constraints.{j}.goal"] = 0.02
    params.update(overrides)
    return params


class Rig:
    """A manager whose loop the test advances by whole periods."""

    def __init__(
        self,
        controllers: Mapping[str, tuple[str, Mapping[str, object]]],
        urdf: str | None = None,
        rate: int = 100,
        activate: bool = True,
        hardware_params: dict[str, str] | None = None,
        gripper_params: dict[str, str] | None = None,
    ) -> None:
        params: dict[str, object] = {"update_rate": rate}
        params.update({f"{n}.type": t for n, (t, _) in controllers.items()})
        self.cm = ControllerManager(
            urdf or ar4_urdf(hardware_params=hardware_params, gripper_params=gripper_params),
            parameters=params,
            controller_parameters={n: p for n, (_, p) in controllers.items()},
        )
        self.time_s = 0.0
        for name in controllers:
            self.cm.load_controller(name)
            self.cm.configure_controller(name)
        if activate:
            result = self.cm.switch_controllers(list(controllers), [], strictness=2)
            assert result.ok, result.message
        self.step()

    def step(self, n: int = 1) -> None:
        """Run `n` cycles, advancing time by one period each."""
        for _ in range(n):
            self.cm.cycle(self.time_s, self.cm.period_s)
            self.time_s += self.cm.period_s

    def run_for(self, seconds: float) -> None:
        """Run cycles covering `seconds`."""
        self.step(round(seconds / self.cm.period_s))

    def state(self, joint: str, iface: str = "position") -> float:
        """Return a state interface's value."""
        return self.cm.resource_manager.loan_state_interface(f"{joint}/{iface}").get_value()

    def controller(self, name: str):  # type: ignore[no-untyped-def]
        """Return the controller object named `name`."""
        return self.cm.get(name).controller
