"""The named states a planning panel offers: the SRDF's group states, arm group first.

RViz lists the group states of the group it plans; the panel lists those of the arm group by
their bare names (`home`, `upright`) and the other groups' as `<group>: <name>` (`ar_gripper:
open`); a goal for one of those is planned for its own group.
"""

from __future__ import annotations

from dataclasses import dataclass

from ar4sim.viewer.errors import ViewerError

#: The arm's group, whose states are listed first; an SRDF without it takes its first group.
ARM_GROUP = "ar_manipulator"


@dataclass(frozen=True)
class NamedState:
    """One group state of the SRDF: its group, name and joint positions (rad or m)."""

    group: str
    name: str
    positions: dict[str, float]

    def label(self, arm_group: str) -> str:
        """Return how the panel lists this state (bare name for the arm group's)."""
        return self.name if self.group == arm_group else f"{self.group}: {self.name}"


@dataclass(frozen=True)
class NamedStates:
    """The SRDF's group states, with the group the arm plans."""

    arm_group: str
    states: tuple[NamedState, ...]

    def labels(self) -> list[str]:
        """Return the states' labels, the arm group's first, each group in the SRDF's order."""
        ordered = [s for s in self.states if s.group == self.arm_group]
        ordered += [s for s in self.states if s.group != self.arm_group]
        return [s.label(self.arm_group) for s in ordered]

    def by_label(self, label: str) -> NamedState:
        """Return the state listed as `label`; raise ViewerError naming the valid labels."""
        for state in self.states:
            if state.label(self.arm_group) == label:
                return state
        raise ViewerError(f"no named state {label!r}; valid: {', '.join(self.labels()) or 'none'}")


def named_states(srdf: str, source: str, arm_group: str = ARM_GROUP) -> NamedStates:
    """Return the group states of SRDF text `srdf`; raise ViewerError where it cannot be read."""
    from ar4sim.description.errors import DescriptionError
    from ar4sim.description.srdf import parse_srdf

    if not srdf.strip():
        raise ViewerError(f"{source} is empty: no SRDF to read the named states from")
    try:
        model = parse_srdf(srdf, source)
    except DescriptionError as exc:
        raise ViewerError(f"cannot read the named states of {source}: {exc}") from exc
    if arm_group not in model.groups:
        if not model.groups:
            raise ViewerError(f"{source} defines no planning group")
        arm_group = next(iter(model.groups))
    states = tuple(NamedState(s.group, s.name, {j: float(v) for j, v in s.values.items()})
                   for s in model.group_states)
    return NamedStates(arm_group, states)
