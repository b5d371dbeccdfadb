"""Message classes made on first use: the dataclasses rosbags makes, one per definition."""

from __future__ import annotations

import dataclasses
import pickle

import pytest
from rosbags.typesys import Stores, get_typestore

from ar4sim.msgs import TypeStore, default_store
from ar4sim.msgs.classes import message_class
from ar4sim.msgs.definitions import INTERFACES_DIR, find_interfaces, parse_interfaces

from .threads import at_once


@pytest.fixture(scope="module")
def store() -> TypeStore:
    return default_store()


def _shape(cls: type) -> list[tuple[str, object, object]]:
    return [(f.name, f.type, f.default) for f in dataclasses.fields(cls)]  # type: ignore[arg-type]


def test_every_class_is_the_one_rosbags_registers(store: TypeStore) -> None:
    # What the store held before classes were made on first use: rosbags' Jazzy classes plus
    # those Typestore.register makes of the bundled interfaces.
    reference = get_typestore(Stores.ROS2_JAZZY)
    reference.register(parse_interfaces(find_interfaces(INTERFACES_DIR)).typesdict)
    assert set(store.names("msg", derived=True)) == set(reference.fielddefs)
    for name, theirs in reference.types.items():
        ours = store.message(name)
        assert (ours.__name__, ours.__qualname__) == (theirs.__name__, theirs.__qualname__)
        assert ours.__doc__ == theirs.__doc__, name
        assert _shape(ours) == _shape(theirs), name
        msg = store.new(name)
        values = {f.name: getattr(msg, f.name) for f in dataclasses.fields(theirs) if f.init}
        assert repr(theirs(**values)) == repr(msg), name


def test_stores_share_the_class_of_a_definition(store: TypeStore) -> None:
    other = TypeStore()
    assert other.message("std_msgs/msg/Header") is store.message("std_msgs/msg/Header")
    assert other.new("std_msgs/msg/String", data="a") == store.new("std_msgs/msg/String", data="a")


def test_classes_are_made_once_however_many_threads_ask() -> None:
    definition = ([], [("fresh_field_for_this_test", (1, ("int32", 0)))])
    made = at_once(8, lambda: message_class("ar4sim_testing/msg/OnlyHere", definition))
    assert len(made) == 8 and all(cls is made[0] for cls in made)


def test_messages_pickle_by_their_class(store: TypeStore) -> None:
    for name in ("sensor_msgs/msg/JointState", "control_msgs/action/FollowJointTrajectory_Goal"):
        msg = store.new(name)
        back = pickle.loads(pickle.dumps(msg))
        assert type(back) is type(msg)
        assert repr(back) == repr(msg)


def test_the_module_answers_only_class_names() -> None:
    import ar4sim.msgs.classes as classes

    assert not hasattr(classes, "__path__")
    assert not hasattr(classes, "std_msgs__msg__NoSuchType")
    assert not hasattr(classes, "example_interfaces__srv__AddTwoInts")
    assert classes.std_msgs__msg__String is default_store().message("std_msgs/msg/String")


def test_a_store_makes_a_class_only_when_asked() -> None:
    store = TypeStore()
    types = store.rosbags_typestore.types
    assert "sensor_msgs/msg/JointState" in types and types.made() == frozenset()
    store.service("std_srvs/srv/Trigger")
    assert types.made() == {"std_srvs/srv/Trigger_Request", "std_srvs/srv/Trigger_Response"}


def test_a_fresh_store_pickles_with_the_same_classes() -> None:
    store = TypeStore()
    back = pickle.loads(pickle.dumps(store))
    assert back.type_hash("std_msgs/msg/String") == store.type_hash("std_msgs/msg/String")
    assert back.message("std_msgs/msg/Header") is store.message("std_msgs/msg/Header")
    trigger = back.service("std_srvs/srv/Trigger")
    assert trigger.request_class is store.message("std_srvs/srv/Trigger_Request")
