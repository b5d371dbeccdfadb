"""The AR4's arm group as servo sees it, the shipped servo config, and a loop driven like the node.

`drive()` runs servo cycles against an ideal arm that is where servo last commanded it, the way
a well-tracking controller behaves (a real one lags by the window's latency).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
import yaml

from ar4sim.packages.index import get_package_share_directory
from ar4sim.parameter_tree import flatten
from ar4sim.servo.commands import Command, CommandType
from ar4sim.servo.loop import CycleOutput, ServoLoop
from ar4sim.servo.parameters import ServoParameters, read_parameters
from ar4sim.servo.robot import ServoRobot
from ar4sim.servo.servo import Servo
from planning.test_kinematics import robot

GROUP = "ar_manipulator"
# A well-conditioned pose in front of the arm (condition number ≈ 17).
READY = np.array([0.0, 0.3, -0.5, 0.0, 0.8, 0.0])


def shipped_flat() -> dict[str, Any]:
    """Return annin_ar4_moveit_config's moveit_servo.yaml as servo_node receives it."""
    path = get_package_share_directory("annin_ar4_moveit_config") / "config" / "moveit_servo.yaml"
    return flatten(yaml.safe_load(path.read_text()), "moveit_servo")


def params(**overrides: Any) -> ServoParameters:
    """Return the shipped parameters with `overrides` (names as in the YAML, dots allowed)."""
    flat = shipped_flat()
    flat.update({f"moveit_servo.{k.replace('__', '.')}": v for k, v in overrides.items()})
    return read_parameters(flat)


@lru_cache(maxsize=1)
def servo_robot() -> ServoRobot:
    return ServoRobot(*robot(), GROUP)


@dataclass
class Drive:
    """What `drive` saw: each cycle's output and the arm's positions after it."""

    outputs: list[CycleOutput] = field(default_factory=list)
    positions: list[np.ndarray] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    @property
    def statuses(self) -> list[int]:
        return [int(o.status) for o in self.outputs if o.status is not None]


def make_loop(p: ServoParameters, kind: CommandType, warnings: list[str]) -> ServoLoop:
    loop = ServoLoop(Servo(p, servo_robot(), warn=warnings.append))
    assert loop.switch_command_type(int(kind))
    return loop


def drive(loop: ServoLoop, q: np.ndarray, cycles: int,
          command: Callable[[float], Command | None], t0: float = 100.0,
          warnings: list[str] | None = None, rtf: float = 1.0) -> Drive:
    """Run `cycles` cycles from `q`; `command(now)` gives the command to send before each.

    `now` is the node's clock: one publish period per cycle times `rtf` (a simulation running
    at `rtf` of real time, while servo's loop keeps its wall-time pace).
    """
    seen = Drive(warnings=warnings if warnings is not None else [])
    period = loop.servo.params.publish_period
    q = np.array(q, dtype=float)
    for i in range(cycles):
        now = t0 + i * period * rtf
        sent = command(now)
        if sent is not None:
            loop.receive(sent)
        out = loop.cycle(q, now)
        if out.state is not None:
            q = np.array(out.state.positions)
        seen.outputs.append(out)
        seen.positions.append(q)
    return seen
