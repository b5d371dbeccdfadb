"""ROS 2 parameter files: pick the sections that apply to a node and flatten them.

Top-level keys are node names (`name`, `/ns/name`, `/**`, `/**/name`, `*` for one name part);
each holds `ros__parameters`, whose nested maps flatten to dotted names. Later sections win. A
`$(var tf_prefix)` left in a value (controllers.yaml of the AR4 driver carries it) is filled with
the hardware's tf_prefix by `fill_tf_prefix`.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path

import yaml

from ar4sim.control.errors import ParameterError

TF_PREFIX_PLACEHOLDER = "$(var tf_prefix)"


def _flatten(prefix: str, value: object, out: dict[str, object]) -> None:
    if isinstance(value, dict):
        for key, sub in value.items():
            _flatten(f"{prefix}.{key}" if prefix else str(key), sub, out)
    else:
        out[prefix] = value


def _pattern(key: str) -> re.Pattern[str]:
    name = key if key.startswith("/") else "/" + key
    parts = []
    for token in name.strip("/").split("/"):
        if token == "**":
            parts.append("(?:/[^/]+)*")
        else:
            parts.append("/" + re.escape(token).replace(r"\*", "[^/]*"))
    return re.compile("".join(parts) + "$")


def node_matches(key: str, node_fqn: str) -> bool:
    """Return True when section `key` applies to the node named `node_fqn` (`/left/jtc`)."""
    if key in ("/**", "**"):
        return True
    # as in rcl, a key without a leading slash names a node in the root namespace
    return bool(_pattern(key).match(node_fqn))


def parameters_for_node(document: object, node_fqn: str, source: str) -> dict[str, object]:
    """Return the flattened parameters that `document` (parsed YAML) gives `node_fqn`."""
    if document is None:
        return {}
    if not isinstance(document, dict):
        raise ParameterError(f"{source}: a parameter file maps node names to sections")
    out: dict[str, object] = {}
    for key, section in document.items():
        if not node_matches(str(key), node_fqn):
            continue
        if not isinstance(section, dict) or "ros__parameters" not in section:
            raise ParameterError(
                f"{source}: section '{key}' needs a 'ros__parameters:' mapping"
            )
        _flatten("", section["ros__parameters"] or {}, out)
    return out


def read_parameter_file(path: str | Path, node_fqn: str) -> dict[str, object]:
    """Return the parameters that the file at `path` gives the node `node_fqn`."""
    file = Path(path)
    try:
        text = file.read_text()
    except OSError as exc:
        raise ParameterError(f"cannot read parameter file '{file}': {exc}") from exc
    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ParameterError(f"parameter file '{file}' is not valid YAML: {exc}") from exc
    return parameters_for_node(document, node_fqn, str(file))


def fill_tf_prefix(values: Mapping[str, object], tf_prefix: str) -> dict[str, object]:
    """Return `values` with `$(var tf_prefix)` replaced by `tf_prefix` in strings and lists."""

    def fill(value: object) -> object:
        if isinstance(value, str):
            return value.replace(TF_PREFIX_PLACEHOLDER, tf_prefix)
        if isinstance(value, list):
            return [fill(v) for v in value]
        return value

    return {key.replace(TF_PREFIX_PLACEHOLDER, tf_prefix): fill(v) for key, v in values.items()}
