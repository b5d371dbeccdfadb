"""Descriptions of what a launch runs (`launch.descriptions`)."""

from ar4sim.launch.descriptions.executable import Executable

__all__ = ["Executable"]
