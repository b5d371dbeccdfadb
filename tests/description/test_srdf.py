"""The AR4 semantic description and the errors of bad SRDF."""

from __future__ import annotations

import pytest

from ar4sim.description.errors import InvalidModelError
from ar4sim.description.srdf import parse_srdf
from ar4sim.description.urdf import parse_urdf

from .ar4_files import expand, gazebo_urdf, srdf

PAIRS = {
    ("base_link", "link_1"), ("link_1", "link_2"), ("link_1", "link_3"), ("link_2", "link_3"),
    ("link_3", "link_4"), ("link_3", "link_5"), ("link_3", "link_6"), ("link_4", "link_5"),
    ("link_5", "link_6"), ("gripper_base_link", "gripper_jaw1_link"),
    ("gripper_base_link", "gripper_jaw2_link"), ("gripper_jaw1_link", "gripper_jaw2_link"),
    ("link_6", "gripper_base_link"), ("link_5", "gripper_base_link"),
}


def test_groups_states_and_pairs_are_the_facts() -> None:
    model = parse_srdf(srdf("mk3"))
    assert model.name == "mk3"
    arm, gripper = model.groups["ar_manipulator"], model.groups["ar_gripper"]
    assert arm.joints == tuple(f"joint_{i}" for i in range(1, 7)) + ("ee_joint",)
    assert gripper.links == ("gripper_base_link", "gripper_jaw1_link", "gripper_jaw2_link")
    assert gripper.joints == ("gripper_jaw1_joint",)
    assert model.passive_joints == ("gripper_jaw2_joint",)
    assert model.state("ar_manipulator", "home").values == {f"joint_{i}": 0.0 for i in range(1, 7)}
    assert model.state("ar_manipulator", "upright").values == {
        "joint_1": 0.0, "joint_2": -0.087, "joint_3": -1.4, "joint_4": 0.0, "joint_5": 0.0,
        "joint_6": 0.0,
    }
    assert model.state("ar_gripper", "open").values == {"gripper_jaw1_joint": 0.014}
    assert model.state("ar_gripper", "closed").values == {"gripper_jaw1_joint": 0.0}
    assert model.disabled_pairs() == {frozenset(p) for p in PAIRS}
    model.check_against(parse_urdf(gazebo_urdf("mk3")))


def test_prefixed_srdf_matches_a_prefixed_urdf() -> None:
    model = parse_srdf(srdf("mk1", tf_prefix="right_"))
    urdf = parse_urdf(expand("ar.urdf.xacro", (("ar_model", "mk1"), ("tf_prefix", "right_"))))
    model.check_against(urdf)
    with pytest.raises(InvalidModelError, match="'right_joint_1'"):
        model.check_against(parse_urdf(gazebo_urdf("mk1")))


def test_unknown_state_lists_the_valid_ones() -> None:
    with pytest.raises(InvalidModelError, match="expected one of home, upright, found 'away'"):
        parse_srdf(srdf("mk3")).state("ar_manipulator", "away")


def test_state_of_an_unknown_group_names_its_line() -> None:
    text = ('<robot name="r">\n<group name="g"><joint name="j"/></group>\n'
            '<group_state name="s" group="h"><joint name="j" value="0"/></group_state>\n</robot>')
    with pytest.raises(InvalidModelError) as caught:
        parse_srdf(text, source="r.srdf")
    assert str(caught.value).startswith("r.srdf:3:")
    assert "expected one of g, found 'h'" in str(caught.value)
