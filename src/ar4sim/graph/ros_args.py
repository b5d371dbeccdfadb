"""ROS command-line arguments: the `--ros-args ... [--]` blocks of a node's argv, as rcl reads them.

`parse_ros_args` takes an executable's whole argv and returns what the ROS blocks say (remap
rules, parameter rules, parameter files, log levels, enclave) plus the arguments that remain for
the executable itself.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ar4sim.graph.errors import GraphError
from ar4sim.graph.names import (
    InvalidNameError,
    Lexeme,
    RemapKind,
    RemapRule,
    fully_qualified_node_name,
    lex_rule,
    normalize_namespace,
    remap_namespace,
    remap_node_name,
    resolve_name,
    validate_node_name,
)
from ar4sim.graph.param_files import (
    ParameterValueT,
    ParamFileError,
    ParamSource,
    load_params_file,
    parameters_for_node,
    parse_yaml_value,
)

ROS_ARGS_FLAG = "--ros-args"
END_FLAG = "--"
#: Log severities `--log-level` accepts (any case).
LOG_LEVELS = ("unset", "debug", "info", "warn", "error", "fatal")
_VALUE_FLAGS = {
    "--param": "param",
    "-p": "param",
    "--remap": "remap",
    "-r": "remap",
    "--params-file": "params-file",
    "--log-level": "log-level",
    "--enclave": "enclave",
    "-e": "enclave",
    "--log-file-name": "log-file-name",
    "--log-config-file": "log-config-file",
}
_SWITCH_SUFFIXES = ("stdout-logs", "rosout-logs", "external-lib-logs")
_KNOWN_FLAGS = (
    "-r/--remap RULE, -p/--param [node:]name:=value, --params-file FILE, "
    "--log-level [logger:=]LEVEL, -e/--enclave PATH, --log-file-name NAME, "
    "--log-config-file FILE, --enable-/--disable-{stdout,rosout,external-lib}-logs"
)


class RosArgsError(GraphError):
    """A `--ros-args` block holds an unknown flag, a flag without its value, or a bad rule."""

    def __init__(self, argument: str, problem: str) -> None:
        self.argument = argument
        self.problem = problem
        super().__init__(f"ROS argument '{argument}': {problem}")


@dataclass(frozen=True)
class ParameterRule:
    """A `-p [node:]name:=value` rule: ``node_name`` None means every node (pattern `/**`)."""

    name: str
    value: ParameterValueT
    node_name: str | None = None

    def as_source(self) -> dict[str, dict[str, Any]]:
        """Return this rule as a parameter source (pattern -> parameters)."""
        pattern = "/**" if self.node_name is None else "/" + self.node_name
        return {pattern: {self.name: self.value}}


@dataclass(frozen=True)
class ParamsFileRule:
    """A `--params-file PATH` argument with the file's contents, read when the argument is."""

    path: str
    params: ParamSource


@dataclass
class RosArgs:
    """What the `--ros-args` blocks of one argv say, in the order they say it."""

    remaps: list[RemapRule] = field(default_factory=list)
    parameters: dict[str, ParameterValueT] = field(default_factory=dict)
    node_parameters: dict[str, dict[str, ParameterValueT]] = field(default_factory=dict)
    params_files: list[str] = field(default_factory=list)
    overrides: list[ParameterRule | ParamsFileRule] = field(default_factory=list)
    log_level: str | None = None
    logger_levels: dict[str, str] = field(default_factory=dict)
    enclave: str | None = None
    log_file_name: str | None = None
    log_config_file: str | None = None
    log_switches: dict[str, bool] = field(default_factory=dict)
    unparsed: list[str] = field(default_factory=list)
    deprecated_remaps: list[str] = field(default_factory=list)

    @property
    def node_name(self) -> str | None:
        """Return the new name a `__node:=` rule without a node prefix gives, if any."""
        for rule in self.remaps:
            if rule.kind is RemapKind.NODE_NAME and rule.node_name is None:
                return rule.replacement
        return None

    @property
    def namespace(self) -> str | None:
        """Return the namespace a `__ns:=` rule without a node prefix gives, if any."""
        for rule in self.remaps:
            if rule.kind is RemapKind.NAMESPACE and rule.node_name is None:
                return rule.replacement
        return None

    def remapped_node_name(self, node_name: str) -> str:
        """Return the name node ``node_name`` gets from these rules (first match wins)."""
        return remap_node_name(node_name, self.remaps)

    def remapped_namespace(self, namespace: str, node_name: str) -> str:
        """Return the namespace of node ``node_name`` (already remapped) after these rules."""
        return remap_namespace(namespace, node_name, self.remaps)

    def parameter_sources(self) -> list[ParamSource]:
        """Return the `-p` rules and `--params-file` contents as sources, in argv order."""
        return [
            entry.params if isinstance(entry, ParamsFileRule) else entry.as_source()
            for entry in self.overrides
        ]

    def parameter_overrides(self, fq_node_name: str) -> dict[str, Any]:
        """Return the parameter overrides these arguments give node ``fq_node_name``."""
        return parameters_for_node(self.parameter_sources(), fq_node_name)


@dataclass(frozen=True)
class NodeIdentity:
    """A node's name and namespace after its remap rules, and the rules its names go through."""

    name: str
    namespace: str
    remaps: tuple[RemapRule, ...]

    @property
    def fully_qualified_name(self) -> str:
        """Return the node's fully qualified name, e.g. '/left/controller_manager'."""
        return fully_qualified_node_name(self.namespace, self.name)

    def resolve_topic(self, name: str) -> str:
        """Return the fully qualified topic name this node uses for ``name``."""
        return resolve_name(name, self.name, self.namespace, self.remaps, where=self.where)

    def resolve_service(self, name: str) -> str:
        """Return the fully qualified service name this node uses for ``name``."""
        return resolve_name(
            name, self.name, self.namespace, self.remaps, service=True, where=self.where
        )

    @property
    def where(self) -> str:
        """Return how errors name this node."""
        return f"node '{self.fully_qualified_name}'"


def resolve_node(
    node_name: str,
    namespace: str,
    local: RosArgs | None = None,
    global_args: RosArgs | None = None,
) -> NodeIdentity:
    """Return a node's identity as rcl_node_init makes it: validate, then remap name and namespace.

    The node's own arguments (``local``) come before the context's (``global_args``); the
    namespace rule sees the node's new name.
    """
    where = f"node '{node_name}'"
    validate_node_name(node_name, where)
    namespace = normalize_namespace(namespace, where)
    rules = tuple((local.remaps if local else []) + (global_args.remaps if global_args else []))
    name = remap_node_name(node_name, rules)
    namespace = remap_namespace(namespace, name, rules)
    return NodeIdentity(name, namespace, rules)


def parameter_overrides(
    fq_node_name: str,
    arguments: Iterable[RosArgs],
    extra: ParamSource | None = None,
) -> dict[str, Any]:
    """Return a node's overrides from several argument sets: global first, then the node's own.

    Each set is resolved on its own and later sets overwrite earlier ones, as rclcpp does with
    the context's and the node's arguments; ``extra`` (constructor overrides) comes last.
    """
    result: dict[str, Any] = {}
    for args in arguments:
        result.update(args.parameter_overrides(fq_node_name))
    if extra is not None:
        result.update(parameters_for_node([extra], fq_node_name))
    return result


def _parse_parameter_rule(text: str) -> ParameterRule:
    """Return the rule of `[node:]name:=yaml_value`, or raise RosArgsError."""
    tokens = lex_rule(text, stop_after_separator=True)
    position = 0
    node_name: str | None = None
    forms = "valid forms: 'name:=value', 'node_name:name:=value', 'ns.name:=value'"
    if (
        len(tokens) > 1
        and tokens[0].kind is Lexeme.TOKEN
        and tokens[1].kind is Lexeme.COLON
    ):
        node_name = tokens[0].text
        position = 2
    start = tokens[position].start if position < len(tokens) else len(text)
    expect_part = True
    while position < len(tokens):
        token = tokens[position]
        if token.kind is Lexeme.SEPARATOR and not expect_part:
            break
        if token.kind in (Lexeme.TOKEN, Lexeme.FORWARD_SLASH):
            expect_part = False
        elif token.kind is Lexeme.DOT and not expect_part:
            expect_part = True
        elif token.kind in (Lexeme.WILD_ONE, Lexeme.WILD_MULTI):
            raise RosArgsError(text, f"wildcard '{token.text}' is not implemented in -p rules")
        else:
            found = "the end of the rule" if token.kind is Lexeme.EOF else f"'{token.text}'"
            expected = "a parameter name" if expect_part else "'.' or ':='"
            raise RosArgsError(
                text, f"expected {expected} at index {token.start}, found {found}; {forms}"
            )
        position += 1
    else:
        raise RosArgsError(text, f"no ':=' between parameter name and value; {forms}")
    separator = tokens[position]
    name = text[start : separator.start]
    value_text = text[separator.start + 2 :]
    try:
        value = parse_yaml_value(value_text, name, f"-p {text}")
    except ParamFileError as exc:
        raise RosArgsError(text, exc.problem) from exc
    return ParameterRule(name, value, node_name)


def _parse_log_level(text: str, args: RosArgs) -> None:
    logger, separator, level = text.rpartition(":=")
    if not separator:
        level = text
    if level.lower() not in LOG_LEVELS:
        raise RosArgsError(
            text, f"'{level}' is not a log level; valid: {', '.join(LOG_LEVELS)} (any case), "
            "optionally as logger_name:=level",
        )
    if not separator:
        args.log_level = level.lower()
    elif not logger:
        raise RosArgsError(text, "the logger name before ':=' is empty")
    else:
        args.logger_levels[logger] = level.lower()


def _apply_value_flag(flag: str, value: str, args: RosArgs) -> None:
    role = _VALUE_FLAGS[flag]
    if role == "remap":
        try:
            args.remaps.append(RemapRule.parse(value))
        except InvalidNameError as exc:
            raise RosArgsError(f"{flag} {value}", str(exc)) from exc
    elif role == "param":
        rule = _parse_parameter_rule(value)
        if rule.node_name is None:
            args.parameters[rule.name] = rule.value
        else:
            args.node_parameters.setdefault(rule.node_name, {})[rule.name] = rule.value
        args.overrides.append(rule)
    elif role == "params-file":
        try:
            params = load_params_file(value)
        except ParamFileError as exc:
            raise RosArgsError(f"{flag} {value}", str(exc)) from exc
        args.params_files.append(value)
        args.overrides.append(ParamsFileRule(value, params))
    elif role == "log-level":
        _parse_log_level(value, args)
    elif role == "enclave":
        args.enclave = value
    elif role == "log-file-name":
        args.log_file_name = value
    else:
        args.log_config_file = value


def _switch(argument: str) -> tuple[str, bool] | None:
    for prefix, enabled in (("--enable-", True), ("--disable-", False)):
        suffix = argument.removeprefix(prefix)
        if argument.startswith(prefix) and suffix in _SWITCH_SUFFIXES:
            return suffix, enabled
    return None


def parse_ros_args(argv: Sequence[str]) -> RosArgs:
    """Return what the `--ros-args` blocks of ``argv`` say; the rest goes to ``unparsed``.

    A block runs from `--ros-args` to the next `--` or the end; there may be several. Outside
    the blocks a lone remap rule (`__node:=x`) is still taken, as rcl does with a warning.
    """
    args = RosArgs()
    in_block = False
    index = 0
    while index < len(argv):
        argument = argv[index]
        index += 1
        if not in_block:
            if argument == ROS_ARGS_FLAG:
                in_block = True
                continue
            if ":=" in argument:
                try:
                    args.remaps.append(RemapRule.parse(argument))
                    args.deprecated_remaps.append(argument)
                    continue
                except InvalidNameError:
                    pass
            args.unparsed.append(argument)
            continue
        if argument == ROS_ARGS_FLAG:
            continue
        if argument == END_FLAG:
            in_block = False
            continue
        if argument in _VALUE_FLAGS:
            if index >= len(argv):
                raise RosArgsError(
                    argument, f"the flag is the last argument; it needs a value after it "
                    f"(known flags: {_KNOWN_FLAGS})",
                )
            _apply_value_flag(argument, argv[index], args)
            index += 1
            continue
        switch = _switch(argument)
        if switch is not None:
            args.log_switches[switch[0]] = switch[1]
            continue
        raise RosArgsError(
            argument, f"unknown ROS argument; known flags: {_KNOWN_FLAGS} (end a ROS block "
            "with '--' to pass arguments to the executable)",
        )
    return args


def remove_ros_args(argv: Sequence[str]) -> list[str]:
    """Return ``argv`` without its ROS arguments: what the executable parses itself."""
    return parse_ros_args(argv).unparsed
