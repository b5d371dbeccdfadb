"""The root of every error the planning package raises for a bad configuration or request.

Callers (the move_group node) catch `PlanningError` once; each module's own error says which
part refused what.
"""

from __future__ import annotations


class PlanningError(ValueError):
    """A planning configuration or request that cannot be used, with what was wrong and where."""
