"""Lifecycle states of controllers and hardware components, with the labels ROS 2 shows."""

from __future__ import annotations

from enum import Enum


class LifecycleState(Enum):
    """The primary states of a managed node; `value` is the lifecycle_msgs/State id."""

    UNKNOWN = 0
    UNCONFIGURED = 1
    INACTIVE = 2
    ACTIVE = 3
    FINALIZED = 4

    @property
    def label(self) -> str:
        """Return the lower-case label (`active`, `inactive` …) used by ListControllers."""
        return self.name.lower()

    @classmethod
    def from_label(cls, label: str) -> LifecycleState:
        """Return the state named `label` (case-insensitive), or raise ValueError listing them."""
        try:
            return cls[label.strip().upper()]
        except KeyError:
            valid = ", ".join(s.label for s in cls if s is not cls.UNKNOWN)
            raise ValueError(f"unknown lifecycle state '{label}'; valid: {valid}") from None
