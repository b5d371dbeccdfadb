"""Dotted parameter names and the trees of their YAML, both ways (ar4sim.parameter_tree)."""

from __future__ import annotations

import pytest

from ar4sim.parameter_tree import ParameterTreeError, flatten, unflatten

TREE = {"joint_1": {"has_velocity_limits": True, "max_velocity": 2.0},
        "planning_plugins": ["ompl_interface/OMPLPlanner"], "scale": 0.5}


def test_flatten_names_every_leaf_and_unflatten_gives_the_tree_back() -> None:
    flat = flatten(TREE, "limits")
    assert flat == {"limits.joint_1.has_velocity_limits": True,
                    "limits.joint_1.max_velocity": 2.0,
                    "limits.planning_plugins": ["ompl_interface/OMPLPlanner"],
                    "limits.scale": 0.5}
    assert unflatten({**flat, "other.x": 1}, "limits") == TREE
    assert flatten(TREE)["joint_1.max_velocity"] == 2.0  # no prefix: the names as they are


def test_a_value_with_sub_parameters_is_refused() -> None:
    with pytest.raises(ParameterTreeError, match="'p.a.b' nests under 'a'"):
        unflatten({"p.a": 1, "p.a.b": 2}, "p")
