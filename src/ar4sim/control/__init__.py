"""ros2_control in Python: hardware components, resource manager, controller manager, controllers.

Nothing here touches the graph or the simulator: hardware components own their data, controllers
see only the interfaces they claimed, and the controller manager runs read → update → write when
whoever owns time calls `ControllerManager.cycle`.
"""

from ar4sim.control.errors import ControlError
from ar4sim.control.return_type import CallbackReturn, ReturnType

__all__ = ["CallbackReturn", "ControlError", "ReturnType"]
