"""joy's `joy_node` and `game_controller_node`: a gamepad on `joy` (sensor_msgs/msg/Joy).

Both read the pad through SDL2 and publish `joy` (frame_id "joy", stamped with the node's clock
when sent, depth 10); both take rumble on `joy/set_feedback` (sensor_msgs/msg/JoyFeedback,
TYPE_RUMBLE id 0). joy_node publishes joy_node's order of an Xbox pad on Linux, whatever pad
SDL has a GameController mapping for (raw SDL order otherwise); game_controller_node publishes
SDL's GameController order. Parameters: device_id, device_name, deadzone, autorepeat_rate,
sticky_buttons, coalesce_interval_ms (ar4sim.joy.parameters). Without a pad it waits for one.
"""

from __future__ import annotations

import logging
import queue
from typing import TYPE_CHECKING, Any

import numpy as np

from ar4sim.joy.errors import JoyError
from ar4sim.joy.parameters import JoyParameters
from ar4sim.joy.reader import Flavour, PadReader, rumble_request
from ar4sim.joy.sdl import shared_loop

if TYPE_CHECKING:
    from ar4sim.graph import Node
    from ar4sim.nodes.registry import RunContext

JOY = "sensor_msgs/msg/Joy"
JOY_FEEDBACK = "sensor_msgs/msg/JoyFeedback"
FRAME_ID = "joy"
SPIN_S = 0.1
"""How often the spin loop looks at the shutdown flag and prints the reader's log lines."""


DESCRIPTIONS = {
    "device_id": "SDL's index of the pad to open (0: the first)",
    "device_name": "open the pad of exactly this name instead of device_id ('' to use device_id)",
    "deadzone": "fraction of a stick's travel around its centre that reads 0, in [0, 1]",
    "autorepeat_rate": "Hz at which the last state is published again while idle, in "
                       "[0, 1000]; 0 publishes on change only",
    "sticky_buttons": "a press toggles a button between 0 and 1; releases are ignored",
    "coalesce_interval_ms": "ms an axis change waits so that close changes go out as one, >= 0",
}
FLOATS = ("deadzone", "autorepeat_rate")


def read_parameters(node: Node) -> JoyParameters:
    """Declare joy's parameters on `node` and return them checked (JoyParameterError if not).

    They are read once, at the start, as upstream's; so they are read-only. The two numbers
    also take an integer (`deadzone:=0`), which JoyParameters checks like any other value.
    """
    from ar4sim.graph import ParameterDescriptor

    defaults = JoyParameters()
    values: dict[str, Any] = {}
    for name, description in DESCRIPTIONS.items():
        descriptor = ParameterDescriptor(name=name, description=description, read_only=True,
                                         dynamic_typing=name in FLOATS)
        value = node.declare_parameter(name, getattr(defaults, name), descriptor).value
        if name in FLOATS and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        values[name] = value
    return JoyParameters(**values)


class JoyNode:
    """One joy_node or game_controller_node: a pad reader, its publisher and its feedback."""

    def __init__(self, run: RunContext, flavour: Flavour) -> None:
        from ar4sim.graph import Node
        from ar4sim.graph.parameters import ParameterError

        node = Node(run.graph, flavour.value, cli_args=run.argv)
        self.node = node
        self.log = node.get_logger()
        try:
            self.params = read_parameters(node)
        except (JoyError, ParameterError):
            node.destroy_node()
            raise
        self.store = run.graph.store
        self.publisher = node.create_publisher(JOY, "joy", 10)
        node.create_subscription(JOY_FEEDBACK, "joy/set_feedback", self._on_feedback, 10)
        # The reader runs on SDL's thread; its log lines wait here for the node's own thread,
        # which a launch routes to this node's [name-N] output.
        self._lines: queue.SimpleQueue[tuple[int, str]] = queue.SimpleQueue()
        self.reader = PadReader(self.params, flavour, self._publish,
                                lambda level, text: self._lines.put((level, text)))
        self.loop = shared_loop()

    def _publish(self, axes: list[float], buttons: list[int]) -> None:
        msg = self.store.new(JOY)
        msg.header.frame_id = FRAME_ID
        msg.header.stamp = self.node.get_clock().now().to_msg()
        msg.axes = np.array(axes, dtype=np.float32)
        msg.buttons = np.array(buttons, dtype=np.int32)
        self.publisher.publish(msg)

    def _on_feedback(self, msg: Any) -> None:
        intensity, why_not = rumble_request(int(msg.type), int(msg.id), float(msg.intensity))
        if intensity is None:
            self.log.debug(f"joy/set_feedback: {why_not}")
            return
        self.loop.submit(lambda: self.reader.rumble(intensity))

    def print_lines(self) -> None:
        """Log what the reader said since the last call."""
        while True:
            try:
                level, text = self._lines.get_nowait()
            except queue.Empty:
                return
            emit = {logging.DEBUG: self.log.debug, logging.INFO: self.log.info,
                    logging.WARNING: self.log.warning}.get(level, self.log.error)
            emit(text)

    def spin(self, run: RunContext) -> None:
        """Read the pad and serve feedback until `run.shutdown` is set."""
        from ar4sim.graph import SingleThreadedExecutor

        executor = SingleThreadedExecutor()
        executor.add_node(self.node)
        try:
            self.loop.attach(self.reader)
        except JoyError:
            executor.shutdown()
            self.node.destroy_node()
            raise
        try:
            run.ready.set()
            while not run.shutdown.is_set():
                executor.spin_once(SPIN_S)
                self.print_lines()
        finally:
            # The reader goes first: nothing may publish from SDL's thread once the node is gone.
            self.loop.detach(self.reader)
            self.print_lines()
            executor.shutdown()
            self.node.destroy_node()


def _main(run: RunContext, flavour: Flavour) -> int:
    from ar4sim.graph import GraphError

    try:
        joy = JoyNode(run, flavour)
    except (JoyError, GraphError) as exc:
        logging.getLogger(f"ar4sim.{flavour.value}").error(str(exc))
        return 1
    try:
        joy.spin(run)
    except JoyError as exc:  # SDL2 missing or its joystick subsystem refusing to start
        joy.log.error(str(exc))
        return 1
    return 0


def main(run: RunContext) -> int:
    """Run joy_node until shutdown; return 1 when its parameters or SDL are unusable."""
    return _main(run, Flavour.JOY_NODE)


def game_controller_main(run: RunContext) -> int:
    """Run game_controller_node until shutdown; return 1 when it cannot start."""
    return _main(run, Flavour.GAME_CONTROLLER_NODE)
