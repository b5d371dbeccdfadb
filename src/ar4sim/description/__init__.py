"""Robot descriptions: xacro processing, the URDF model, kinematics, SRDF, URDF to MuJoCo.

The names below load their module on first use. Embedded nodes start in threads of one process
and import from this package at the same moment; a package body that imported its submodules
itself would let one thread find a half-initialised submodule that another is still running.
Importing nothing here also keeps numpy and MuJoCo out of callers that need only errors or XML.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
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

_WHERE: dict[str, str] = {
    "ActuationOptions": "actuation",
    "ActuatorPlan": "actuation",
    "plan_actuators": "actuation",
    "DescriptionError": "errors",
    "DescriptionFileError": "errors",
    "InvalidModelError": "errors",
    "MalformedDescriptionError": "errors",
    "XacroError": "errors",
    "KinematicTree": "kinematics",
    "RobotInSpec": "mjspec",
    "add_robot_to_spec": "mjspec",
    "attach_robot": "mjspec",
    "remove_robot": "mjspec",
    "robot_names": "mjspec",
    "robot_spec": "mjspec",
    "add_robot_to_running": "running",
    "copy_state_by_name": "running",
    "SemanticModel": "srdf",
    "load_srdf": "srdf",
    "parse_srdf": "srdf",
    "UrdfModel": "urdf",
    "load_urdf": "urdf",
    "parse_urdf": "urdf",
    "process_xacro": "xacro",
    "run_xacro": "xacro",
    "xacro_command": "xacro",
}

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
    "process_xacro",
    "remove_robot",
    "robot_names",
    "robot_spec",
    "run_xacro",
    "xacro_command",
]


def __getattr__(name: str) -> Any:
    """Load the module that defines `name` and return it (PEP 562)."""
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'ar4sim.description' has no attribute '{name}'")
    return getattr(importlib.import_module(f"ar4sim.description.{module}"), name)
