"""get_planner_params / set_planner_params on the AR4's OMPL configs, and the value ranges the
configs are checked against (file and service alike)."""

from __future__ import annotations

import textwrap

import pytest
import yaml

from ar4sim.packages.index import get_package_share_directory
from ar4sim.planning.planner_config import (
    OmplPipelineConfig,
    PlannerConfigError,
    load_ompl_config,
    parse_ompl_config,
)

CONFIG_FILE = (
    get_package_share_directory("annin_ar4_moveit_config") / "config" / "ompl_planning.yaml"
)
RRTCONNECT = "ar_manipulator[RRTConnectkConfigDefault]"


@pytest.fixture(scope="module")
def ar4() -> OmplPipelineConfig:
    return load_ompl_config(CONFIG_FILE)


def test_get_reads_a_config_by_its_planner_id_or_by_name_and_group(
    ar4: OmplPipelineConfig,
) -> None:
    expected = {"type": "geometric::RRTConnect", "range": "0.0",
                "longest_valid_segment_fraction": "0.01"}
    assert ar4.planner_params(RRTCONNECT) == expected
    assert ar4.planner_params("RRTConnectkConfigDefault", "ar_manipulator") == expected
    kpiece = ar4.planner_params("KPIECEkConfigDefault", "ar_manipulator")
    assert kpiece["border_fraction"] == "0.9" and kpiece["goal_bias"] == "0.05"
    # The bare group is its default config; the gripper group has no segment fraction.
    assert ar4.planner_params("ar_manipulator")["type"] == "geometric::RRTConnect"
    assert "longest_valid_segment_fraction" not in ar4.planner_params(
        "RRTConnectkConfigDefault", "ar_gripper")
    # A name without its group, or an unknown config, is no key of MoveIt's map: nothing.
    assert ar4.planner_params("RRTConnectkConfigDefault") == {}
    assert ar4.planner_params("NoSuchConfig", "ar_manipulator") == {}


def test_set_changes_one_config_and_leaves_the_rest(ar4: OmplPipelineConfig) -> None:
    changed = ar4.with_planner_params("RRTConnectkConfigDefault", "ar_manipulator",
                                      {"range": "0.25", "intermediate_states": "true"})
    assert changed.planner_params(RRTCONNECT) == {
        "type": "geometric::RRTConnect", "range": "0.25", "intermediate_states": "1",
        "longest_valid_segment_fraction": "0.01"}
    config, matched = changed.resolve("ar_manipulator", "RRTConnectkConfigDefault")
    assert matched and config.parameters["range"] == 0.25
    # The original is untouched, and so are the group default and the other group.
    assert ar4.planner_params(RRTCONNECT)["range"] == "0.0"
    assert changed.planner_params("ar_manipulator")["range"] == "0.0"
    assert changed.planner_params("RRTConnectkConfigDefault", "ar_gripper")["range"] == "0.0"
    assert changed.planner_ids() == ar4.planner_ids()


def test_set_with_an_empty_group_writes_the_key_itself(ar4: OmplPipelineConfig) -> None:
    default = ar4.with_planner_params("ar_manipulator", "", {"range": "0.5"})
    assert default.resolve("ar_manipulator", "")[0].parameters["range"] == 0.5
    by_id = ar4.with_planner_params(RRTCONNECT, "", {"range": "0.3"})
    assert by_id.planner_params(RRTCONNECT)["range"] == "0.3"


def test_replace_clears_first_and_a_new_type_drops_what_it_lacks(
    ar4: OmplPipelineConfig,
) -> None:
    replaced = ar4.with_planner_params("KPIECEkConfigDefault", "ar_manipulator",
                                       {"type": "geometric::KPIECE", "range": "0.1"},
                                       replace=True)
    assert replaced.planner_params("KPIECEkConfigDefault", "ar_manipulator") == {
        "type": "geometric::KPIECE", "range": "0.1"}
    retyped = ar4.with_planner_params("RRTkConfigDefault", "ar_manipulator",
                                      {"type": "geometric::RRTConnect"})
    params = retyped.planner_params("RRTkConfigDefault", "ar_manipulator")
    assert params["type"] == "geometric::RRTConnect" and "goal_bias" not in params
    assert params["range"] == "0.0"


def test_a_new_config_joins_the_group_and_the_planner_ids(ar4: OmplPipelineConfig) -> None:
    added = ar4.with_planner_params("FastRRT", "ar_manipulator",
                                    {"type": "geometric::RRT", "goal_bias": "0.2"})
    assert "ar_manipulator[FastRRT]" in added.planner_ids()
    assert len(added.planner_ids()) == len(ar4.planner_ids()) + 1
    config, matched = added.resolve("ar_manipulator", "FastRRT")
    assert matched and config.planner_type.name == "geometric::RRT"
    assert config.parameters == {"goal_bias": 0.2}
    assert config.longest_valid_segment_fraction is None  # only the file's group list has it


@pytest.mark.parametrize(
    ("config", "group", "params", "replace", "message"),
    [
        ("RRTConnectkConfigDefault", "ar_manipulator", {"range": "far"}, False,
         "range: expected a number, found 'far'"),
        ("RRTConnectkConfigDefault", "ar_manipulator", {"range": "-1"}, False,
         "range: must be in [0, inf)"),
        ("RRTkConfigDefault", "ar_manipulator", {"goal_bias": "1.5"}, False,
         "goal_bias: must be in [0, 1]"),
        ("KPIECEkConfigDefault", "ar_manipulator", {"border_fraction": "0"}, False,
         "border_fraction: must be in (0, 1]"),
        ("PRMkConfigDefault", "ar_manipulator", {"max_nearest_neighbors": "-3"}, False,
         "OMPL takes an integer ≥ 0"),
        ("RRTConnectkConfigDefault", "ar_manipulator", {"goal_bias": "0.1"}, False,
         "'goal_bias' is not a parameter of geometric::RRTConnect"),
        ("RRTConnectkConfigDefault", "ar_manipulator", {"type": "geometric::RRTConect"}, False,
         "did you mean 'geometric::RRTConnect'"),
        ("RRTConnectkConfigDefault", "ar_manipulator", {"range": "0.1"}, True,
         "a replaced config needs a 'type'"),
        ("Brand", "ar_manipulator", {"range": "0.1"}, False, "a new config needs a 'type'"),
        ("RRTConnectkConfigDefault", "ghost", {"range": "0.1"}, False,
         "ghost[RRTConnectkConfigDefault]: no such planner config; valid: "),
        ("RRTConnectkConfigDefault", "", {"range": "0.1"}, False, "no such planner config"),
        ("RRTConnectkConfigDefault", "ar_manipulator",
         {"longest_valid_segment_fraction": "2"}, False, "must be in (0, 1]"),
    ],
)
def test_a_value_ompl_cannot_take_is_refused_naming_what_is_valid(
    ar4: OmplPipelineConfig, config: str, group: str, params: dict[str, str], replace: bool,
    message: str,
) -> None:
    with pytest.raises(PlannerConfigError) as refused:
        ar4.with_planner_params(config, group, params, replace=replace)
    assert message in str(refused.value)
    assert "set_planner_params" in str(refused.value)


def test_the_file_is_held_to_the_same_ranges() -> None:
    document = textwrap.dedent("""
        planner_configs:
          KPIECEkConfigDefault:
            type: geometric::KPIECE
            border_fraction: 1.5
        ar_manipulator:
          planner_configs: [KPIECEkConfigDefault]
    """)
    with pytest.raises(PlannerConfigError, match=r"border_fraction: must be in \(0, 1\]"):
        parse_ompl_config(yaml.safe_load(document), source="ompl.yaml")
