"""`<node pkg= exec=>`: run a ROS node with its name, namespace, parameters and remappings.

The node's command line is built the way launch_ros builds it:
`EXE [arguments] --ros-args [ros_arguments] -r __node:=NAME -r __ns:=NS
--params-file FILE … -r FROM:=TO …`, where each parameters dict becomes a temporary YAML file
keyed by the node's full name (or `/**`). A registered executable runs embedded (a thread of the
launch's process, sharing its graph) unless the launch runs with `--processes`; an unregistered
one runs from `<prefix>/lib/<package>/<executable>` as an OS process (a Python one under
`ar4sim python`, with the rclpy layer).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any, List  # noqa: UP035 - see _PARAM_TYPES

from ar4sim.launch.actions.execute_process import ExecuteProcess
from ar4sim.launch.errors import NodeResolutionError
from ar4sim.launch.frontend.expose import expose_action
from ar4sim.launch.launch_ros.actions.push_ros_namespace import ROS_NAMESPACE
from ar4sim.launch.launch_ros.actions.set_parameter import GLOBAL_PARAMS
from ar4sim.launch.launch_ros.actions.set_remap import ROS_REMAPS
from ar4sim.launch.launch_ros.namespaces import (
    check_namespace,
    make_namespace_absolute,
    prefix_namespace,
)
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.plain_text import plain_text
from ar4sim.launch.utilities.split_arguments import split_arguments

if TYPE_CHECKING:
    from ar4sim.launch.execution.runner import Runner
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType
    from ar4sim.nodes.registry import Executable

SomeParameters = Iterable[Any]
SomeRemapRules = Iterable[tuple[Any, Any]]


@expose_action("node")
class Node(ExecuteProcess):
    """Run executable `executable` of package `package` as a ROS node."""

    def __init__(
        self,
        *,
        executable: SomeSubstitutionsType,
        package: SomeSubstitutionsType | None = None,
        name: SomeSubstitutionsType | None = None,
        namespace: SomeSubstitutionsType | None = None,
        exec_name: SomeSubstitutionsType | None = None,
        parameters: SomeParameters | None = None,
        remappings: SomeRemapRules | None = None,
        ros_arguments: Iterable[SomeSubstitutionsType] | None = None,
        arguments: Iterable[SomeSubstitutionsType] | None = None,
        named_args: Mapping[str, SomeSubstitutionsType] | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(cmd=[executable], name=exec_name, **kwargs)
        self.__package = None if package is None else normalize_to_list_of_substitutions(package)
        self.__executable = normalize_to_list_of_substitutions(executable)
        self.__node_name = None if name is None else normalize_to_list_of_substitutions(name)
        self.__namespace = (
            None if namespace is None else normalize_to_list_of_substitutions(namespace)
        )
        self.__parameters = _checked_parameters(parameters)
        self.__remappings = [(list(src), list(dst)) for src, dst in _checked_remappings(remappings)]
        self.__ros_arguments = [normalize_to_list_of_substitutions(a) for a in ros_arguments or []]
        self.__arguments = [normalize_to_list_of_substitutions(a) for a in arguments or []]
        self.__named_args = {
            key: normalize_to_list_of_substitutions(value)
            for key, value in (named_args or {}).items()
        }
        self.expanded_node_name: str | None = None
        """The node's name once visited (None: the executable's default)."""
        self.expanded_node_namespace: str | None = None
        """The node's absolute namespace once visited."""
        self.expanded_remapping_rules: list[tuple[str, str]] = []
        """The (from, to) remaps once visited: the scope's, then the node's own."""
        self.resolved_argv: list[str] = []
        """What the executable gets after its own name: arguments and `--ros-args …`."""
        self.resolved_named_args: dict[str, str] = {}
        self.named_arg_locations: dict[str, str] = {}
        """"file:line" of each `<arg>` child, for errors that point at it."""

    # -- front-end ---------------------------------------------------------------------------
    @classmethod
    def parse(cls, entity: Entity, parser: Parser) -> Node:
        """Build from `<node>` with `<param>`, `<remap>`, `<env>` and (seed dialect) `<arg>`."""
        kwargs = cls.parse_process_attributes(entity, parser)
        kwargs["package"] = parser.required_text(entity, "pkg")
        kwargs["executable"] = parser.required_text(entity, "exec")
        for attr, key in (
            ("name", "name"),
            ("namespace", "namespace"),
            ("ns", "namespace"),
            ("exec_name", "exec_name"),
        ):
            value = parser.text(entity, attr, optional=True)
            if value is not None:
                kwargs[key] = value
        for attr, key in (("args", "arguments"), ("ros_args", "ros_arguments")):
            value = parser.text(entity, attr, optional=True)
            if value is not None:
                kwargs[key] = split_arguments(value)
        parameters = cls.parse_nested_parameters(entity.get_children("param"), parser)
        if parameters:
            kwargs["parameters"] = parameters
        remaps = []
        for remap in entity.get_children("remap"):
            remaps.append((parser.required_text(remap, "from"), parser.required_text(remap, "to")))
            remap.assert_entity_completely_parsed()
        if remaps:
            kwargs["remappings"] = remaps
        named: dict[str, SomeSubstitutionsType] = {}
        locations: dict[str, str] = {}
        for arg in entity.get_children("arg"):
            key = arg.get_attr("name")
            if key in named:
                raise arg.error(f"<node> has two <arg name='{key}'>")
            named[key] = parser.required_text(arg, "value")
            locations[key] = arg.location
            arg.assert_entity_completely_parsed()
        if named:
            kwargs["named_args"] = named
        node = cls(**kwargs)
        node.named_arg_locations = locations
        return node

    # -- description -------------------------------------------------------------------------
    @property
    def node_package(self) -> list[Any] | None:
        """Return the package, as substitutions."""
        return self.__package

    @property
    def node_executable(self) -> list[Any]:
        """Return the executable, as substitutions."""
        return self.__executable

    @property
    def node_arguments(self) -> list[list[Any]]:
        """Return the arguments given, one list of substitutions each."""
        return self.__arguments

    UNSPECIFIED_NODE_NAME = "<node_name_unspecified>"
    """Stands for the name in `node_name` when the launch file gives none."""
    UNSPECIFIED_NODE_NAMESPACE = "<node_namespace_unspecified>"

    @property
    def given_node_name(self) -> list[Any] | None:
        """Return the node name given, as substitutions (None: the executable's default)."""
        return self.__node_name

    @property
    def node_name(self) -> str:
        """Return the node's full name ('/ns/name') once visited; RuntimeError before.

        Without a name given, the name part is UNSPECIFIED_NODE_NAME.
        """
        if self.expanded_node_namespace is None:
            raise RuntimeError("cannot access 'node_name' before executing action")
        name = self.expanded_node_name or self.UNSPECIFIED_NODE_NAME
        return self.expanded_node_namespace.rstrip("/") + "/" + name

    def is_node_name_fully_specified(self) -> bool:
        """Return whether the launch file gave the node's name (so `node_name` is its name)."""
        return self.expanded_node_name is not None

    @classmethod
    def parse_nested_parameters(cls, params: list[Entity], parser: Parser) -> list[Any]:
        """Return `<param>` entities as Node's `parameters` entries (dicts, ParameterFiles)."""
        return [_parse_param(item, parser) for item in params]

    @property
    def node_namespace(self) -> list[Any] | None:
        """Return the namespace given, as substitutions (None: the pushed one, or '/')."""
        return self.__namespace

    def describe(self) -> str:
        """Return `Node(package=…, executable=…, name=…, namespace=…)`."""
        return self.describe_in_namespace(None)

    def describe_in_namespace(self, pushed: str | None) -> str:
        """Describe the node as it would be named under the (plain text) pushed namespace."""
        parts = [
            f"package={_describe(self.__package)}",
            f"executable={_describe(self.__executable)}",
        ]
        if self.__node_name is not None:
            parts.append(f"name={_describe(self.__node_name)}")
        own = plain_text(self.__namespace)
        if self.__namespace is not None and own is None:
            parts.append(f"namespace={_describe(self.__namespace)}")
        else:
            ns = make_namespace_absolute(prefix_namespace(pushed, own))
            parts.append(f"namespace={ns!r}")
        if self.__named_args:
            args = ", ".join(f"{k}={_describe(v)}" for k, v in self.__named_args.items())
            parts.append(f"args={{{args}}}")
        elif self.__arguments:
            parts.append(f"arguments=[{', '.join(_describe(a) for a in self.__arguments)}]")
        if self.__parameters:
            parts.append(f"parameters=[{', '.join(_describe_value(p) for p in self.__parameters)}]")
        if self.__remappings:
            remaps = ", ".join(f"({_describe(a)}, {_describe(b)})" for a, b in self.__remappings)
            parts.append(f"remappings=[{remaps}]")
        return f"Node({', '.join(parts)})"

    # -- running -----------------------------------------------------------------------------
    def _registered(
        self, context: LaunchContext, package: str, executable: str
    ) -> Executable | None:
        assert context.runtime is not None
        registry = context.runtime.registry
        if (package, executable) in registry:
            return registry.get(package, executable)
        return None

    def _perform_substitutions(self, context: LaunchContext) -> None:
        """Evaluate the node's name, namespace (under the pushed one) and remaps in this scope.

        Sets `expanded_node_name`, `expanded_node_namespace` ('/' when none is given or
        pushed: ar4sim's nodes start in the root namespace) and `expanded_remapping_rules`
        (the scope's SetRemap rules first).
        """
        where = self.source_location or self.describe()
        if self.__node_name is not None:
            self.expanded_node_name = perform_substitutions(context, self.__node_name)
            if not self.expanded_node_name or "/" in self.expanded_node_name:
                raise NodeResolutionError(
                    f"{where}: node name '{self.expanded_node_name}' is not valid (no '/', "
                    "not empty)"
                )
        own_ns = (
            None if self.__namespace is None else perform_substitutions(context, self.__namespace)
        )
        base_ns = context.launch_configurations.get(ROS_NAMESPACE)
        self.expanded_node_namespace = check_namespace(
            make_namespace_absolute(prefix_namespace(base_ns, own_ns)), where
        )
        remaps = list(context.launch_configurations.get(ROS_REMAPS, []))
        remaps += [
            (perform_substitutions(context, s), perform_substitutions(context, d))
            for s, d in self.__remappings
        ]
        self.expanded_remapping_rules = remaps

    def perform_command(self, context: LaunchContext) -> list[str]:
        """Evaluate name, namespace, parameters and remaps; return the node's command line."""
        package = "" if self.__package is None else perform_substitutions(context, self.__package)
        executable = perform_substitutions(context, self.__executable)
        self.package_name, self.executable_name = package, executable
        where = self.source_location or self.describe()
        self._perform_substitutions(context)
        argv = [perform_substitutions(context, a) for a in self.__arguments]
        argv.append("--ros-args")
        argv.extend(perform_substitutions(context, a) for a in self.__ros_arguments)
        if self.expanded_node_name is not None:
            argv += ["-r", f"__node:={self.expanded_node_name}"]
        if self.expanded_node_namespace != "/":
            argv += ["-r", f"__ns:={self.expanded_node_namespace}"]
        argv += self._parameter_arguments(context)
        for src, dst in self.expanded_remapping_rules:
            argv += ["-r", f"{src}:={dst}"]
        self.resolved_argv = argv
        self.resolved_named_args = {
            k: perform_substitutions(context, v) for k, v in self.__named_args.items()
        }
        entry = self._registered(context, package, executable)
        self._entry = entry
        if entry is not None:
            self._check_named_args(entry, where)
            processes = context.runtime is not None and context.runtime.options.processes
            # A launch prefix wraps a command: such a node runs as a process (see make_runner).
            if processes or self.process_description.prefix_words(context, executable):
                named = [f"--named-arg={k}:={v}" for k, v in self.resolved_named_args.items()]
                return [sys.executable, "-m", "ar4sim", "run", *named, package, executable, *argv]
            return [executable, *argv]
        if self.__named_args:
            raise NodeResolutionError(
                f"{where}: <arg> children are handed to registered executables only, and "
                f"'{executable}' of package '{package}' is not registered"
            )
        return self._installed_command(context, package, executable, where, argv)

    def _check_named_args(self, entry: Executable, where: str) -> None:
        unknown = sorted(set(self.resolved_named_args) - set(entry.named_args))
        if unknown:
            accepted = ", ".join(entry.named_args) or "(none)"
            node = self.expanded_node_name or entry.name
            where = self.named_arg_locations.get(unknown[0], where)
            raise NodeResolutionError(
                f"{where}: node '{node}' ({entry.package}/{entry.name}) got unknown argument(s) "
                f"{', '.join(unknown)}; it accepts: {accepted}"
            )

    def _installed_command(
        self, context: LaunchContext, package: str, executable: str, where: str, argv: list[str]
    ) -> list[str]:
        """Return the command line of `lib/<package>/<executable>`, or raise listing the offer."""
        from ar4sim.packages.executables import (
            command_line,
            find_installed,
            unknown_executable_message,
        )

        assert context.runtime is not None
        installed = find_installed(package, executable, context.environment)
        if installed is not None:
            return command_line(installed, argv)
        registry = context.runtime.registry
        message = unknown_executable_message(
            package,
            executable,
            registry.executables(package),
            registry.packages(),
            context.environment,
        )
        raise NodeResolutionError(f"{where}: {message}")

    def _parameter_arguments(self, context: LaunchContext) -> list[str]:
        from ar4sim.launch.launch_ros.parameter_descriptions import Parameter, ParameterFile
        from ar4sim.launch.launch_ros.parameters import (
            evaluate_parameter_dict,
            params_file_path,
            write_params_file,
        )

        namespace = self.expanded_node_namespace or "/"
        if self.expanded_node_name is not None:
            key = namespace.rstrip("/") + "/" + self.expanded_node_name
        else:
            key = "/**"
        args: list[str] = []
        # The scope's parameters, in order: runs of SetParameter's (name, value) pairs become one
        # file each, SetParametersFromFile's paths are handed on as they are.
        pending: dict[str, Any] = {}
        for item in context.launch_configurations.get(GLOBAL_PARAMS, []):
            if isinstance(item, tuple):
                pending[item[0]] = item[1]
                continue
            if pending:
                args += ["--params-file", write_params_file("/**", pending)]
                pending = {}
            args += ["--params-file", str(item)]
        if pending:
            args += ["--params-file", write_params_file("/**", pending)]
        for entry in self.__parameters:
            if isinstance(entry, Mapping):
                args += [
                    "--params-file",
                    write_params_file(key, evaluate_parameter_dict(context, entry)),
                ]
            elif isinstance(entry, ParameterFile):
                args += ["--params-file", str(entry.evaluate(context))]
            elif isinstance(entry, Parameter):
                name, value = entry.evaluate(context)
                args += ["--params-file", write_params_file(key, {name: value})]
            else:
                args += ["--params-file", params_file_path(context, entry)]
        return args

    def default_process_name(self, cmd: list[str]) -> str:
        """Return the executable's name, as ros2 launch names node processes."""
        return getattr(self, "executable_name", None) or super().default_process_name(cmd)

    def is_setup_task(self) -> bool:
        """Return whether the executable is a registered task (it ends once its work is done)."""
        entry = getattr(self, "_entry", None)
        return bool(entry is not None and entry.task)

    def make_runner(
        self, context: LaunchContext, cmd: list[str], cwd: str | None, env: dict[str, str]
    ) -> Runner:
        """Return an embedded node for a registered executable, else an OS process.

        A node with a launch prefix (`--launch-prefix 'xterm -e gdb --args'`) is an OS process:
        the prefix wraps a command, which an embedded node has none of.
        """
        entry = getattr(self, "_entry", None)
        runtime = context.runtime
        prefixed = bool(self.process_description.final_prefix)
        if entry is None or runtime is None or runtime.options.processes or prefixed:
            if runtime is not None:
                runtime.log("DEBUG", self.process_name or "", "runs as an OS process")
            return super().make_runner(context, cmd, cwd, env)
        runtime.log("DEBUG", self.process_name or "", f"runs embedded: {entry.target}")
        from ar4sim.launch.execution.embedded_node import EmbeddedNode
        from ar4sim.nodes.registry import RunContext

        main = entry.load()
        run_context = RunContext(
            argv=list(self.resolved_argv),
            graph=runtime.graph(),
            named_args=dict(self.resolved_named_args),
        )
        entry.prepare_run(run_context)
        return EmbeddedNode(
            main,
            run_context,
            name=self.process_name or entry.name,
            stdout=runtime.stdout_router,
            stderr=runtime.stderr_router,
        )

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Resolve the node and start it (embedded or as a process).

        A named node is counted (`launch_ros.utilities.get_node_name_count`); a second node of
        the same full name gets a warning, since ROS 2 tools then cannot tell them apart.
        """
        from ar4sim.launch.launch_ros.utilities.track_node_names import (
            add_node_name,
            get_node_name_count,
        )

        result = super().execute(context)
        if self.expanded_node_namespace is not None and self.is_node_name_fully_specified():
            add_node_name(context, self.node_name)
            count = get_node_name_count(context, self.node_name)
            if count > 1 and context.runtime is not None:
                context.runtime.log(
                    "WARNING",
                    self.process_name or "",
                    f"there are now at least {count} nodes with the name {self.node_name} "
                    "created within this launch context",
                )
        return result


def _checked_parameters(parameters: SomeParameters | None) -> list[Any]:
    """Return `parameters` as a list; TypeError now (not at launch) for a malformed entry."""
    from ar4sim.launch.launch_ros.parameter_descriptions import Parameter, ParameterFile
    from ar4sim.launch.launch_ros.utilities.normalize_parameters import normalize_parameter_dict

    if parameters is None:
        return []
    if isinstance(parameters, str | Mapping) or not isinstance(parameters, Iterable):
        raise TypeError(
            f"Node parameters must be a list (of dicts, files, Parameter), got {parameters!r}"
        )
    entries = list(parameters)
    for entry in entries:
        if isinstance(entry, Mapping):
            normalize_parameter_dict(entry)  # raises TypeError naming a bad name or value
        elif not isinstance(entry, Parameter | ParameterFile | str | os.PathLike | Iterable):
            if not _is_substitution(entry):
                raise TypeError(
                    f"Node parameters entry {entry!r} is not valid; valid: a dict, a file path "
                    "(text, pathlib.Path, substitutions), ParameterFile, Parameter"
                )
    return entries


def _checked_remappings(remappings: SomeRemapRules | None) -> list[tuple[Any, Any]]:
    """Return the (from, to) rules normalized; TypeError for anything but tuples of two."""
    from ar4sim.launch.launch_ros.utilities.normalize_remap_rule import normalize_remap_rule

    if remappings is None:
        return []
    if isinstance(remappings, str | Mapping) or not isinstance(remappings, Iterable):
        raise TypeError(f"Node remappings must be a list of (from, to), got {remappings!r}")
    return [normalize_remap_rule(rule) for rule in remappings]


def _is_substitution(value: Any) -> bool:
    from ar4sim.launch.substitution import Substitution

    return isinstance(value, Substitution)


def _describe(subs: list[Any] | None) -> str:
    return "None" if subs is None else describe_substitutions(subs)


def _describe_value(value: Any) -> str:
    """Describe a parameter entry without evaluating it."""
    from ar4sim.launch.substitution import Substitution

    if isinstance(value, Mapping):
        inner = ", ".join(f"{_describe_value(k)}: {_describe_value(v)}" for k, v in value.items())
        return f"{{{inner}}}"
    if isinstance(value, Substitution):
        return value.describe()
    if isinstance(value, list | tuple) and any(isinstance(v, Substitution) for v in value):
        return describe_substitutions(normalize_to_list_of_substitutions(value))
    if isinstance(value, list | tuple):
        return f"[{', '.join(_describe_value(v) for v in value)}]"
    describe = getattr(value, "describe", None)
    return describe() if callable(describe) else repr(value)


def _parse_param(entity: Entity, parser: Parser) -> Any:
    """Return one `<param>`: `{name: value}`, a nested group, or a ParameterFile (`from=`)."""
    from ar4sim.launch.launch_ros.parameter_descriptions.parameter_file import ParameterFile

    source = parser.text(entity, "from", optional=True)
    if source is not None:
        allow = entity.get_attr("allow_substs", data_type=bool, optional=True)
        entity.assert_entity_completely_parsed()
        return ParameterFile(source, allow_substs=bool(allow))
    name = entity.get_attr("name")
    nested = entity.get_children("param")
    if nested:
        group: dict[str, Any] = {}
        for child in nested:
            value = _parse_param(child, parser)
            if isinstance(value, ParameterFile):
                raise child.error("a nested <param> cannot read a file (from=)")
            group.update(value)
        entity.assert_entity_completely_parsed()
        return {name: group}
    type_name = entity.get_attr("type", optional=True)
    value = parser.value(entity, "value")
    entity.assert_entity_completely_parsed()
    if type_name is None:
        return {name: value}
    from ar4sim.launch.launch_ros.parameter_descriptions import ParameterValue

    if type_name not in _PARAM_TYPES:
        raise entity.error(
            f"<param type='{type_name}'> is not a type; valid: {', '.join(_PARAM_TYPES)}"
        )
    return {name: ParameterValue(value, value_type=_PARAM_TYPES[type_name])}


_PARAM_TYPES: dict[str, Any] = {
    "str": str,
    "int": int,
    "float": float,
    "bool": bool,
    "list_of_str": List[str],  # noqa: UP006 - the spelling value_type compares against
    "list_of_int": List[int],  # noqa: UP006
    "list_of_float": List[float],  # noqa: UP006
    "list_of_bool": List[bool],  # noqa: UP006
}
"""The names `<param type=>` takes, as launch_ros's markup spells them."""
