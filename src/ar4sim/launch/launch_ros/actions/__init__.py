"""The actions of launch_ros."""

from ar4sim.launch.launch_ros.actions.node import Node
from ar4sim.launch.launch_ros.actions.push_ros_namespace import PushRosNamespace
from ar4sim.launch.launch_ros.actions.set_parameter import SetParameter
from ar4sim.launch.launch_ros.actions.set_remap import SetRemap

__all__ = ["Node", "PushRosNamespace", "SetParameter", "SetRemap"]
