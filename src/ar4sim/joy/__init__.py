"""The joy package's logic: parameters, axis scaling, publish timing, pad layouts, SDL reading.

No graph here; `ar4sim.nodes.joy` puts it on one as `joy_node` and `game_controller_node`.
"""

from ar4sim.joy.errors import JoyError, JoyParameterError, SdlUnavailableError
from ar4sim.joy.parameters import JoyParameters
from ar4sim.joy.scaling import AxisScale, hat_axes, trigger_to_int16
from ar4sim.joy.timing import PublishTiming

__all__ = [
    "AxisScale",
    "JoyError",
    "JoyParameterError",
    "JoyParameters",
    "PublishTiming",
    "SdlUnavailableError",
    "hat_axes",
    "trigger_to_int16",
]
