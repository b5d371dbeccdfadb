"""The OMPL pipeline's configuration (ompl_planning.yaml): planner configs and per-group choices.

Read from the file, from the dict a launch file loads from it, or from move_group's flattened
parameters (`ompl.planner_configs.RRTkConfigDefault.type`, ...). Everything is checked when it is
built: an unknown planner type, parameter, group key or planner config name fails with an error
that names the source, the entry and what is valid.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from dataclasses import replace as replace_field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

from ar4sim.parameter_tree import ParameterTreeError, unflatten
from ar4sim.planning.errors import PlanningError

ParameterValue = bool | int | float | str


class PlannerConfigError(PlanningError):
    """An OMPL pipeline configuration that cannot be used, with where and what is valid."""


@dataclass(frozen=True)
class ParameterSpec:
    """One parameter a planner type accepts: its OMPL name, value type and binding setter."""

    name: str
    kind: type[bool] | type[int] | type[float] | type[str]
    setter: str | None = None
    """Method of the Python planner object that applies it; None where the bindings lack one."""


@dataclass(frozen=True)
class PlannerType:
    """An OMPL planner as MoveIt names it (`geometric::RRTConnect`) and the parameters it takes."""

    name: str
    ompl_class: str | None
    """Class in `ompl.geometric` that implements it; None where the Python bindings lack it."""
    parameters: Mapping[str, ParameterSpec]

    @property
    def available(self) -> bool:
        """Whether this OMPL build's Python bindings can construct the planner."""
        return self.ompl_class is not None


def _planner_type(
    name: str, ompl_class: str | None, *parameters: tuple[str, type[Any], str | None]
) -> PlannerType:
    specs = {p: ParameterSpec(p, kind, setter) for p, kind, setter in parameters}
    return PlannerType(name, ompl_class, MappingProxyType(specs))


# OMPL's declared parameter names per planner (setter = the bindings' method).
_RANGE = ("range", float, "setRange")
_GOAL_BIAS = ("goal_bias", float, "setGoalBias")
_INTERMEDIATE = ("intermediate_states", bool, "setIntermediateStates")
_BORDER = ("border_fraction", float, "setBorderFraction")
_FAILED_SCORE = ("failed_expansion_score_factor", float, "setFailedExpansionCellScoreFactor")
_MIN_VALID = ("min_valid_path_fraction", float, "setMinValidPathFraction")
_RRTSTAR = (
    _RANGE,
    _GOAL_BIAS,
    ("rewire_factor", float, "setRewireFactor"),
    ("use_k_nearest", bool, "setKNearest"),
    ("delay_collision_checking", bool, "setDelayCC"),
    ("tree_pruning", bool, "setTreePruning"),
    ("prune_threshold", float, "setPruneThreshold"),
    ("pruned_measure", bool, "setPrunedMeasure"),
    ("informed_sampling", bool, "setInformedSampling"),
    ("sample_rejection", bool, "setSampleRejection"),
    ("new_state_rejection", bool, "setNewStateRejection"),
    ("use_admissible_heuristic", bool, "setAdmissibleCostToCome"),
    ("ordered_sampling", bool, "setOrderedSampling"),
    ("ordering_batch_size", int, "setBatchSize"),
    ("focus_search", bool, "setFocusSearch"),
    ("number_sampling_attempts", int, "setNumSamplingAttempts"),
)
_FMT = (
    ("num_samples", int, "setNumSamples"),
    ("radius_multiplier", float, "setRadiusMultiplier"),
    ("nearest_k", bool, "setNearestK"),
    ("cache_cc", bool, "setCacheCC"),
    ("heuristics", bool, "setHeuristics"),
    ("extended_fmt", bool, "setExtendedFMT"),
)

PLANNER_TYPES: Mapping[str, PlannerType] = MappingProxyType(
    {
        t.name: t
        for t in (
            # In the Python bindings.
            _planner_type("geometric::RRT", "RRT", _RANGE, _GOAL_BIAS, _INTERMEDIATE),
            _planner_type("geometric::RRTConnect", "RRTConnect", _RANGE, _INTERMEDIATE),
            _planner_type("geometric::RRTstar", "RRTstar", *_RRTSTAR),
            _planner_type("geometric::InformedRRTstar", "InformedRRTstar", *_RRTSTAR),
            _planner_type("geometric::SORRTstar", "SORRTstar", *_RRTSTAR),
            _planner_type(
                "geometric::KPIECE",
                "KPIECE1",
                _RANGE,
                _GOAL_BIAS,
                _BORDER,
                _FAILED_SCORE,
                _MIN_VALID,
            ),
            _planner_type(
                "geometric::BKPIECE", "BKPIECE1", _RANGE, _BORDER, _FAILED_SCORE, _MIN_VALID
            ),
            _planner_type("geometric::LBKPIECE", "LBKPIECE1", _RANGE, _BORDER, _MIN_VALID),
            _planner_type(
                "geometric::PRM", "PRM", ("max_nearest_neighbors", int, "setMaxNearestNeighbors")
            ),
            _planner_type("geometric::PRMstar", "PRMstar"),
            _planner_type("geometric::FMT", "FMT", *_FMT),
            _planner_type("geometric::BFMT", "BFMT", *_FMT),
            _planner_type(
                "geometric::BITstar",
                "BITstar",
                ("rewire_factor", float, "setRewireFactor"),
                ("samples_per_batch", int, "setSamplesPerBatch"),
                ("use_k_nearest", bool, "setUseKNearest"),
                ("use_graph_pruning", bool, "setPruning"),
                ("prune_threshold_as_fractional_cost_change", float, "setPruneThresholdFraction"),
                ("delay_rewiring_to_first_solution", bool, "setDelayRewiringUntilInitialSolution"),
                ("use_just_in_time_sampling", bool, "setJustInTimeSampling"),
                ("drop_unconnected_samples_on_prune", bool, "setDropSamplesOnPrune"),
                ("stop_on_each_solution_improvement", bool, "setStopOnSolnImprovement"),
                ("use_strict_queue_ordering", bool, "setStrictQueueOrdering"),
                ("find_approximate_solutions", bool, "setConsiderApproximateSolutions"),
            ),
            _planner_type("geometric::AORRTC", "AORRTC", _RANGE),
            # Registered by MoveIt, but not in the Python bindings of OMPL 2.0: configs may name
            # them (they are listed), a request for one fails with a status.
            _planner_type("geometric::SBL", None, ("range", float, None)),
            _planner_type(
                "geometric::EST", None, ("range", float, None), ("goal_bias", float, None)
            ),
            _planner_type("geometric::BiEST", None, ("range", float, None)),
            _planner_type(
                "geometric::ProjEST", None, ("range", float, None), ("goal_bias", float, None)
            ),
            _planner_type(
                "geometric::LazyRRT", None, ("range", float, None), ("goal_bias", float, None)
            ),
            _planner_type(
                "geometric::LazyPRM",
                None,
                ("range", float, None),
                ("max_nearest_neighbors", int, None),
            ),
            _planner_type("geometric::LazyPRMstar", None, ("range", float, None)),
            _planner_type(
                "geometric::TRRT",
                None,
                *(
                    (p, float, None)
                    for p in (
                        "range",
                        "goal_bias",
                        "temp_change_factor",
                        "min_temperature",
                        "init_temperature",
                        "frontier_threshold",
                        "frontier_node_ratio",
                        "k_constant",
                    )
                ),
                ("max_states_failed", int, None),
            ),
            _planner_type(
                "geometric::BiTRRT",
                None,
                *(
                    (p, float, None)
                    for p in (
                        "range",
                        "temp_change_factor",
                        "init_temperature",
                        "frontier_threshold",
                        "frontier_node_ratio",
                        "cost_threshold",
                    )
                ),
            ),
            _planner_type(
                "geometric::LBTRRT",
                None,
                ("range", float, None),
                ("goal_bias", float, None),
                ("epsilon", float, None),
            ),
            _planner_type("geometric::PDST", None, ("goal_bias", float, None)),
            _planner_type(
                "geometric::STRIDE",
                None,
                ("range", float, None),
                ("goal_bias", float, None),
                ("use_projected_distance", bool, None),
                ("degree", int, None),
                ("max_degree", int, None),
                ("min_degree", int, None),
                ("max_pts_per_leaf", int, None),
                ("estimated_dimension", float, None),
                ("min_valid_path_fraction", float, None),
            ),
            _planner_type(
                "geometric::SPARS",
                None,
                ("stretch_factor", float, None),
                ("sparse_delta_fraction", float, None),
                ("dense_delta_fraction", float, None),
                ("max_failures", int, None),
            ),
            _planner_type(
                "geometric::SPARStwo",
                None,
                ("stretch_factor", float, None),
                ("sparse_delta_fraction", float, None),
                ("dense_delta_fraction", float, None),
                ("max_failures", int, None),
            ),
        )
    }
)

# Value ranges of OMPL parameters, by OMPL name: (lowest, highest, lowest excluded). OMPL throws
# for some values outside them (KPIECE's border fraction, FMT's radius multiplier), takes others
# and misbehaves (a negative range or goal bias); integer parameters are unsigned in OMPL, so
# every integer one is at least 0. Checked when a config is built, so that a bad value is refused
# where it is given (the file, set_planner_params) instead of failing a later plan.
PARAMETER_BOUNDS: Mapping[str, tuple[float, float, bool]] = MappingProxyType(
    {
        "range": (0.0, math.inf, False),
        "goal_bias": (0.0, 1.0, False),
        "border_fraction": (0.0, 1.0, True),
        "failed_expansion_score_factor": (0.0, 1.0, True),
        "min_valid_path_fraction": (0.0, 1.0, False),
        "rewire_factor": (0.0, math.inf, True),
        "prune_threshold": (0.0, 1.0, False),
        "prune_threshold_as_fractional_cost_change": (0.0, 1.0, False),
        "radius_multiplier": (0.0, math.inf, True),
        "temp_change_factor": (0.0, math.inf, True),
        "min_temperature": (0.0, math.inf, False),
        "init_temperature": (0.0, math.inf, False),
        "frontier_threshold": (0.0, math.inf, False),
        "frontier_node_ratio": (0.0, 1.0, False),
        "k_constant": (0.0, math.inf, False),
        "cost_threshold": (0.0, math.inf, False),
        "epsilon": (0.0, math.inf, False),
        "estimated_dimension": (0.0, math.inf, False),
        "stretch_factor": (1.0, math.inf, False),
        "sparse_delta_fraction": (0.0, 1.0, True),
        "dense_delta_fraction": (0.0, 1.0, True),
    }
)

DEFAULT_PLANNER_TYPE = "geometric::RRTConnect"
"""What a group plans with when it names no default config, as MoveIt does."""

# Keys of a planner config that MoveIt's planning context reads itself, never passed to OMPL.
# Only the ones this planner honours are accepted; the others fail loudly rather than be ignored.
CONTEXT_KEYS: Mapping[str, ParameterSpec] = MappingProxyType(
    {
        "type": ParameterSpec("type", str),
        "simplify_solutions": ParameterSpec("simplify_solutions", bool),
        "interpolate": ParameterSpec("interpolate", bool),
        "optimization_objective": ParameterSpec("optimization_objective", str),
    }
)
OPTIMIZATION_OBJECTIVES = ("PathLengthOptimizationObjective",)
"""The objectives the planner here can build (MoveIt's default one)."""

# Group-level keys MoveIt hands down to every config of the group.
GROUP_KEYS: Mapping[str, ParameterSpec] = MappingProxyType(
    {
        "default_planner_config": ParameterSpec("default_planner_config", str),
        "planner_configs": ParameterSpec("planner_configs", str),  # a list of config names
        "projection_evaluator": ParameterSpec("projection_evaluator", str),
        "longest_valid_segment_fraction": ParameterSpec("longest_valid_segment_fraction", float),
        "enforce_joint_model_state_space": ParameterSpec("enforce_joint_model_state_space", bool),
        "enforce_constrained_state_space": ParameterSpec("enforce_constrained_state_space", bool),
    }
)

# Pipeline-level keys: adapters, and the adapters' parameters (kept so the file may set them).
PIPELINE_KEYS: Mapping[str, type[Any]] = MappingProxyType(
    {
        "planning_plugins": list,
        "request_adapters": list,
        "response_adapters": list,
        "start_state_max_bounds_error": float,
        "fix_start_state": bool,
        "default_workspace_bounds": float,
        "display_contacts_topic": str,
        "progress_topic": str,
        "totg": dict,
        "planner_configs": dict,
    }
)
TOTG_KEYS: Mapping[str, float] = MappingProxyType(
    {"path_tolerance": 0.1, "resample_dt": 0.1, "min_angle_change": 0.001}
)
"""AddTimeOptimalParameterization's parameters and their code defaults."""

DEFAULT_REQUEST_ADAPTERS = (
    "default_planning_request_adapters/CheckStartStateBounds",
    "default_planning_request_adapters/CheckStartStateCollision",
    "default_planning_request_adapters/ResolveConstraintFrames",
    "default_planning_request_adapters/ValidateWorkspaceBounds",
)
DEFAULT_RESPONSE_ADAPTERS = (
    "default_planning_response_adapters/AddTimeOptimalParameterization",
    "default_planning_response_adapters/ValidateSolution",
)
KNOWN_ADAPTERS = frozenset(
    DEFAULT_REQUEST_ADAPTERS
    + DEFAULT_RESPONSE_ADAPTERS
    + (
        "default_planning_response_adapters/DisplayMotionPath",
        "default_planning_request_adapters/CheckForStackedConstraints",
    )
)
PLANNING_PLUGINS = ("ompl_interface/OMPLPlanner",)


def _suggest(name: str, valid: Sequence[str]) -> str:
    """Return ' (did you mean X?)' for a near miss, else ''."""
    close = difflib.get_close_matches(name, list(valid), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def coerce(value: object, kind: type[Any], where: str) -> ParameterValue:
    """Return `value` as `kind`, accepting the strings ROS parameters and PyYAML may give.

    PyYAML reads `10e-6` as a string and MoveIt passes every value to OMPL as text, so a string
    that reads as the declared type is accepted.
    """
    if kind is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, int) and value in (0, 1):
            return bool(value)
        if isinstance(value, str) and value.strip().lower() in ("true", "false", "1", "0"):
            return value.strip().lower() in ("true", "1")
        raise PlannerConfigError(f"{where}: expected a bool (true/false/1/0), found {value!r}")
    if kind is int:
        if isinstance(value, bool):
            raise PlannerConfigError(f"{where}: expected an integer, found {value!r}")
        if isinstance(value, int):
            return value
        if isinstance(value, float) and value.is_integer():
            return int(value)
        if isinstance(value, str):
            try:
                return int(value.strip())
            except ValueError:
                pass
        raise PlannerConfigError(f"{where}: expected an integer, found {value!r}")
    if kind is float:
        if isinstance(value, bool):
            raise PlannerConfigError(f"{where}: expected a number, found {value!r}")
        if isinstance(value, int | float):
            number = float(value)
        elif isinstance(value, str):
            try:
                number = float(value.strip())
            except ValueError:
                raise PlannerConfigError(f"{where}: expected a number, found {value!r}") from None
        else:
            raise PlannerConfigError(f"{where}: expected a number, found {value!r}")
        if not math.isfinite(number):
            raise PlannerConfigError(f"{where}: expected a finite number, found {value!r}")
        return number
    if isinstance(value, str) and value:
        return value
    raise PlannerConfigError(f"{where}: expected a non-empty string, found {value!r}")


@dataclass(frozen=True)
class PlannerConfig:
    """A named planner configuration: its OMPL planner type, OMPL parameters and context options."""

    name: str
    planner_type: PlannerType
    parameters: Mapping[str, ParameterValue] = field(default_factory=dict)
    """OMPL parameters by OMPL name, already of their declared type."""
    simplify_solutions: bool = True
    interpolate: bool = True
    longest_valid_segment_fraction: float | None = None
    """Motion-check resolution as a fraction of the state space's extent; None = OMPL's 0.01."""
    projection_evaluator: str | None = None

    def as_strings(self) -> dict[str, str]:
        """Return the key/value strings `get_planner_params` answers (MoveIt keeps them as text)."""
        texts = {"type": self.planner_type.name}
        texts.update({k: _text(v) for k, v in self.parameters.items()})
        if self.longest_valid_segment_fraction is not None:
            texts["longest_valid_segment_fraction"] = _text(self.longest_valid_segment_fraction)
        if self.projection_evaluator is not None:
            texts["projection_evaluator"] = self.projection_evaluator
        return texts


def _text(value: ParameterValue) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    return str(value)


@dataclass(frozen=True)
class GroupPlanning:
    """What one planning group offers: its default config and the configs a request may name."""

    group: str
    default_planner_config: PlannerConfig
    planner_configs: tuple[PlannerConfig, ...]

    def config_ids(self) -> list[str]:
        """Return `<group>[<config>]` for each config, as `query_planner_interface` lists them."""
        return [f"{self.group}[{c.name}]" for c in self.planner_configs]


@dataclass(frozen=True)
class OmplPipelineConfig:
    """The whole `ompl` pipeline: adapters, every planner config and the groups' choices."""

    planner_configs: Mapping[str, PlannerConfig]
    groups: Mapping[str, GroupPlanning]
    planning_plugins: tuple[str, ...] = PLANNING_PLUGINS
    request_adapters: tuple[str, ...] = DEFAULT_REQUEST_ADAPTERS
    response_adapters: tuple[str, ...] = DEFAULT_RESPONSE_ADAPTERS
    totg: Mapping[str, float] = field(default_factory=lambda: TOTG_KEYS)
    source: str = "<dict>"

    def planner_ids(self) -> list[str]:
        """Return the planner ids `query_planner_interface` reports, sorted as MoveIt's map is.

        Each group gives its bare name (the group default) and `<group>[<config>]` per config.
        """
        ids: list[str] = []
        for group in self.groups.values():
            ids.append(group.group)
            ids.extend(group.config_ids())
        return sorted(ids)

    def resolve(self, group: str, planner_id: str = "") -> tuple[PlannerConfig, bool]:
        """Return the config a request's `planner_id` selects for `group`, and whether it matched.

        "" selects the group default; an id without the group name is looked up as
        `<group>[<planner_id>]`, else verbatim; an id that matches nothing falls back to the group
        default (MoveIt warns), reported by False. Raises PlannerConfigError for an unknown group.
        """
        planning = self.group(group)
        if not planner_id or planner_id == group:
            return planning.default_planner_config, True
        by_id = {f"{group}[{c.name}]": c for c in planning.planner_configs}
        key = planner_id if group in planner_id else f"{group}[{planner_id}]"
        if key in by_id:
            return by_id[key], True
        return planning.default_planner_config, False

    def group(self, name: str) -> GroupPlanning:
        """Return the planning of group `name`; PlannerConfigError lists the configured ones."""
        try:
            return self.groups[name]
        except KeyError:
            raise PlannerConfigError(
                f"{self.source}: no OMPL configuration for group {name!r}; "
                f"configured groups: {sorted(self.groups)}{_suggest(name, list(self.groups))}"
            ) from None

    # -- get_planner_params / set_planner_params ------------------------------------------------

    def lookup(self, key: str) -> PlannerConfig | None:
        """Return the config of MoveIt's config map under `key`, None if there is none.

        The keys are the planner ids: `<group>` (the group default) and `<group>[<config>]`.
        """
        group, name = _split_key(key)
        planning = self.groups.get(group)
        if planning is None:
            return None
        if name is None:
            return planning.default_planner_config
        return next((c for c in planning.planner_configs if c.name == name), None)

    def planner_params(self, planner_config: str, group: str = "") -> dict[str, str]:
        """Return what `get_planner_params` answers: the key/value strings of a config.

        As MoveIt does: the entry `planner_config` of the config map, then (when `group` is
        given) the entry `<group>[<planner_config>]` merged in without overriding a key the
        first gave; {} when neither exists.
        """
        merged: dict[str, str] = {}
        keys = [planner_config] + ([f"{group}[{planner_config}]"] if group else [])
        for key in keys:
            found = self.lookup(key)
            if found is not None:
                for name, text in found.as_strings().items():
                    merged.setdefault(name, text)
        return merged

    def with_planner_params(
        self, planner_config: str, group: str, params: Mapping[str, str], *, replace: bool = False
    ) -> OmplPipelineConfig:
        """Return a copy with one config's parameters set, as `set_planner_params` writes them.

        The config is `<group>[<planner_config>]`, or the key `planner_config` itself when
        `group` is empty (`ar_manipulator` is the group default). `replace` drops the config's
        current parameters first (then `type` must be given). A config name the group does not
        have yet is added to it (it needs a `type`). Every value is checked as the file's are;
        PlannerConfigError says which key, value or config was refused and what is valid.
        """
        key = f"{group}[{planner_config}]" if group else planner_config
        where = f"set_planner_params {key}"
        group_name, name = _split_key(key)
        planning = self.groups.get(group_name)
        if planning is None or name == "":
            raise PlannerConfigError(
                f"{where}: no such planner config; valid: {self.planner_ids()}"
                f"{_suggest(key, self.planner_ids())}"
            )
        current = self.lookup(key)
        entry: dict[str, object] = {} if replace or current is None else _entry_of(current)
        new_type = PLANNER_TYPES.get(str(params.get("type", "")).strip())
        if current is not None and new_type is not None and new_type != current.planner_type:
            # The old type's parameters that the new type lacks go with the old type.
            for old_key in current.parameters:
                if old_key not in new_type.parameters:
                    entry.pop(old_key, None)
        entry.update({str(k): v for k, v in params.items()})
        if "type" not in entry:
            raise PlannerConfigError(
                f"{where}: a {'replaced' if replace else 'new'} config needs a 'type' "
                f"(e.g. {DEFAULT_PLANNER_TYPE!r})"
            )
        if isinstance(entry["type"], str):
            entry["type"] = entry["type"].strip()
        built = _planner_config(current.name if current is not None else str(name), entry, where)
        if name is None:
            planning = replace_field(planning, default_planner_config=built)
        elif current is None:
            planning = replace_field(planning, planner_configs=(*planning.planner_configs, built))
        else:
            planning = replace_field(planning, planner_configs=tuple(
                built if c.name == name else c for c in planning.planner_configs))
        groups = dict(self.groups)
        groups[group_name] = planning
        return replace_field(self, groups=MappingProxyType(groups))

    def check_groups(self, group_names: Sequence[str], srdf_source: str = "the SRDF") -> None:
        """Fail if a configured group is not one of `group_names` (the SRDF's groups)."""
        unknown = sorted(set(self.groups) - set(group_names))
        if unknown:
            raise PlannerConfigError(
                f"{self.source}: groups {unknown} are not planning groups of {srdf_source}; "
                f"its groups: {sorted(group_names)}"
            )


def _split_key(key: str) -> tuple[str, str | None]:
    """Return (group, config name) of a config-map key; None as the name of `<group>` itself."""
    if key.endswith("]") and "[" in key:
        group, _, name = key[:-1].partition("[")
        return group, name
    return key, None


def _entry_of(config: PlannerConfig) -> dict[str, object]:
    """Return `config` as the mapping of a planner_configs entry (what parsing built it from)."""
    entry: dict[str, object] = {
        "type": config.planner_type.name,
        **config.parameters,
        "simplify_solutions": config.simplify_solutions,
        "interpolate": config.interpolate,
    }
    if config.longest_valid_segment_fraction is not None:
        entry["longest_valid_segment_fraction"] = config.longest_valid_segment_fraction
    if config.projection_evaluator is not None:
        entry["projection_evaluator"] = config.projection_evaluator
    return entry


def load_ompl_config(path: str | Path) -> OmplPipelineConfig:
    """Read an ompl_planning.yaml file into a validated pipeline config."""
    path = Path(path)
    try:
        document = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as error:
        raise PlannerConfigError(f"{path}: cannot read an OMPL pipeline config: {error}") from error
    return parse_ompl_config(document, source=str(path))


def from_parameters(
    parameters: Mapping[str, object], namespace: str = "ompl", source: str = "move_group parameters"
) -> OmplPipelineConfig:
    """Build the pipeline config from flattened parameters (`ompl.planner_configs.X.type`, ...).

    Names outside `namespace.` are skipped; list values stay lists.
    """
    try:
        nested = unflatten(parameters, namespace)
    except ParameterTreeError as exc:
        raise PlannerConfigError(f"{source}: {exc}") from exc
    return parse_ompl_config(nested, source=source)


def parse_ompl_config(document: object, source: str = "<dict>") -> OmplPipelineConfig:
    """Validate an ompl_planning.yaml mapping (as PyYAML loads it) into a pipeline config."""
    if not isinstance(document, Mapping):
        raise PlannerConfigError(f"{source}: expected a mapping at the top, found {document!r}")
    pipeline = {k: v for k, v in document.items() if k in PIPELINE_KEYS}
    group_entries = {k: v for k, v in document.items() if k not in PIPELINE_KEYS}

    raw_configs = pipeline.get("planner_configs", {})
    if not isinstance(raw_configs, Mapping):
        raise PlannerConfigError(f"{source}: planner_configs must map names to configs")
    bases = {
        name: _planner_config(str(name), entry, f"{source}: planner_configs.{name}")
        for name, entry in raw_configs.items()
    }

    groups = {}
    for group, entry in group_entries.items():
        if not isinstance(entry, Mapping):
            valid = sorted(PIPELINE_KEYS)
            raise PlannerConfigError(
                f"{source}: top-level key {group!r} is neither a pipeline key ({valid}) "
                f"nor a group's mapping{_suggest(str(group), valid)}"
            )
        groups[str(group)] = _group(str(group), entry, bases, source)

    return OmplPipelineConfig(
        planner_configs=MappingProxyType(bases),
        groups=MappingProxyType(groups),
        planning_plugins=_names(
            pipeline, "planning_plugins", PLANNING_PLUGINS, PLANNING_PLUGINS, source
        ),
        request_adapters=_names(
            pipeline, "request_adapters", DEFAULT_REQUEST_ADAPTERS, KNOWN_ADAPTERS, source
        ),
        response_adapters=_names(
            pipeline, "response_adapters", DEFAULT_RESPONSE_ADAPTERS, KNOWN_ADAPTERS, source
        ),
        totg=MappingProxyType(_totg(pipeline.get("totg", {}), source)),
        source=source,
    )


def _names(
    pipeline: Mapping[str, Any],
    key: str,
    default: tuple[str, ...],
    valid: Sequence[str] | frozenset[str],
    source: str,
) -> tuple[str, ...]:
    value = pipeline.get(key, list(default))
    if isinstance(value, str):
        value = [value]  # a single string is accepted, as a one-element string array parameter
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise PlannerConfigError(f"{source}: {key} must be a list of names, found {value!r}")
    for name in value:
        if name not in valid:
            raise PlannerConfigError(
                f"{source}: {key}: unknown {name!r}; valid: {sorted(valid)}"
                f"{_suggest(name, sorted(valid))}"
            )
    return tuple(value)


def _totg(entry: object, source: str) -> dict[str, float]:
    if not isinstance(entry, Mapping):
        raise PlannerConfigError(f"{source}: totg must be a mapping, found {entry!r}")
    values = dict(TOTG_KEYS)
    for key, value in entry.items():
        if key not in TOTG_KEYS:
            raise PlannerConfigError(
                f"{source}: totg.{key} is not a parameter; valid: {sorted(TOTG_KEYS)}"
            )
        values[key] = float(coerce(value, float, f"{source}: totg.{key}"))
    return values


def _planner_config(name: str, entry: object, where: str) -> PlannerConfig:
    if not isinstance(entry, Mapping):
        raise PlannerConfigError(f"{where}: expected a mapping of parameters, found {entry!r}")
    type_name = entry.get("type")
    if type_name is None:
        raise PlannerConfigError(f"{where}: no 'type' (e.g. {DEFAULT_PLANNER_TYPE!r})")
    planner_type = PLANNER_TYPES.get(str(type_name))
    if planner_type is None:
        raise PlannerConfigError(
            f"{where}: unknown planner type {type_name!r}"
            f"{_suggest(str(type_name), list(PLANNER_TYPES))}; valid: {sorted(PLANNER_TYPES)}"
        )
    parameters: dict[str, ParameterValue] = {}
    context: dict[str, ParameterValue] = {}
    for key, value in entry.items():
        key = str(key)
        if key in CONTEXT_KEYS:
            context[key] = coerce(value, CONTEXT_KEYS[key].kind, f"{where}.{key}")
        elif key in planner_type.parameters:
            kind = planner_type.parameters[key].kind
            parameters[key] = _within_bounds(
                key, coerce(value, kind, f"{where}.{key}"), kind, f"{where}.{key}"
            )
        elif key in GROUP_KEYS and key not in ("default_planner_config", "planner_configs"):
            context[key] = coerce(value, GROUP_KEYS[key].kind, f"{where}.{key}")
        else:
            valid = sorted(planner_type.parameters) + sorted(CONTEXT_KEYS)
            raise PlannerConfigError(
                f"{where}: {key!r} is not a parameter of {planner_type.name}"
                f"{_suggest(key, valid)}; valid: {valid}"
            )
    objective = context.get("optimization_objective", OPTIMIZATION_OBJECTIVES[0])
    if objective not in OPTIMIZATION_OBJECTIVES:
        raise PlannerConfigError(
            f"{where}.optimization_objective: {objective!r} is not supported; "
            f"valid: {list(OPTIMIZATION_OBJECTIVES)}"
        )
    return _with_group_settings(
        PlannerConfig(
            name=name, planner_type=planner_type, parameters=MappingProxyType(parameters)
        ),
        context,
        where,
    )


def _within_bounds(
    name: str, value: ParameterValue, kind: type[Any], where: str
) -> ParameterValue:
    """Return `value` if OMPL can take it for parameter `name`, else raise naming the range."""
    if kind is int and isinstance(value, int) and value < 0:
        raise PlannerConfigError(f"{where}: OMPL takes an integer ≥ 0, found {value!r}")
    bounds = PARAMETER_BOUNDS.get(name)
    if bounds is None or kind is not float or isinstance(value, bool):
        return value
    low, high, low_open = bounds
    number = float(value)  # type: ignore[arg-type]
    if number < low or (low_open and number == low) or number > high:
        interval = f"{'(' if low_open else '['}{low:g}, {high:g}{']' if high != math.inf else ')'}"
        raise PlannerConfigError(f"{where}: must be in {interval}, found {value!r}")
    return value


def _with_group_settings(
    config: PlannerConfig, settings: Mapping[str, ParameterValue], where: str
) -> PlannerConfig:
    """Return `config` with context settings applied (its own, or handed down by its group)."""
    fraction = settings.get("longest_valid_segment_fraction", config.longest_valid_segment_fraction)
    if fraction is not None and not 0.0 < float(fraction) <= 1.0:
        raise PlannerConfigError(
            f"{where}.longest_valid_segment_fraction: must be in (0, 1], found {fraction!r}"
        )
    projection = settings.get("projection_evaluator", config.projection_evaluator)
    if projection is not None:
        _check_projection(str(projection), f"{where}.projection_evaluator")
    return PlannerConfig(
        name=config.name,
        planner_type=config.planner_type,
        parameters=config.parameters,
        simplify_solutions=bool(settings.get("simplify_solutions", config.simplify_solutions)),
        interpolate=bool(settings.get("interpolate", config.interpolate)),
        longest_valid_segment_fraction=None if fraction is None else float(fraction),
        projection_evaluator=None if projection is None else str(projection),
    )


def _check_projection(text: str, where: str) -> None:
    """Accept MoveIt's two projection forms: `joints(a,b,...)` and `link(name)`."""
    for form in ("joints(", "link("):
        if text.startswith(form) and text.endswith(")") and text[len(form) : -1].strip():
            return
    raise PlannerConfigError(f"{where}: {text!r} is neither 'joints(j1,j2)' nor 'link(name)'")


def _group(
    group: str, entry: Mapping[str, Any], bases: Mapping[str, PlannerConfig], source: str
) -> GroupPlanning:
    where = f"{source}: {group}"
    for key in entry:
        if key not in GROUP_KEYS:
            raise PlannerConfigError(
                f"{where}: {key!r} is not a group key{_suggest(str(key), list(GROUP_KEYS))}; "
                f"valid: {sorted(GROUP_KEYS)}"
            )
    names = entry.get("planner_configs", [])
    if isinstance(names, str):
        names = [names]
    if not isinstance(names, list):
        raise PlannerConfigError(
            f"{where}.planner_configs: expected a list of names, found {names!r}"
        )

    def base(name: object, key: str) -> PlannerConfig:
        if name not in bases:
            raise PlannerConfigError(
                f"{where}.{key}: {name!r} is not in planner_configs"
                f"{_suggest(str(name), list(bases))}; defined: {sorted(bases)}"
            )
        return bases[str(name)]

    settings = {
        k: coerce(v, GROUP_KEYS[k].kind, f"{where}.{k}")
        for k, v in entry.items()
        if k not in ("default_planner_config", "planner_configs")
    }
    configs = tuple(
        _with_group_settings(base(n, "planner_configs"), settings, f"{where}[{n}]") for n in names
    )
    default_name = entry.get("default_planner_config")
    if default_name is None:
        default = PlannerConfig(group, PLANNER_TYPES[DEFAULT_PLANNER_TYPE])
    else:
        default = base(default_name, "default_planner_config")
    default = _with_group_settings(default, settings, where)
    return GroupPlanning(group=group, default_planner_config=default, planner_configs=configs)
