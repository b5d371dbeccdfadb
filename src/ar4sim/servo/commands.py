"""The three kinds of servo command, as the node hands them over: stamped, in their own frame.

Stamps are seconds of the node's clock (sim time under `use_sim_time`); 0 means unstamped,
which servo always treats as stale, as upstream does. `received_s` is when the node got the
command, on the same clock (inf when unknown).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Vector = NDArray[np.float64]


class CommandType(enum.IntEnum):
    """moveit_msgs/srv/ServoCommandType's constants: which command kind servo follows."""

    JOINT_JOG = 0
    TWIST = 1
    POSE = 2


@dataclass(frozen=True)
class JointJogCommand:
    """Joint velocities by name (rad/s, or −1..1 with `unitless`)."""

    stamp_s: float
    names: tuple[str, ...]
    velocities: tuple[float, ...]
    received_s: float = math.inf

    kind = CommandType.JOINT_JOG


@dataclass(frozen=True)
class TwistCommand:
    """A twist [vx, vy, vz, wx, wy, wz] (m/s, rad/s, or −1..1 with `unitless`) in `frame_id`."""

    stamp_s: float
    frame_id: str
    velocities: Vector
    received_s: float = math.inf

    kind = CommandType.TWIST


@dataclass(frozen=True)
class PoseCommand:
    """A target pose of the tip, T_frame_tip (4×4), in `frame_id`."""

    stamp_s: float
    frame_id: str
    T_frame_target: Vector
    received_s: float = math.inf

    kind = CommandType.POSE


Command = JointJogCommand | TwistCommand | PoseCommand


def is_stale(command: Command, now_s: float, timeout_s: float) -> bool:
    """Return True when `command` is too old to act on (or unstamped) at `now_s`.

    Age counts from the stamp, or from the receipt where that is earlier: a command stamped
    on another clock (wall time against a sim-time servo, as `topic pub` stamps) would
    otherwise lie in the future and never go stale, and its last message would drive the arm
    on forever. Upstream counts from the stamp only.
    """
    if command.stamp_s == 0.0:
        return True
    return now_s - min(command.stamp_s, command.received_s) >= timeout_s
