"""A trajectory as plain data: joint names, points, start stamp (seconds; 0 = "start now")."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class TrajectoryPoint:
    """One point; an empty list means the field is not given. Units: rad (m), /s, /s², N(m)."""

    positions: list[float] = field(default_factory=list)
    velocities: list[float] = field(default_factory=list)
    accelerations: list[float] = field(default_factory=list)
    effort: list[float] = field(default_factory=list)
    time_from_start_s: float = 0.0

    def copy(self) -> TrajectoryPoint:
        """Return an independent copy."""
        return TrajectoryPoint(
            list(self.positions),
            list(self.velocities),
            list(self.accelerations),
            list(self.effort),
            self.time_from_start_s,
        )


@dataclass
class JointTrajectory:
    """`trajectory_msgs/JointTrajectory` in seconds: `stamp_s` 0 means "when first sampled"."""

    joint_names: list[str]
    points: list[TrajectoryPoint]
    stamp_s: float = 0.0


@dataclass(frozen=True)
class JointTolerance:
    """`control_msgs/JointTolerance`: 0 = use the default, -1 = unchecked, >0 = the bound."""

    name: str
    position: float = 0.0
    velocity: float = 0.0
    acceleration: float = 0.0
