"""One cycle of servo_node's loop, without the graph: the latest commands in, what to publish out.

Every `publish_period` the node hands over the measured joint positions and the time; the loop
picks the start state (the newest future point of the output window, else the measurement),
acts on the latest command of the current type while it is fresh, halts smoothly once it goes
stale, and returns the status and the output. Each command keeps acting every cycle until it
goes stale (≈ incoming_command_timeout), as upstream; an unstamped one never acts.

While idle, upstream re-stamps its start state into the window every cycle, so that state
stays "in the future" forever: an arm moved meanwhile by something else (move_group) jumps back
at the next command unless servo was paused and resumed. Here the idle window carries the last
commanded state only until it is due, then follows the measured state.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import numpy as np

from ar4sim.servo.commands import Command, CommandType, is_stale
from ar4sim.servo.servo import Servo
from ar4sim.servo.status import ServoStatus
from ar4sim.servo.window import JointState, OutputWindow, TrajectoryOut

TRAJECTORY_OUT = "trajectory_msgs/JointTrajectory"
# What the node answers pause_servo with (moveit_servo's texts).
PAUSED_TEXT = "Servoing disabled"
RESUMED_TEXT = "Servoing enabled"
ALREADY_TEXT = "Requested pause state is already active."


@dataclass(frozen=True)
class CycleOutput:
    """What one cycle publishes: the status (None while paused) and the new commanded state."""

    status: ServoStatus | None
    state: JointState | None = None
    """The new commanded state (Float64MultiArray output); None when nothing is commanded."""
    trajectory: TrajectoryOut | None = None
    """The JointTrajectory to publish; None when none is due."""


class ServoLoop:
    """The loop state of one servo: latest commands, their flags, the window, pause."""

    def __init__(self, servo: Servo) -> None:
        self.servo = servo
        params = servo.params
        self.trajectory_out = params.command_out_type == TRAJECTORY_OUT
        self.window = OutputWindow(params.max_expected_latency)
        self.paused = False
        self._latest: dict[CommandType, Command] = {}
        self._new: set[CommandType] = set()
        self._last_commanded: JointState | None = None
        # Until when (node clock, s) the controller still has commanded motion ahead of it.
        self._commanded_until = -math.inf
        # Commands and service calls arrive on executor threads; the loop runs on its own.
        self._lock = threading.Lock()

    # -- from subscriptions and services ------------------------------------------------------

    def receive(self, command: Command) -> None:
        """Keep `command` as the latest of its kind (only the latest of each kind is kept)."""
        with self._lock:
            self._latest[command.kind] = command
            self._new.add(command.kind)

    def switch_command_type(self, value: int) -> bool:
        """Follow commands of type `value`; return whether it is now the current type."""
        with self._lock:
            return self.servo.set_command_type(value)

    def set_paused(self, paused: bool, measured: np.ndarray) -> str:
        """Pause or resume at the measured positions; return the message to answer with."""
        with self._lock:
            if paused == self.paused:
                return ALREADY_TEXT
            self.paused = paused
            if paused:
                return PAUSED_TEXT
            # Resume from where the arm is: nothing older may be replayed.
            rest = JointState(np.asarray(measured, float), np.zeros(len(measured)))
            self.servo.reset_smoothing(rest)
            self.window.clear()
            self._last_commanded = rest
            return RESUMED_TEXT

    # -- the cycle ------------------------------------------------------------------------------

    def cycle(self, measured: np.ndarray, now_s: float) -> CycleOutput:
        """Run one cycle at `now_s` (node clock, s) from the measured group positions."""
        with self._lock:
            if self.paused:
                return CycleOutput(None)
            return self._cycle(np.asarray(measured, float), now_s)

    def _cycle(self, measured: np.ndarray, now_s: float) -> CycleOutput:
        servo = self.servo
        start = self.window.newest_after(now_s) if self.trajectory_out else None
        if start is None:
            self.window.clear()
            start = JointState(measured, np.zeros(len(measured)))
        kind = servo.command_type
        next_state = None
        if kind in self._new:
            command = self._latest[kind]
            if not is_stale(command, now_s, servo.params.incoming_command_timeout):
                next_state = servo.next_state(start, command)
                if servo.status is ServoStatus.INVALID:
                    self._new.discard(kind)
            else:
                stopped, halting = servo.smooth_halt(self._last_commanded or start)
                if stopped:
                    self._new.discard(kind)
                else:
                    next_state = halting
        others = self._new - {kind}
        if others:
            self._new -= others
            servo.warn(f"{', '.join(sorted(k.name for k in others))} command(s) ignored: servo "
                       f"follows {kind.name} commands; switch with ~/switch_command_type")
        if next_state is not None and servo.status not in (ServoStatus.INVALID,
                                                           ServoStatus.HALT_FOR_COLLISION):
            trajectory = None
            if self.trajectory_out:
                self.window.add(next_state, now_s)
                trajectory = self.window.trajectory()
            self._last_commanded = next_state
            self._commanded_until = now_s + self.window.latency_s
            return CycleOutput(servo.status, next_state, trajectory)
        still_due = now_s < self._commanded_until
        rest = JointState(start.positions if still_due else measured, np.zeros(len(measured)))
        if self.trajectory_out:
            self.window.add(rest, now_s)
        servo.reset_smoothing(rest)
        self._last_commanded = rest
        return CycleOutput(servo.status)
