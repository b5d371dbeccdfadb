"""A short scripted motion of every arm, so that a new user sees the arms move at once.

Each arm, as soon as its trajectory controller is active, gets one trajectory: a wave of the
base and shoulder out and back, mirrored on every other arm, ending where it started. Each new
browser page on the viewer gets the wave again, so that whoever opens the page sees it.
"""

from __future__ import annotations

from collections.abc import Sequence

from ar4sim.viewer.arm_commands import ArmCommands, claimed_joints, controller_of
from ar4sim.viewer.graph_feed import ControllerRow

ARM_JOINTS = tuple(f"joint_{i}" for i in range(1, 7))
# (joint_1 … joint_6 in rad, time from start in s): well inside the AR4's limits and speeds.
WAVE: tuple[tuple[tuple[float, ...], float], ...] = (
    ((0.6, 0.3, -0.3, 0.0, 0.5, 0.0), 2.0),
    ((-0.6, 0.5, -0.6, 0.5, 0.8, 0.5), 5.0),
    ((0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 8.0),
)


def demo_points(mirror: bool) -> list[tuple[tuple[float, ...], float]]:
    """Return the wave's points; a mirrored arm turns its base and wrist the other way."""
    if not mirror:
        return [(positions, at) for positions, at in WAVE]
    flip = (-1.0, 1.0, 1.0, -1.0, 1.0, -1.0)
    return [(tuple(f * p for f, p in zip(flip, positions, strict=True)), at)
            for positions, at in WAVE]


class DemoMotion:
    """Sends each arm its wave once, when its trajectory controller is active."""

    def __init__(self) -> None:
        self.sent: dict[str, str] = {}
        self._pages = 0

    def new_pages(self, pages: int) -> None:
        """Say how many pages are open now; a new one makes every arm wave again."""
        if pages > self._pages:
            self.sent.clear()
        self._pages = pages

    def tick(self, index: int, commands: ArmCommands,
             controllers: Sequence[ControllerRow]) -> None:
        """Send arm number `index` its wave if it is ready and has not had it yet."""
        namespace = commands.namespace
        if namespace in self.sent:
            return
        name = controller_of(controllers, "JointTrajectoryController", "")
        active = any(c.name == name and c.state == "active" for c in controllers)
        if not name or not active:
            return
        joints = claimed_joints(controllers, name) or list(ARM_JOINTS)
        if sorted(joints) != sorted(ARM_JOINTS):
            self.sent[namespace] = f"not an AR4 arm (joints {', '.join(joints)}); no wave"
            return
        status = commands.send_trajectory(controllers, ARM_JOINTS, demo_points(index % 2 == 1))
        if status.startswith("goal sent"):
            self.sent[namespace] = status
