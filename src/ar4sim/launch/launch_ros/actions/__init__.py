"""The actions of launch_ros."""

from ar4sim.launch.launch_ros.actions.composable_node_container import ComposableNodeContainer
from ar4sim.launch.launch_ros.actions.lifecycle_node import LifecycleNode
from ar4sim.launch.launch_ros.actions.lifecycle_transition import LifecycleTransition
from ar4sim.launch.launch_ros.actions.load_composable_nodes import LoadComposableNodes
from ar4sim.launch.launch_ros.actions.node import Node
from ar4sim.launch.launch_ros.actions.push_ros_namespace import PushROSNamespace, PushRosNamespace
from ar4sim.launch.launch_ros.actions.ros_timer import ROSTimer, RosTimer
from ar4sim.launch.launch_ros.actions.set_parameter import SetParameter
from ar4sim.launch.launch_ros.actions.set_parameters_from_file import SetParametersFromFile
from ar4sim.launch.launch_ros.actions.set_remap import SetRemap
from ar4sim.launch.launch_ros.actions.set_ros_log_dir import SetROSLogDir
from ar4sim.launch.launch_ros.actions.set_use_sim_time import SetUseSimTime

__all__ = [
    "ComposableNodeContainer",
    "LifecycleNode",
    "LifecycleTransition",
    "LoadComposableNodes",
    "Node",
    "PushROSNamespace",
    "PushRosNamespace",
    "ROSTimer",
    "RosTimer",
    "SetParameter",
    "SetParametersFromFile",
    "SetROSLogDir",
    "SetRemap",
    "SetUseSimTime",
]
