"""`SomeEntitiesType`: one launch description entity, or several."""

from __future__ import annotations

import collections.abc
from collections.abc import Iterable

from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

SomeEntitiesType = LaunchDescriptionEntity | Iterable[LaunchDescriptionEntity]

SomeEntitiesType_types_tuple = (LaunchDescriptionEntity, collections.abc.Iterable)
"""The classes an `isinstance` check against SomeEntitiesType needs."""
