"""Robot descriptions: xacro processing, the URDF model, kinematics, SRDF, URDF to MuJoCo."""

from ar4sim.description.actuation import ActuationOptions, ActuatorPlan, plan_actuators
from ar4sim.description.errors import (
    DescriptionError,
    DescriptionFileError,
    InvalidModelError,
    MalformedDescriptionError,
    XacroError,
)
from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.mjspec import (
    RobotInSpec,
    add_robot_to_spec,
    attach_robot,
    remove_robot,
    robot_names,
    robot_spec,
)
from ar4sim.description.running import add_robot_to_running, copy_state_by_name
from ar4sim.description.srdf import SemanticModel, load_srdf, parse_srdf
from ar4sim.description.urdf import UrdfModel, load_urdf, parse_urdf
from ar4sim.description.xacro import process_xacro, run_xacro, xacro_command

__all__ = [
    "ActuationOptions",
    "ActuatorPlan",
    "DescriptionError",
    "DescriptionFileError",
    "InvalidModelError",
    "KinematicTree",
    "MalformedDescriptionError",
    "RobotInSpec",
    "SemanticModel",
    "UrdfModel",
    "XacroError",
    "add_robot_to_running",
    "add_robot_to_spec",
    "attach_robot",
    "copy_state_by_name",
    "load_srdf",
    "load_urdf",
    "parse_srdf",
    "parse_urdf",
    "plan_actuators",
    "remove_robot",
    "process_xacro",
    "robot_names",
    "robot_spec",
    "run_xacro",
    "xacro_command",
]
