"""Flatten entities and lists of entities into one list of entities."""

from __future__ import annotations

from collections.abc import Iterable

from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


def normalize_to_list_of_entities(
    entities: Iterable[LaunchDescriptionEntity | Iterable[LaunchDescriptionEntity]],
) -> list[LaunchDescriptionEntity]:
    """Return `entities` as one flat list: each item is an entity or an iterable of entities."""
    flat: list[LaunchDescriptionEntity] = []
    for item in entities:
        if isinstance(item, LaunchDescriptionEntity):
            flat.append(item)
            continue
        if not isinstance(item, Iterable):
            raise TypeError(
                f"expected a LaunchDescriptionEntity or an iterable of them, "
                f"got {type(item).__name__}: {item!r}"
            )
        flat.extend(item)
    return flat
