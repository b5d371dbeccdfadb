"""Visit an entity and everything it yields, collecting the futures the service must wait on."""

from __future__ import annotations

import asyncio
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


def visit_all_entities_and_collect_futures(
    entity: LaunchDescriptionEntity, context: LaunchContext
) -> list[tuple[LaunchDescriptionEntity, asyncio.Future[None]]]:
    """Return (entity, future) for `entity` and, depth first, every entity its visits yield.

    An entity's future is asked for right after its own visit, before its sub-entities are
    visited, so the list is in visiting order; entities without a future are left out.
    """
    sub_entities = entity.visit(context)
    found: list[tuple[LaunchDescriptionEntity, asyncio.Future[None]]] = []
    future = entity.get_asyncio_future()
    if future is not None:
        found.append((entity, future))
    for sub_entity in sub_entities or []:
        found.extend(visit_all_entities_and_collect_futures(sub_entity, context))
    return found
