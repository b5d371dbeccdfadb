"""Remap rules (from, to) normalized to tuples of substitutions."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING

from ar4sim.launch.utilities.ensure_argument_type_impl import ensure_argument_type
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)

if TYPE_CHECKING:
    from ar4sim.launch.launch_ros.remap_rule_type import RemapRule, SomeRemapRule


def normalize_remap_rule(remap_rule: SomeRemapRule) -> RemapRule:
    """Return `(from, to)` with each side a tuple of substitutions.

    Raises TypeError when `remap_rule` is not a tuple of two.
    """
    ensure_argument_type(remap_rule, tuple, "remap_rule", "normalize_remap_rule")
    if len(remap_rule) != 2:
        raise TypeError(
            f"remap_rule must be a tuple of length 2 (from, to), got length {len(remap_rule)}"
        )
    source, target = remap_rule
    return (
        tuple(normalize_to_list_of_substitutions(source)),
        tuple(normalize_to_list_of_substitutions(target)),
    )


def normalize_remap_rules(remap_rules: Iterable[SomeRemapRule]) -> Iterator[RemapRule]:
    """Yield each rule of `remap_rules` normalized."""
    for rule in remap_rules:
        yield normalize_remap_rule(rule)
