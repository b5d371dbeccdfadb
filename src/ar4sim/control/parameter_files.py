"""The parameters a ROS 2 parameter file gives one controller, with tf_prefix placeholders filled.

Parsing and node-name matching are the graph's (`ar4sim.graph.param_files`, typed as rcl types
values); this module adds what the controller manager needs on top: errors in this package's
terms, and `$(var tf_prefix)` (left in the AR4 driver's controllers.yaml) replaced by the
hardware's tf_prefix.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from ar4sim.control.errors import ParameterError

TF_PREFIX_PLACEHOLDER = "$(var tf_prefix)"


def read_parameter_file(path: str | Path, node_fqn: str) -> dict[str, object]:
    """Return the flattened parameters that the file at `path` gives the node `node_fqn`."""
    from ar4sim.graph.errors import GraphError
    from ar4sim.graph.param_files import load_params_file, parameters_for_node

    try:
        return dict(parameters_for_node([load_params_file(path)], node_fqn))
    except GraphError as exc:
        raise ParameterError(str(exc)) from exc


def parse_parameter_text(text: str, node_fqn: str, source: str = "<string>") -> (
    dict[str, object]
):
    """Return the flattened parameters that parameter-file YAML `text` gives `node_fqn`."""
    from ar4sim.graph.errors import GraphError
    from ar4sim.graph.param_files import parameters_for_node, parse_params_yaml

    try:
        return dict(parameters_for_node([parse_params_yaml(text, source)], node_fqn))
    except GraphError as exc:
        raise ParameterError(str(exc)) from exc


def fill_tf_prefix(values: Mapping[str, object], tf_prefix: str) -> dict[str, object]:
    """Return `values` with `$(var tf_prefix)` replaced by `tf_prefix` in strings and lists."""

    def fill(value: object) -> object:
        if isinstance(value, str):
            return value.replace(TF_PREFIX_PLACEHOLDER, tf_prefix)
        if isinstance(value, list):
            return [fill(v) for v in value]
        return value

    return {key.replace(TF_PREFIX_PLACEHOLDER, tf_prefix): fill(v) for key, v in values.items()}
