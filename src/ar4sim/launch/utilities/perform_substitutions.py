"""Evaluate a list of substitutions and join their results."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from ar4sim.launch.substitution import Substitution

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


def perform_substitutions(context: LaunchContext, subs: Iterable[Substitution]) -> str:
    """Return the concatenated results of `sub.perform(context)` for each of `subs`."""
    return "".join(context.perform_substitution(sub) for sub in subs)
