"""The semantic robot description (SRDF).

Planning groups, named states, passive joints and the link pairs never checked for collision.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from ar4sim.description.errors import (
    InvalidModelError,
    expected_found,
)
from ar4sim.description.urdf import UrdfModel
from ar4sim.description.xml_document import XmlElement, parse_root, read_document


@dataclass(frozen=True)
class Group:
    """A planning group: its joints, links, chains (base, tip) and subgroups, as written."""

    name: str
    joints: tuple[str, ...] = ()
    links: tuple[str, ...] = ()
    chains: tuple[tuple[str, str], ...] = ()
    subgroups: tuple[str, ...] = ()


@dataclass(frozen=True)
class GroupState:
    """A named configuration of a group: joint name → value (rad or m)."""

    name: str
    group: str
    values: dict[str, float]


@dataclass(frozen=True)
class DisabledCollision:
    """Two links never checked against each other, and why (Adjacent, Never, ...)."""

    link1: str
    link2: str
    reason: str = ""


@dataclass(frozen=True)
class SemanticModel:
    """An SRDF: the robot name it belongs to, groups, states, passive joints, disabled pairs."""

    name: str
    groups: dict[str, Group]
    group_states: tuple[GroupState, ...] = ()
    passive_joints: tuple[str, ...] = ()
    disabled_collisions: tuple[DisabledCollision, ...] = ()
    source: str = "<string>"

    def state(self, group: str, name: str) -> GroupState:
        """Return the named state `name` of `group`; raise InvalidModelError listing the valid."""
        for state in self.group_states:
            if state.group == group and state.name == name:
                return state
        valid = [s.name for s in self.group_states if s.group == group]
        raise InvalidModelError(
            expected_found(f"state of group '{group}'", "one of " + ", ".join(valid), repr(name)),
            self.source,
        )

    def disabled_pairs(self) -> set[frozenset[str]]:
        """Return the disabled collision pairs as unordered pairs of link names."""
        return {frozenset((d.link1, d.link2)) for d in self.disabled_collisions}

    def check_against(self, urdf: UrdfModel) -> None:
        """Raise InvalidModelError if this SRDF names a link or joint the URDF does not have."""
        for group in self.groups.values():
            for joint in group.joints:
                self._require(joint, urdf.joints, f"joint of group '{group.name}'")
            for link in group.links:
                self._require(link, urdf.links, f"link of group '{group.name}'")
        for state in self.group_states:
            for joint in state.values:
                self._require(joint, urdf.joints, f"joint of state '{state.name}'")
        for pair in self.disabled_collisions:
            self._require(pair.link1, urdf.links, "link of <disable_collisions>")
            self._require(pair.link2, urdf.links, "link of <disable_collisions>")

    def _require(self, name: str, known: Mapping[str, object], what: str) -> None:
        if name not in known:
            raise InvalidModelError(
                expected_found(what, "a name in the URDF", repr(name)), self.source
            )


def load_srdf(path: str | Path) -> SemanticModel:
    """Read and parse the SRDF file at `path`."""
    text, source = read_document(path, "SRDF")
    return parse_srdf(text, source=source)


def parse_srdf(text: str, source: str = "<string>") -> SemanticModel:
    """Parse SRDF text into a SemanticModel; group states must name a defined group."""
    root = parse_root(text, source, "robot")
    groups: dict[str, Group] = {}
    for element in root.findall("group"):
        group = _group(element)
        if group.name in groups:
            raise InvalidModelError(f"group '{group.name}' defined twice", source, element.line)
        groups[group.name] = group
    states = []
    for element in root.findall("group_state"):
        group_name = element.require("group")
        if group_name not in groups:
            raise InvalidModelError(
                expected_found(
                    f"group of state '{element.get('name')}'",
                    "one of " + ", ".join(groups),
                    repr(group_name),
                ),
                source,
                element.line,
            )
        values = {j.require("name"): j.number("value") for j in element.findall("joint")}
        states.append(GroupState(element.require("name"), group_name, values))
    return SemanticModel(
        name=root.get("name", "") or "",
        groups=groups,
        group_states=tuple(states),
        passive_joints=tuple(p.require("name") for p in root.findall("passive_joint")),
        disabled_collisions=tuple(
            DisabledCollision(d.require("link1"), d.require("link2"), d.get("reason", "") or "")
            for d in root.findall("disable_collisions")
        ),
        source=source,
    )


def _group(element: XmlElement) -> Group:
    return Group(
        name=element.require("name"),
        joints=tuple(j.require("name") for j in element.findall("joint")),
        links=tuple(link.require("name") for link in element.findall("link")),
        chains=tuple(
            (c.require("base_link"), c.require("tip_link")) for c in element.findall("chain")
        ),
        subgroups=tuple(g.require("name") for g in element.findall("group")),
    )
