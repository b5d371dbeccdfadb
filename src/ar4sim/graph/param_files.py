"""ROS 2 parameter files: YAML with `ros__parameters`, node name patterns, and their merge order.

Values are typed the way rcl_yaml_param_parser types them (not the way YAML itself would): a
plain `yes` is a bool, `010` an octal integer, `1e3` a double, a quoted scalar or `!!str` always a
string, and a sequence must hold scalars of one type.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import yaml

from ar4sim.graph.errors import GraphError
from ar4sim.graph.names import namespace_problem, node_name_problem

#: The key that ends a node name and starts that node's parameters.
PARAMS_KEY = "ros__parameters"

#: A parameter value as files and ``-p`` give it: a scalar or a one-type list.
ParameterValueT = bool | int | float | str | list[bool] | list[int] | list[float] | list[str]
#: One loaded source: node name pattern (with a leading '/') -> flattened parameters.
ParamSource = Mapping[str, Mapping[str, Any]]

_TRUE = frozenset({"Y", "y", "yes", "Yes", "YES", "true", "True", "TRUE", "on", "On", "ON"})
_FALSE = frozenset({"N", "n", "no", "No", "NO", "false", "False", "FALSE", "off", "Off", "OFF"})
_YAML_INF_NAN = {
    ".nan": math.nan, ".NaN": math.nan, ".NAN": math.nan,
    ".inf": math.inf, ".Inf": math.inf, ".INF": math.inf,
    "+.inf": math.inf, "+.Inf": math.inf, "+.INF": math.inf,
    "-.inf": -math.inf, "-.Inf": -math.inf, "-.INF": -math.inf,
}  # fmt: skip
# strtoll with base 0: hexadecimal, octal (leading 0) or decimal, all of the text.
_INT_RE = re.compile(r"\s*([+-]?)(0[xX][0-9a-fA-F]+|0[0-7]*|[1-9][0-9]*)")
# strtod: decimal with exponent, hexadecimal float, or inf/infinity/nan, all of the text.
_DECIMAL_RE = re.compile(r"\s*[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_HEX_FLOAT_RE = re.compile(r"\s*[+-]?0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)"
                           r"(?:[pP][+-]?\d+)?")
_INF_NAN_RE = re.compile(r"\s*([+-]?)(inf|infinity|nan)", re.IGNORECASE)
_INT64_MIN, _INT64_MAX = -(2**63), 2**63 - 1
_PLAIN_TAG = "!ar4sim-plain"
_STR_TAG = "tag:yaml.org,2002:str"


class ParamFileError(GraphError):
    """A parameter file (or value) is not valid ROS 2 parameter YAML.

    Attributes: ``source`` (file path or a label such as ``-p name:=value``), ``line`` (1-based,
    None where unknown) and ``problem`` (what was expected and what was found).
    """

    def __init__(self, source: str, line: int | None, problem: str) -> None:
        self.source = source
        self.line = line
        self.problem = problem
        place = f"{source}:{line}" if line is not None else source
        super().__init__(f"{place}: {problem}")


def _as_int(text: str) -> int | None:
    match = _INT_RE.fullmatch(text)
    if match is None:
        return None
    sign, digits = match.groups()
    if digits[:2] in ("0x", "0X"):
        value = int(digits[2:], 16)
    elif len(digits) > 1 and digits[0] == "0":
        value = int(digits[1:], 8)
    else:
        value = int(digits)
    value = -value if sign == "-" else value
    # strtoll reports ERANGE beyond int64; rcl then tries the text as a double.
    return value if _INT64_MIN <= value <= _INT64_MAX else None


def _as_float(text: str) -> float | None:
    if text in _YAML_INF_NAN:
        return _YAML_INF_NAN[text]
    special = _INF_NAN_RE.fullmatch(text)
    if special is not None:
        value = math.nan if special.group(2).lower() == "nan" else math.inf
        return -value if special.group(1) == "-" else value
    if _HEX_FLOAT_RE.fullmatch(text):
        stripped = text.strip()
        sign = -1.0 if stripped.startswith("-") else 1.0
        body = stripped.lstrip("+-")
        mantissa = body if "p" in body.lower() else body + "p0"
        try:
            return sign * float.fromhex(mantissa)
        except OverflowError:
            return None
    if _DECIMAL_RE.fullmatch(text):
        value = float(text)
        mantissa = re.split(r"[eE]", text)[0]
        # strtod sets ERANGE on overflow and underflow; rcl then keeps the text as a string.
        if math.isinf(value) or (value == 0.0 and re.search(r"[1-9]", mantissa)):
            return None
        return value
    return None


def scalar_value(
    text: str, quoted: bool = False, str_tag: bool = False
) -> bool | int | float | str:
    """Return the value rcl makes of a YAML scalar: bool, int64, double, else the string."""
    if str_tag or quoted:
        return text
    if text in _TRUE:
        return True
    if text in _FALSE:
        return False
    as_int = _as_int(text)
    if as_int is not None:
        return as_int
    as_float = _as_float(text)
    if as_float is not None:
        return as_float
    return text


class _RawLoader(yaml.SafeLoader):
    """A loader that leaves every plain scalar untyped, so rcl's rules can type it."""

    def resolve(self, kind: Any, value: Any, implicit: Any) -> str:  # noqa: D102
        if kind is yaml.ScalarNode and implicit[0]:
            return _PLAIN_TAG
        result: str = super().resolve(kind, value, implicit)
        return result

    def compose_node(self, parent: Any, index: Any) -> Any:  # noqa: D102
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise ParamFileError(
                str(self.name), event.start_mark.line + 1, "YAML aliases are not supported"
            )
        return super().compose_node(parent, index)


def _line(node: yaml.Node) -> int:
    return int(node.start_mark.line) + 1


def _type_name(value: Any) -> str:
    return {bool: "bool", int: "integer", float: "double", str: "string"}[type(value)]


def _node_value(node: yaml.Node, name: str, source: str) -> ParameterValueT:
    """Return the parameter value a YAML node holds: a scalar or a sequence of one type."""
    if isinstance(node, yaml.ScalarNode):
        if node.style is None and node.value == "" and node.tag == _PLAIN_TAG:
            raise ParamFileError(
                source, _line(node), f"no value for parameter '{name}' (found an empty value; "
                "write a value, or quote it: '' for an empty string)"
            )
        return scalar_value(node.value, node.style in ("'", '"'), node.tag == _STR_TAG)
    if isinstance(node, yaml.SequenceNode):
        items: list[Any] = []
        for item in node.value:
            if not isinstance(item, yaml.ScalarNode):
                found = "mapping" if isinstance(item, yaml.MappingNode) else "sequence"
                raise ParamFileError(
                    source, _line(item),
                    f"parameter '{name}': a sequence may only hold scalars (bool, integer, double "
                    f"or string), found a {found}",
                )
            value = _node_value(item, name, source)
            if items and type(value) is not type(items[0]):
                raise ParamFileError(
                    source, _line(item),
                    f"parameter '{name}': sequence should be of same type; the first element is "
                    f"{_type_name(items[0])}, value '{item.value}' is {_type_name(value)}",
                )
            items.append(value)
        if not items:
            raise ParamFileError(
                source, _line(node),
                f"parameter '{name}': an empty sequence has no element type ROS can infer; give "
                "at least one element or leave the parameter out",
            )
        return items
    raise ParamFileError(source, _line(node), f"parameter '{name}': unexpected YAML node")


def _flatten(node: yaml.MappingNode, prefix: str, source: str, out: dict[str, Any]) -> None:
    """Add the parameters of a `ros__parameters` mapping, nested keys joined by '.'."""
    for key_node, value_node in node.value:
        if not isinstance(key_node, yaml.ScalarNode) or key_node.value == "":
            raise ParamFileError(
                source, _line(key_node), "a parameter name must be a non-empty scalar key"
            )
        name = f"{prefix}.{key_node.value}" if prefix else str(key_node.value)
        if isinstance(value_node, yaml.MappingNode):
            _flatten(value_node, name, source, out)
        else:
            out[name] = _node_value(value_node, name, source)


def node_pattern_problem(pattern: str) -> str | None:
    """Return what is wrong with a node name pattern of a parameter file, None when valid."""
    if pattern in ("/**", "/*"):
        return None
    namespace, _, node_name = pattern.rpartition("/")
    if "//" in pattern:
        return f"'{pattern}' contains repeated forward slash"
    for segment in namespace.split("/")[1:]:
        if segment not in ("*", "**"):
            problem = namespace_problem("/" + segment)
            if problem is not None:
                return f"namespace of '{pattern}': {problem[0]}"
    if node_name not in ("*", "**"):
        problem = node_name_problem(node_name)
        if problem is not None:
            return f"node name of '{pattern}': {problem[0]}"
    return None


def _walk_nodes(
    node: yaml.Node, names: list[str], source: str, out: dict[str, dict[str, Any]]
) -> None:
    """Walk the node-name levels of a file until each `ros__parameters` key."""
    if not isinstance(node, yaml.MappingNode):
        where = f"under '{'/'.join(names)}'" if names else "at the top of the file"
        found = "a sequence" if isinstance(node, yaml.SequenceNode) else f"'{node.value}'"
        raise ParamFileError(
            source, _line(node),
            f"expected a mapping of node names {where}, found {found}; a parameter file looks "
            f"like 'node_name: {{{PARAMS_KEY}: {{param: value}}}}'",
        )
    for key_node, value_node in node.value:
        if not isinstance(key_node, yaml.ScalarNode) or key_node.value == "":
            raise ParamFileError(source, _line(key_node), "a node name must be a non-empty key")
        key = str(key_node.value)
        if key != PARAMS_KEY:
            _walk_nodes(value_node, [*names, key], source, out)
            continue
        if not names:
            raise ParamFileError(
                source, _line(key_node), f"there are no node names before {PARAMS_KEY}"
            )
        pattern = "/".join(names)
        pattern = pattern if pattern.startswith("/") else "/" + pattern
        problem = node_pattern_problem(pattern)
        if problem is not None:
            raise ParamFileError(source, _line(key_node), f"invalid node name: {problem}")
        if isinstance(value_node, yaml.ScalarNode) and value_node.value == "":
            out.setdefault(pattern, {})
            continue
        if not isinstance(value_node, yaml.MappingNode):
            raise ParamFileError(
                source, _line(value_node),
                f"'{PARAMS_KEY}' of '{pattern}' must be a mapping of parameter names to values",
            )
        _flatten(value_node, "", source, out.setdefault(pattern, {}))


def _loader(text: str, source: str) -> _RawLoader:
    """Return a loader of `text`; raise ParamFileError where the text holds what YAML forbids.

    The reader checks the characters as the loader is made (a NUL, a lone control character),
    before any mark exists; its position gives the line.
    """
    try:
        loader = _RawLoader(text)
    except yaml.reader.ReaderError as exc:
        line = text.count("\n", 0, max(exc.position, 0)) + 1
        char = exc.character
        spelt = f"U+{char:04X}" if isinstance(char, int) else repr(char)
        raise ParamFileError(
            source, line, f"not valid YAML: the control character {spelt} is not allowed there"
        ) from exc
    loader.name = source
    return loader


def parse_params_yaml(text: str, source: str = "<string>") -> dict[str, dict[str, Any]]:
    """Return node name pattern -> flattened parameters from parameter-file YAML text."""
    loader = _loader(text, source)
    try:
        root = loader.get_single_node()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        raise ParamFileError(source, line, f"not valid YAML: {exc.problem or exc}") from exc
    except yaml.YAMLError as exc:
        raise ParamFileError(source, None, f"not valid YAML: {exc}") from exc
    finally:
        loader.dispose()
    result: dict[str, dict[str, Any]] = {}
    if root is None:
        return result
    _walk_nodes(root, [], source, result)
    if not result:
        raise ParamFileError(
            source, _line(root), f"no '{PARAMS_KEY}' found: every node needs one, as in "
            f"'node_name: {{{PARAMS_KEY}: {{param: value}}}}'",
        )
    return result


def load_params_file(path: str | Path) -> dict[str, dict[str, Any]]:
    """Return node name pattern -> flattened parameters of the parameter file at ``path``."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise ParamFileError(str(path), None, f"cannot read the parameter file: {exc}") from exc
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ParamFileError(
            str(path), line, f"not UTF-8 text: byte 0x{data[exc.start]:02x} cannot be read"
        ) from exc
    return parse_params_yaml(text, str(path))


def params_from_dict(data: Mapping[str, Any], source: str = "<dict>") -> dict[str, dict[str, Any]]:
    """Return a parameter source from a Python dict in parameter-file form (as launch writes it)."""
    try:
        text = yaml.safe_dump(dict(data), default_flow_style=False)
    except yaml.YAMLError as exc:
        raise ParamFileError(source, None, f"cannot be written as YAML: {exc}") from exc
    return parse_params_yaml(text, source)


def parse_yaml_value(text: str, name: str, source: str) -> ParameterValueT:
    """Return the value of a command-line parameter (`-p name:=VALUE`), typed as rcl types it."""
    loader = _loader(text, source)
    try:
        node = loader.get_single_node()
    except yaml.YAMLError as exc:
        raise ParamFileError(source, None, f"the value '{text}' is not valid YAML: {exc}") from exc
    finally:
        loader.dispose()
    if node is None:
        raise ParamFileError(source, None, "no value after ':='")
    if isinstance(node, yaml.MappingNode):
        raise ParamFileError(
            source, None,
            f"the value '{text}' is a mapping; a parameter value is a scalar or a list of scalars",
        )
    return _node_value(node, name, source)


@functools.lru_cache(maxsize=512)
def _pattern_regex(pattern: str) -> re.Pattern[str]:
    # rclcpp: "/*" is one name token, "/**" any number of them (zero included).
    parts = re.split(r"(/\*\*|/\*)", pattern)
    body = "".join(
        "(?:/[A-Za-z0-9_]+)*" if part == "/**" else "/[A-Za-z0-9_]+" if part == "/*"
        else re.escape(part)
        for part in parts
    )
    return re.compile(body)


def node_pattern_matches(pattern: str, fq_node_name: str) -> bool:
    """Return whether a parameter-file node pattern (`/**`, `/ns/*`, `/**/node`) names a node."""
    if not pattern.startswith("/"):
        pattern = "/" + pattern
    return _pattern_regex(pattern).fullmatch(fq_node_name) is not None


def merge_sources(sources: Iterable[ParamSource]) -> dict[str, dict[str, Any]]:
    """Return the sources merged as rcl merges files: one entry per pattern, in first-seen order.

    A pattern seen again keeps its first position and takes the later values.
    """
    merged: dict[str, dict[str, Any]] = {}
    for source in sources:
        for pattern, params in source.items():
            key = pattern if pattern.startswith("/") else "/" + pattern
            merged.setdefault(key, {}).update(params)
    return merged


def parameters_for_node(sources: Iterable[ParamSource], fq_node_name: str) -> dict[str, Any]:
    """Return the parameters a node gets from sources merged in order, as rclcpp resolves them.

    The sources are merged (``merge_sources``), then every pattern that names the node applies
    in its merged order, later ones overwriting earlier ones. A more specific pattern does not
    outrank a later one: `/**` written after `/left/node` wins for the keys both set, but a
    `/**` first seen before a node's own section is overwritten by that section even when a later
    file sets `/**` again.
    """
    result: dict[str, Any] = {}
    for pattern, params in merge_sources(sources).items():
        if node_pattern_matches(pattern, fq_node_name):
            result.update(params)
    return result
