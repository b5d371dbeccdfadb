"""The event that asks the launch to visit another launch description."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.event import Event

if TYPE_CHECKING:
    from ar4sim.launch.launch_description import LaunchDescription


class IncludeLaunchDescription(Event):
    """Visit `launch_description` (OnIncludeLaunchDescription answers it)."""

    name = "launch.events.IncludeLaunchDescription"

    def __init__(self, launch_description: LaunchDescription) -> None:
        self.launch_description = launch_description
