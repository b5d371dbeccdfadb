"""Evaluated node parameters turned into rclpy Parameter objects for one node."""

from __future__ import annotations

import pathlib
import warnings
from typing import TYPE_CHECKING, Any

import yaml

from ar4sim.launch.launch_ros.parameter_descriptions import Parameter as ParameterDescription
from ar4sim.launch.launch_ros.utilities.evaluate_parameters import evaluate_parameter_dict
from ar4sim.launch.launch_ros.utilities.normalize_parameters import normalize_parameter_dict

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_ros.parameters_type import EvaluatedParameters
    from ar4sim.rclpy.parameter import Parameter


def _by_node(document: Any) -> dict[str, Any]:
    """Return {'ns/node': parameters} for each `ros__parameters` block of a parameters file.

    Nested keys above the block are the node's namespace and name ('/ns: {node: {…}}' and
    '/ns/node: {…}' give the same 'ns/node'); '/**' gives '**'.
    """
    found: dict[str, Any] = {}

    def walk(tree: Any, path: list[str]) -> None:
        if not isinstance(tree, dict):
            return
        for key, value in tree.items():
            if key == "ros__parameters":
                found["/".join(path)] = value
                return
            walk(value, [*path, str(key).strip("/")])

    walk(document, [])
    return found


def to_parameters_list(
    context: LaunchContext,
    node_name: str,
    namespace: str,
    evaluated_parameters: EvaluatedParameters,
) -> list[Parameter]:
    """Return the parameters that apply to node `node_name` in `namespace`, as rclpy Parameters.

    A file contributes its '/**' block and then the block of this node's full name; a
    Parameter description is evaluated here. Raises
    RuntimeError for a value no ROS parameter type holds.
    """
    from ar4sim.rclpy.parameter import Parameter

    full_name = node_name.lstrip("/")
    if namespace and namespace != "/":
        full_name = f"{namespace.strip('/')}/{full_name}"
    result: list[Parameter] = []
    warned = False
    for entry in evaluated_parameters:
        values: Any
        if isinstance(entry, pathlib.Path):
            with open(entry, encoding="utf-8") as handle:
                document = yaml.safe_load(handle) or {}
            blocks = _by_node(document)
            values = {}
            if blocks:
                values.update(blocks.get("**", {}))
                values.update(blocks.get(full_name, {}))
                if not full_name and not warned:
                    warnings.warn(
                        "node name not provided to launch; parameter files will not apply",
                        UserWarning,
                        stacklevel=2,
                    )
                    warned = True
            else:
                values = document
            values = evaluate_parameter_dict(context, normalize_parameter_dict(values))
        elif isinstance(entry, ParameterDescription):
            name, value = entry.evaluate(context)
            values = {name: value}
        else:
            values = entry
        if not isinstance(values, dict):
            raise RuntimeError(f"invalid evaluated parameters {values!r}")
        for name, value in values.items():
            kind = next((t for t in Parameter.Type if t.check(value)), None)
            if kind is None:
                raise RuntimeError(
                    f"parameter '{name}' has value {value!r}, which no ROS parameter type holds"
                )
            result.append(Parameter(name, kind, value))
    return result
