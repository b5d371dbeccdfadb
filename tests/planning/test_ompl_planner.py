"""OMPL pipeline configuration (ompl_planning.yaml) and joint-space planning with OMPL."""

from __future__ import annotations

import math
import random
import textwrap
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pytest
import yaml

from ar4sim.description.kinematics import KinematicTree
from ar4sim.description.srdf import parse_srdf
from ar4sim.description.urdf import parse_urdf
from ar4sim.packages.index import get_package_share_directory
from ar4sim.parameter_tree import flatten
from ar4sim.planning.error_codes import MoveItErrorCodes
from ar4sim.planning.ompl_planner import (
    GoalRegion,
    PlanningRequest,
    PlanningRequestError,
    PlanStatus,
    plan,
    set_ompl_log_level,
)
from ar4sim.planning.planner_config import (
    PLANNER_TYPES,
    OmplPipelineConfig,
    PlannerConfig,
    PlannerConfigError,
    from_parameters,
    load_ompl_config,
    parse_ompl_config,
)
from description.ar4_files import gazebo_urdf, srdf

CONFIG_FILE = (
    get_package_share_directory("annin_ar4_moveit_config") / "config" / "ompl_planning.yaml"
)
AR4_CONFIGS = (
    "BKPIECEkConfigDefault",
    "ESTkConfigDefault",
    "KPIECEkConfigDefault",
    "LBKPIECEkConfigDefault",
    "PRMkConfigDefault",
    "PRMstarkConfigDefault",
    "RRTConnectkConfigDefault",
    "RRTkConfigDefault",
    "RRTstarkConfigDefault",
    "SBLkConfigDefault",
    "TRRTkConfigDefault",
)
# Planners that return at the first solution (the others refine until the time is up).
FEASIBILITY_CONFIGS = (
    "RRTConnectkConfigDefault",
    "RRTkConfigDefault",
    "KPIECEkConfigDefault",
    "BKPIECEkConfigDefault",
    "LBKPIECEkConfigDefault",
    "PRMkConfigDefault",
)

set_ompl_log_level("error")


@pytest.fixture(scope="module")
def ar4() -> OmplPipelineConfig:
    return load_ompl_config(CONFIG_FILE)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "ompl_planning.yaml"
    path.write_text(textwrap.dedent(text))
    return path


# -- configuration ---------------------------------------------------------------------------


def test_ar4_file_lists_the_24_planner_ids_of_both_groups(ar4: OmplPipelineConfig) -> None:
    expected = sorted(
        ["ar_gripper", "ar_manipulator"]
        + [f"{group}[{name}]" for group in ("ar_gripper", "ar_manipulator") for name in AR4_CONFIGS]
    )
    assert ar4.planner_ids() == expected
    assert len(expected) == 24


def test_ar4_groups_are_the_srdf_groups_with_their_defaults(ar4: OmplPipelineConfig) -> None:
    semantic = parse_srdf(srdf())
    ar4.check_groups(list(semantic.groups), "ar.srdf.xacro")
    arm = ar4.group("ar_manipulator")
    assert arm.default_planner_config.name == "RRTConnectkConfigDefault"
    assert arm.default_planner_config.planner_type.name == "geometric::RRTConnect"
    assert arm.default_planner_config.longest_valid_segment_fraction == 0.01
    assert all(c.longest_valid_segment_fraction == 0.01 for c in arm.planner_configs)
    gripper = ar4.group("ar_gripper")
    assert gripper.default_planner_config.longest_valid_segment_fraction is None
    with pytest.raises(PlannerConfigError, match=r"groups \['left_arm'\] are not planning groups"):
        parse_ompl_config({"left_arm": {}}).check_groups(list(semantic.groups))


def test_ar4_file_parameters_carry_the_spec_values(ar4: OmplPipelineConfig) -> None:
    assert ar4.request_adapters[0] == "default_planning_request_adapters/CheckStartStateBounds"
    assert len(ar4.request_adapters) == 4
    assert ar4.response_adapters == (
        "default_planning_response_adapters/AddTimeOptimalParameterization",
        "default_planning_response_adapters/ValidateSolution",
    )
    configs = ar4.planner_configs
    assert dict(configs["KPIECEkConfigDefault"].parameters) == {
        "range": 0.0,
        "goal_bias": 0.05,
        "border_fraction": 0.9,
        "failed_expansion_score_factor": 0.5,
        "min_valid_path_fraction": 0.5,
    }
    assert configs["RRTstarkConfigDefault"].parameters["delay_collision_checking"] is True
    assert configs["TRRTkConfigDefault"].parameters["init_temperature"] == pytest.approx(10e-6)
    assert configs["PRMkConfigDefault"].parameters["max_nearest_neighbors"] == 10
    assert configs["PRMstarkConfigDefault"].parameters == {}
    assert ar4.totg == {"path_tolerance": 0.1, "resample_dt": 0.1, "min_angle_change": 0.001}


def test_flattened_parameters_give_the_same_config(ar4: OmplPipelineConfig) -> None:
    document = yaml.safe_load(CONFIG_FILE.read_text())
    flat = flatten(document, "ompl")
    # ROS parameters arrive as text where a launch file wrote text: "10e-6" must still read.
    flat["ompl.planner_configs.TRRTkConfigDefault.init_temperature"] = "10e-6"
    flat["ompl.planner_configs.RRTstarkConfigDefault.delay_collision_checking"] = "1"
    flat["other.parameter"] = 3
    from_params = from_parameters(flat)
    assert from_params.planner_ids() == ar4.planner_ids()
    for name, config in ar4.planner_configs.items():
        assert from_params.planner_configs[name].parameters == config.parameters
    arm = from_params.group("ar_manipulator").default_planner_config
    assert arm.as_strings() == {
        "type": "geometric::RRTConnect",
        "range": "0.0",
        "longest_valid_segment_fraction": "0.01",
    }


def test_unknown_planner_type_names_file_config_and_valid_types(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """
        planner_configs:
          FastkConfig:
            type: geometric::RRTConect
        """,
    )
    with pytest.raises(PlannerConfigError) as caught:
        load_ompl_config(path)
    text = str(caught.value)
    assert str(path) in text and "FastkConfig" in text
    assert "did you mean 'geometric::RRTConnect'" in text and "geometric::PRMstar" in text


def test_unknown_parameter_names_planner_and_valid_parameters(tmp_path: Path) -> None:
    # The upstream AR4 file's misspelling: OMPL's TRRT has no such parameter.
    path = _write(
        tmp_path,
        """
        planner_configs:
          TRRTkConfigDefault:
            type: geometric::TRRT
            frountier_threshold: 0.0
        """,
    )
    with pytest.raises(PlannerConfigError) as caught:
        load_ompl_config(path)
    text = str(caught.value)
    assert "planner_configs.TRRTkConfigDefault" in text and "geometric::TRRT" in text
    assert "did you mean 'frontier_threshold'" in text and "'k_constant'" in text


@pytest.mark.parametrize(
    ("document", "message"),
    [
        ({"planner_configs": {"A": {"range": 1.0}}}, r"planner_configs\.A: no 'type'"),
        (
            {"planner_configs": {"A": {"type": "geometric::RRT", "goal_bias": "lots"}}},
            r"A\.goal_bias: expected a number, found 'lots'",
        ),
        (
            {"planner_configs": {"A": {"type": "geometric::RRTstar", "tree_pruning": 2}}},
            r"tree_pruning: expected a bool",
        ),
        ({"arm": {"default_planner_config": "Missing"}}, r"arm\.default_planner_config: 'Missing'"),
        ({"arm": {"planner_configz": []}}, r"'planner_configz' is not a group key"),
        (
            {"arm": {"longest_valid_segment_fraction": 0.0}},
            r"longest_valid_segment_fraction: must be in \(0, 1\]",
        ),
        ({"arm": {"projection_evaluator": "joint_1"}}, r"neither 'joints\(j1,j2\)'"),
        ({"request_adapters": ["default_planning_request_adapters/Nope"]}, r"unknown 'default_"),
        ({"start_state_max_bounds_error": 0.1, "stray": 3}, r"'stray' is neither a pipeline key"),
        (
            {"planner_configs": {"A": {"type": "geometric::RRT", "optimization_objective": "X"}}},
            r"'X' is not supported; valid: \['PathLengthOptimizationObjective'\]",
        ),
    ],
)
def test_invalid_configuration_is_rejected_with_what_is_valid(document: dict, message: str) -> None:
    with pytest.raises(PlannerConfigError, match=message):
        parse_ompl_config(document, source="inline")


def test_group_without_default_plans_with_rrtconnect() -> None:
    config = parse_ompl_config({"arm": {"planner_configs": []}})
    assert config.planner_ids() == ["arm"]
    assert config.group("arm").default_planner_config.planner_type.name == "geometric::RRTConnect"


def test_planner_id_resolution_follows_moveit(ar4: OmplPipelineConfig) -> None:
    assert ar4.resolve("ar_manipulator", "") == (
        ar4.group("ar_manipulator").default_planner_config,
        True,
    )
    config, found = ar4.resolve("ar_manipulator", "RRTkConfigDefault")
    assert (config.name, found) == ("RRTkConfigDefault", True)
    config, found = ar4.resolve("ar_manipulator", "ar_manipulator[PRMkConfigDefault]")
    assert (config.name, found) == ("PRMkConfigDefault", True)
    config, found = ar4.resolve("ar_manipulator", "NoSuchPlanner")
    assert (config.name, found) == ("RRTConnectkConfigDefault", False)
    with pytest.raises(
        PlannerConfigError, match=r"configured groups: \['ar_gripper', 'ar_manipulator'\]"
    ):
        ar4.resolve("manipulator", "")


def test_binding_availability_of_the_ar4_planner_types(ar4: OmplPipelineConfig) -> None:
    available = {
        name for name, config in ar4.planner_configs.items() if config.planner_type.available
    }
    assert available == set(FEASIBILITY_CONFIGS) | {
        "RRTstarkConfigDefault",
        "PRMstarkConfigDefault",
    }
    # Every type marked available really is in the bindings, with every setter it names.
    from ompl import geometric

    for planner_type in PLANNER_TYPES.values():
        if planner_type.ompl_class is None:
            continue
        cls = getattr(geometric, planner_type.ompl_class)
        for spec in planner_type.parameters.values():
            assert spec.setter is not None and hasattr(cls, spec.setter), (planner_type.name, spec)


# -- planning on a toy joint space -------------------------------------------------------------

BOUNDS = [(-3.0, 3.0)] * 6
START = [-1.0] * 6
GOAL = [1.0] * 6


def wall(q: Sequence[float]) -> bool:
    """Valid unless inside a box that spans joint 0 ∈ (-0.5, 0.5) and the others ∈ (-2.5, 2.5).

    The straight line from START to GOAL crosses it; a path must leave the box through the
    margin in some other joint beyond ±2.5.
    """
    return not (-0.5 < q[0] < 0.5 and all(-2.5 < v < 2.5 for v in q[1:]))


# The motion-check resolution of the toy space: 1 % of its extent, ‖(6, …, 6)‖ = 6·√6.
SEGMENT = 0.01 * 6.0 * math.sqrt(6.0)


def _assert_collision_free(path: Sequence[Sequence[float]], step: float = SEGMENT) -> None:
    """Check the path the way OMPL checks motions: states at most `step` apart.

    Finer checks may find a corner clipped between two checked states: discrete checking, as
    MoveIt's, only guarantees validity at its resolution.
    """
    for a, b in zip(path, path[1:], strict=False):
        a_, b_ = np.asarray(a), np.asarray(b)
        count = max(1, math.ceil(np.linalg.norm(b_ - a_) / step))
        for k in range(count + 1):
            assert wall(a_ + (b_ - a_) * k / count), (a, b)


@pytest.mark.parametrize("name", FEASIBILITY_CONFIGS)
def test_feasibility_planners_go_around_the_wall(ar4: OmplPipelineConfig, name: str) -> None:
    config = ar4.resolve("ar_manipulator", name)[0]
    result = plan(PlanningRequest(BOUNDS, wall, START, GOAL, allowed_planning_time_s=2.0), config)
    assert result.status is PlanStatus.SOLVED, result.message
    assert result.error_code is MoveItErrorCodes.SUCCESS
    assert result.planner_id == name
    assert result.path[0] == pytest.approx(START)
    assert result.path[-1] == pytest.approx(GOAL, abs=1e-4)
    assert max(max(abs(v) for v in q[1:]) for q in result.path) >= 2.5  # went through the margin
    _assert_collision_free(result.path)
    # Interpolated to the motion-check resolution, so every checked state is a waypoint.
    gaps = [math.dist(a, b) for a, b in zip(result.path, result.path[1:], strict=False)]
    assert max(gaps) <= SEGMENT + 1e-9
    assert all(wall(q) for q in result.path)
    assert 0.0 < result.planning_time_s < 2.0


@pytest.mark.parametrize("name", ["RRTstarkConfigDefault", "PRMstarkConfigDefault"])
def test_optimising_planners_use_the_budget_and_solve(ar4: OmplPipelineConfig, name: str) -> None:
    config = ar4.resolve("ar_manipulator", name)[0]
    result = plan(PlanningRequest(BOUNDS, wall, START, GOAL, allowed_planning_time_s=0.3), config)
    assert result.status is PlanStatus.SOLVED, result.message
    _assert_collision_free(result.path)
    assert 0.25 < result.planning_time_s < 0.5


def test_planner_missing_from_the_bindings_fails_with_a_status(ar4: OmplPipelineConfig) -> None:
    config = ar4.resolve("ar_manipulator", "SBLkConfigDefault")[0]
    result = plan(PlanningRequest(BOUNDS, wall, START, GOAL), config)
    assert result.status is PlanStatus.FAILED and result.path == ()
    assert "geometric::SBL" in result.message and "bindings" in result.message
    assert result.error_code is MoveItErrorCodes.PLANNING_FAILED


def test_invalid_start_and_goal_are_statuses(ar4: OmplPipelineConfig) -> None:
    config = ar4.group("ar_manipulator").default_planner_config
    inside = [0.0] * 6
    cases = [
        (inside, GOAL, PlanStatus.INVALID_START, MoveItErrorCodes.START_STATE_INVALID, "invalid"),
        (
            [3.5] + [0.0] * 5,
            GOAL,
            PlanStatus.INVALID_START,
            MoveItErrorCodes.START_STATE_INVALID,
            "out of bounds",
        ),
        (START, inside, PlanStatus.INVALID_GOAL, MoveItErrorCodes.GOAL_STATE_INVALID, "invalid"),
        (
            START,
            [0.0] * 5 + [-4.0],
            PlanStatus.INVALID_GOAL,
            MoveItErrorCodes.GOAL_STATE_INVALID,
            "out of bounds",
        ),
    ]
    for start, goal, status, code, words in cases:
        result = plan(PlanningRequest(BOUNDS, wall, start, goal), config)
        assert (result.status, result.error_code) == (status, code), (start, goal)
        assert words in result.message and result.path == ()


def test_unreachable_goal_ends_at_the_budget_without_a_solution(ar4: OmplPipelineConfig) -> None:
    def sealed(q: Sequence[float]) -> bool:  # joint 0 ∈ (-0.5, 0.5) is forbidden everywhere
        return not -0.5 < q[0] < 0.5

    config = ar4.group("ar_manipulator").default_planner_config
    result = plan(PlanningRequest(BOUNDS, sealed, START, GOAL, allowed_planning_time_s=0.2), config)
    assert result.status in (PlanStatus.APPROXIMATE, PlanStatus.TIMED_OUT)
    assert result.error_code is MoveItErrorCodes.TIMED_OUT  # the solve used the whole budget
    assert 0.19 < result.planning_time_s < 0.4
    assert all(sealed(q) for q in result.path)


def test_a_raising_validity_checker_counts_as_invalid_and_never_escapes(
    ar4: OmplPipelineConfig,
) -> None:
    raised = 0

    def flaky(q: Sequence[float]) -> bool:
        nonlocal raised
        if q[1] > 2.0:
            raised += 1
            raise RuntimeError("scene not ready")
        return wall(q)

    config = ar4.group("ar_manipulator").default_planner_config
    result = plan(PlanningRequest(BOUNDS, flaky, START, GOAL, allowed_planning_time_s=2.0), config)
    assert result.status is PlanStatus.SOLVED, result.message
    # Every raise was counted (how many there are is up to OMPL's sampling), and the path keeps
    # out of where the checker raised.
    assert result.invalid_state_checks == raised
    assert all(q[1] <= 2.0 for q in result.path)

    def broken(q: Sequence[float]) -> bool:
        raise ValueError("no scene")

    result = plan(PlanningRequest(BOUNDS, broken, START, GOAL), config)
    assert result.status is PlanStatus.INVALID_START
    assert "ValueError: no scene" in result.message


def test_goal_region_from_a_sampler_and_distance(ar4: OmplPipelineConfig) -> None:
    rng = random.Random(7)

    def sample() -> list[float]:  # the half-space joint 0 ≥ 1.2, other joints anywhere near 0
        return [rng.uniform(1.2, 2.0)] + [rng.uniform(-1.0, 1.0) for _ in range(5)]

    region = GoalRegion(sample=sample, distance=lambda q: max(0.0, 1.2 - q[0]), threshold=1e-3)
    config = ar4.group("ar_manipulator").default_planner_config
    result = plan(PlanningRequest(BOUNDS, wall, START, region, allowed_planning_time_s=2.0), config)
    assert result.status is PlanStatus.SOLVED, result.message
    assert result.path[-1][0] >= 1.2 - 1e-3
    _assert_collision_free(result.path)

    no_goal = GoalRegion(sample=lambda: None, distance=lambda q: 1.0)
    result = plan(PlanningRequest(BOUNDS, wall, START, no_goal), config)
    assert result.status is PlanStatus.INVALID_GOAL and "no state in the region" in result.message


def test_several_attempts_share_the_budget_and_all_solve(ar4: OmplPipelineConfig) -> None:
    config = ar4.group("ar_manipulator").default_planner_config
    request = PlanningRequest(
        BOUNDS, wall, START, GOAL, allowed_planning_time_s=2.0, num_planning_attempts=4
    )
    result = plan(request, config)
    assert result.status is PlanStatus.SOLVED and result.attempts_solved == 4
    assert result.planning_time_s < 2.0


def test_request_is_validated_when_built() -> None:
    with pytest.raises(PlanningRequestError, match="start has 5 values for 6 joints"):
        PlanningRequest(BOUNDS, wall, START[:5], GOAL)
    with pytest.raises(PlanningRequestError, match=r"bounds\[1\] = \(1.0, -1.0\)"):
        PlanningRequest([(-1.0, 1.0), (1.0, -1.0)], wall, [0, 0], [0, 0])
    with pytest.raises(PlanningRequestError, match="goal has 2 values"):
        PlanningRequest(BOUNDS, wall, START, [0.0, 0.0])
    request = PlanningRequest(
        BOUNDS, wall, START, GOAL, allowed_planning_time_s=0.0, num_planning_attempts=0
    )
    assert (request.planning_time_s, request.attempts) == (1.0, 1)


def test_simplification_and_interpolation_can_be_switched_off() -> None:
    raw = PlannerConfig(
        "raw", PLANNER_TYPES["geometric::RRTConnect"], simplify_solutions=False, interpolate=False
    )
    result = plan(PlanningRequest(BOUNDS, wall, START, GOAL, allowed_planning_time_s=2.0), raw)
    assert result.status is PlanStatus.SOLVED
    assert len(result.path) < 40  # the tree's own vertices, not 1 %-of-extent steps
    _assert_collision_free(result.path)


# -- the real arm ------------------------------------------------------------------------------


def test_ar4_arm_plans_over_a_table_with_its_real_limits(ar4: OmplPipelineConfig) -> None:
    """Joint bounds from the AR4 URDF; valid = the flange (link_6) stays 0.15 m above the base."""
    model = parse_urdf(gazebo_urdf())
    semantic = parse_srdf(srdf())
    joints = [j for j in semantic.groups["ar_manipulator"].joints if model.joints[j].moves]
    assert joints == [f"joint_{i}" for i in range(1, 7)]
    limits = [model.joints[j].limit for j in joints]
    bounds = [(lim.lower, lim.upper) for lim in limits if lim is not None]
    tree = KinematicTree(model)

    def above_table(q: Sequence[float]) -> bool:
        return float(tree.link_pose("link_6", dict(zip(joints, q, strict=True)))[2, 3]) > 0.15

    upright = semantic.state("ar_manipulator", "upright").values
    start = [upright[j] for j in joints]
    goal = [2.5, 0.9, -0.6, 0.0, 0.5, 0.0]  # swung round and reaching forward and down
    assert above_table(start) and above_table(goal)
    config, _ = ar4.resolve("ar_manipulator", "")
    result = plan(
        PlanningRequest(bounds, above_table, start, goal, allowed_planning_time_s=2.0), config
    )
    assert result.status is PlanStatus.SOLVED, result.message
    assert all(above_table(q) for q in result.path)
    assert all(
        low <= v <= high for q in result.path for v, (low, high) in zip(q, bounds, strict=True)
    )
    assert result.path[-1] == pytest.approx(goal, abs=1e-4)


def test_ar4_arm_plans_around_a_post_in_the_planning_scene(ar4: OmplPipelineConfig) -> None:
    """The real arm in the planning scene: a post stands where the straight swing would pass."""
    from ar4sim.planning.objects import CollisionObject, Shape
    from ar4sim.planning.scene import PlanningScene
    from ar4sim.sim.pose import Pose

    scene = PlanningScene(gazebo_urdf(), srdf())
    through = [0.0, 0.9, -0.6, 0.0, 0.5, 0.0]  # reaching forward and down over -y
    x, y, _ = scene.pose_of("link_6", through).position
    scene.add_object(CollisionObject("post", (Shape.box(0.08, 0.08, 0.6),), Pose((x, y, 0.3))))
    checker = scene.validity_checker()

    def valid(q: Sequence[float]) -> bool:
        return checker.check(q).valid

    start, goal = [-1.2, *through[1:]], [1.2, *through[1:]]
    assert valid(start) and valid(goal) and not valid(through)
    bounds = [(b.lower, b.upper) for b in scene.bounds]
    config, _ = ar4.resolve("ar_manipulator", "")
    result = plan(PlanningRequest(bounds, valid, start, goal, allowed_planning_time_s=5.0), config)
    assert result.status is PlanStatus.SOLVED, result.message
    assert all(valid(q) for q in result.path)
    assert result.path[-1] == pytest.approx(goal, abs=1e-4)
