"""The type store: names, kinds, hashes, wire names, defaults and definitions."""

from __future__ import annotations

import numpy as np
import pytest

from ar4sim.msgs import (
    ActionType,
    FieldError,
    MessageError,
    ServiceType,
    TypeStore,
    UnknownTypeError,
    default_store,
)


@pytest.fixture(scope="module")
def store() -> TypeStore:
    return default_store()


# Hashes a ROS 2 Jazzy build reports for these types (rmw_zenoh design.md and rcl constants).
KNOWN_HASHES = {
    "std_msgs/msg/String": (
        "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
    ),
    "example_interfaces/srv/AddTwoInts": (
        "RIHS01_e118de6bf5eeb66a2491b5bda11202e7b68f198d6f67922cf30364858239c81a"
    ),
    "example_interfaces/action/Fibonacci_SendGoal": (
        "RIHS01_d1a57fb2a4afe8c21e34fb10db206f16ce6729b28531141472df92277c55b557"
    ),
    "example_interfaces/action/Fibonacci_GetResult": (
        "RIHS01_1b0de0d5d29dc955d92f546706568428632771db13ec84c15ec1c1a59f424a57"
    ),
    "example_interfaces/action/Fibonacci_FeedbackMessage": (
        "RIHS01_c1de71afd52e49a89c53d8262366884185bc0a02f78ce051c4e46b0a7fe59bb2"
    ),
    "action_msgs/msg/GoalStatusArray": (
        "RIHS01_6c1684b00f177d37438febe6e709fc4e2b0d4248dca4854946f9ed8b30cda83e"
    ),
    "action_msgs/srv/CancelGoal": (
        "RIHS01_573d8b0a534451d7bc2ac8c5ffde8ac14b8593b7001175d0cd6516dcbeb8689a"
    ),
    "service_msgs/msg/ServiceEventInfo": (
        "RIHS01_41bcbbe07a75c9b52bc96bfd5c24d7f0fc0a08c0cb7921b3373c5732345a6f45"
    ),
}


@pytest.mark.parametrize("name", sorted(KNOWN_HASHES))
def test_type_hash_matches_ros(store: TypeStore, name: str) -> None:
    assert store.type_hash(name) == KNOWN_HASHES[name]


def test_descriptors_carry_the_wire_hashes(store: TypeStore) -> None:
    srv = store.service("example_interfaces/srv/AddTwoInts")
    assert isinstance(srv, ServiceType)
    assert srv.type_hash == KNOWN_HASHES["example_interfaces/srv/AddTwoInts"]
    assert srv.dds_type_name == "example_interfaces::srv::dds_::AddTwoInts_"
    assert srv.request == "example_interfaces/srv/AddTwoInts_Request"
    assert srv.response == "example_interfaces/srv/AddTwoInts_Response"
    assert srv.request_class is store.message(srv.request)

    act = store.action("example_interfaces/action/Fibonacci")
    assert isinstance(act, ActionType)
    assert act.send_goal.type_hash == KNOWN_HASHES["example_interfaces/action/Fibonacci_SendGoal"]
    assert act.get_result.type_hash == KNOWN_HASHES["example_interfaces/action/Fibonacci_GetResult"]
    assert (
        act.feedback_message_hash
        == KNOWN_HASHES["example_interfaces/action/Fibonacci_FeedbackMessage"]
    )
    assert act.send_goal.dds_type_name == "example_interfaces::action::dds_::Fibonacci_SendGoal_"
    assert act.get_result.dds_type_name == "example_interfaces::action::dds_::Fibonacci_GetResult_"
    assert act.feedback_message_dds_type_name == (
        "example_interfaces::action::dds_::Fibonacci_FeedbackMessage_"
    )
    assert act.cancel_goal.type_hash == KNOWN_HASHES["action_msgs/srv/CancelGoal"]
    assert act.cancel_goal.dds_type_name == "action_msgs::srv::dds_::CancelGoal_"
    assert act.status_hash == KNOWN_HASHES["action_msgs/msg/GoalStatusArray"]
    assert act.status_dds_type_name == "action_msgs::msg::dds_::GoalStatusArray_"


def test_every_type_has_a_distinct_well_formed_hash(store: TypeStore) -> None:
    hashes = {}
    for name in store.names():
        value = store.type_hash(name)
        assert value.startswith("RIHS01_") and len(value) == 7 + 64
        int(value[7:], 16)
        hashes[value] = name
    assert len(hashes) == len(store.names())


def test_action_layouts_follow_rosidl(store: TypeStore) -> None:
    act = store.action("control_msgs/action/FollowJointTrajectory")
    fields = dict(store.fields(act.send_goal.request))
    assert list(fields) == ["goal_id", "goal"]
    assert list(dict(store.fields(act.send_goal.response))) == ["accepted", "stamp"]
    assert list(dict(store.fields(act.get_result.request))) == ["goal_id"]
    assert list(dict(store.fields(act.get_result.response))) == ["status", "result"]
    assert list(dict(store.fields(act.feedback_message))) == ["goal_id", "feedback"]
    request = store.new(act.send_goal.request)
    assert request.goal_id.__msgtype__ == "unique_identifier_msgs/msg/UUID"
    assert request.goal.__msgtype__ == act.goal
    assert store.constants(act.result)["PATH_TOLERANCE_VIOLATED"] == -4


def test_service_types_are_registered_under_their_own_names(store: TypeStore) -> None:
    # rosbags alone would file these under pkg/srv/msg/...
    for name in store.names("srv"):
        srv = store.service(name)
        assert store.message(srv.request).__msgtype__ == f"{name}_Request"
        assert store.message(srv.response).__msgtype__ == f"{name}_Response"
        assert store.kind(srv.request) == "msg"
    everything = store.names(derived=True)
    assert "std_srvs/srv/Trigger_Request" in everything
    assert "std_srvs/srv/Trigger_Request" in store.names("msg", derived=True)
    assert "example_interfaces/action/Fibonacci_SendGoal" in store.names("srv", derived=True)
    assert not [n for n in everything if "/srv/msg/" in n or "/action/msg/" in n]


def test_required_interfaces_are_present(store: TypeStore) -> None:
    wanted = {
        "action": [
            "control_msgs/action/FollowJointTrajectory",
            "control_msgs/action/GripperCommand",
            "control_msgs/action/ParallelGripperCommand",
            "example_interfaces/action/Fibonacci",
            "moveit_msgs/action/MoveGroup",
            "moveit_msgs/action/ExecuteTrajectory",
        ],
        "msg": [
            "control_msgs/msg/GripperCommand",
            "control_msgs/msg/JointTrajectoryControllerState",
            "control_msgs/msg/JointTolerance",
            "control_msgs/msg/JointComponentTolerance",
            "control_msgs/msg/DynamicJointState",
            "control_msgs/msg/InterfaceValue",
            "control_msgs/msg/SpeedScalingFactor",
            "control_msgs/msg/JointJog",
            "controller_manager_msgs/msg/ControllerState",
            "controller_manager_msgs/msg/ChainConnection",
            "controller_manager_msgs/msg/HardwareComponentState",
            "controller_manager_msgs/msg/HardwareInterface",
            "controller_manager_msgs/msg/ControllerManagerActivity",
            "controller_manager_msgs/msg/NamedLifecycleState",
            "moveit_msgs/msg/ServoStatus",
            "moveit_msgs/msg/DisplayTrajectory",
            "moveit_msgs/msg/RobotState",
            "moveit_msgs/msg/PlanningScene",
            "service_msgs/msg/ServiceEventInfo",
        ],
        "srv": [
            "control_msgs/srv/QueryTrajectoryState",
            *(
                f"controller_manager_msgs/srv/{n}"
                for n in (
                    "ListControllers",
                    "ListControllerTypes",
                    "SwitchController",
                    "LoadController",
                    "ConfigureController",
                    "UnloadController",
                    "ListHardwareInterfaces",
                    "ListHardwareComponents",
                    "SetHardwareComponentState",
                )
            ),
            "std_srvs/srv/SetBool",
            "std_srvs/srv/Trigger",
            "std_srvs/srv/Empty",
            *(
                f"rcl_interfaces/srv/{n}"
                for n in (
                    "ListParameters",
                    "GetParameters",
                    "SetParameters",
                    "SetParametersAtomically",
                    "DescribeParameters",
                    "GetParameterTypes",
                )
            ),
            "action_msgs/srv/CancelGoal",
            "moveit_msgs/srv/ServoCommandType",
            "moveit_msgs/srv/GetPositionIK",
            "moveit_msgs/srv/GetPositionFK",
            "moveit_msgs/srv/GetCartesianPath",
            "moveit_msgs/srv/GetMotionPlan",
            "example_interfaces/srv/AddTwoInts",
        ],
    }
    for kind, names in wanted.items():
        listed = store.names(kind)
        for name in names:
            assert name in listed, name
            assert store.kind(name) == kind


def test_field_lists_match_jazzy(store: TypeStore) -> None:
    assert [f for f, _ in store.fields("controller_manager_msgs/msg/ControllerState")] == [
        "name",
        "state",
        "type",
        "is_async",
        "update_rate",
        "claimed_interfaces",
        "required_command_interfaces",
        "required_state_interfaces",
        "is_chainable",
        "is_chained",
        "exported_state_interfaces",
        "reference_interfaces",
        "chain_connections",
    ]
    switch = store.service("controller_manager_msgs/srv/SwitchController")
    assert [f for f, _ in store.fields(switch.request)] == [
        "activate_controllers",
        "deactivate_controllers",
        "strictness",
        "activate_asap",
        "timeout",
    ]
    assert store.constants(switch.request) == {
        "BEST_EFFORT": 1,
        "STRICT": 2,
        "AUTO": 3,
        "FORCE_AUTO": 4,
    }
    assert [f for f, _ in store.fields("control_msgs/action/FollowJointTrajectory_Goal")] == [
        "trajectory",
        "multi_dof_trajectory",
        "path_tolerance",
        "component_path_tolerance",
        "goal_tolerance",
        "component_goal_tolerance",
        "goal_time_tolerance",
    ]


def test_dds_type_names(store: TypeStore) -> None:
    assert store.dds_type_name("std_msgs/msg/String") == "std_msgs::msg::dds_::String_"
    assert store.dds_type_name("std_srvs/srv/Trigger") == "std_srvs::srv::dds_::Trigger_"
    assert (
        store.dds_type_name("control_msgs/action/FollowJointTrajectory_FeedbackMessage")
        == "control_msgs::action::dds_::FollowJointTrajectory_FeedbackMessage_"
    )
    with pytest.raises(UnknownTypeError):
        store.dds_type_name("std_msgs/msg/Nope")


def test_resolve_name_accepts_the_cli_shorthand(store: TypeStore) -> None:
    assert store.resolve_name("std_msgs/String") == "std_msgs/msg/String"
    assert store.resolve_name("std_srvs/Trigger") == "std_srvs/srv/Trigger"
    assert store.resolve_name("example_interfaces/Fibonacci") == (
        "example_interfaces/action/Fibonacci"
    )
    assert store.resolve_name("std_msgs/msg/String") == "std_msgs/msg/String"


@pytest.mark.parametrize(
    ("name", "suggested"),
    [
        ("std_msgs/msg/Strng", "std_msgs/msg/String"),
        ("std_msg/msg/String", "std_msgs/msg/String"),
        ("sensor_msgs/JointStat", "sensor_msgs/msg/JointState"),
        ("control_msgs/msg/FollowJointTrajectory", "control_msgs/action/FollowJointTrajectory"),
    ],
)
def test_unknown_names_suggest_close_ones(store: TypeStore, name: str, suggested: str) -> None:
    with pytest.raises(UnknownTypeError) as err:
        store.resolve_name(name)
    assert suggested in err.value.suggestions
    assert name in str(err.value) and suggested in str(err.value)
    assert isinstance(err.value, MessageError)


def test_every_lookup_rejects_unknown_names(store: TypeStore) -> None:
    bad = "nothing/msg/Here"
    for call in (
        store.message,
        store.new,
        store.kind,
        store.type_hash,
        store.service,
        store.action,
        store.definition,
        store.constants,
        store.fields,
    ):
        with pytest.raises(UnknownTypeError, match="nothing/msg/Here"):
            call(bad)
    with pytest.raises(UnknownTypeError, match="service"):
        store.message("std_srvs/srv/Trigger")
    with pytest.raises(UnknownTypeError, match="not a service"):
        store.service("std_msgs/msg/String")
    with pytest.raises(ValueError, match="msg, srv, action"):
        store.names("topic")


def test_new_fills_ros_defaults(store: TypeStore) -> None:
    pose = store.new("geometry_msgs/msg/PoseStamped")
    assert pose.header.stamp.sec == 0 and pose.header.stamp.nanosec == 0
    assert pose.header.frame_id == ""
    assert (pose.pose.orientation.x, pose.pose.orientation.w) == (0.0, 1.0)
    assert isinstance(pose.pose.orientation.w, float)

    info = store.new("service_msgs/msg/ServiceEventInfo")
    assert info.client_gid.dtype == np.uint8 and info.client_gid.tolist() == [0] * 16

    js = store.new("sensor_msgs/msg/JointState")
    assert js.name == [] and js.position.dtype == np.float64 and len(js.position) == 0

    state = store.new("controller_manager_msgs/msg/ControllerState")
    assert (state.update_rate, state.is_async, state.chain_connections) == (0, False, [])

    # Each call gives fresh containers.
    first, second = store.new("sensor_msgs/msg/JointState"), store.new("sensor_msgs/msg/JointState")
    first.name.append("x")
    assert second.name == []


def test_new_sets_fields_and_rejects_unknown_ones(store: TypeStore) -> None:
    js = store.new("sensor_msgs/msg/JointState", name=["j1"], position=[0.5])
    assert js.name == ["j1"]
    assert js.position.dtype == np.float64 and js.position.tolist() == [0.5]
    with pytest.raises(FieldError, match="no such field; valid fields: header, name"):
        store.new("sensor_msgs/msg/JointState", names=["j1"])
    with pytest.raises(FieldError, match="valid fields: none"):
        store.new("std_msgs/msg/Empty", structure_needs_at_least_one_member=1)
    uuid = store.new("unique_identifier_msgs/msg/UUID", uuid=bytes(range(16)))
    assert uuid.uuid.dtype == np.uint8 and uuid.uuid.tolist() == list(range(16))
    with pytest.raises(FieldError, match="field 'uuid' of unique_identifier_msgs/msg/UUID: .*16"):
        store.new("unique_identifier_msgs/msg/UUID", uuid=b"short")


def test_default_store_is_shared_across_threads() -> None:
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(4) as pool:
        stores = list(pool.map(lambda _: default_store(), range(8)))
    assert all(s is stores[0] for s in stores)


def test_names_lists_interfaces_not_derived_types(store: TypeStore) -> None:
    names = store.names()
    assert "std_msgs/msg/String" in names
    assert "control_msgs/action/FollowJointTrajectory" in names
    assert "control_msgs/action/FollowJointTrajectory_Goal" not in names
    assert "control_msgs/action/FollowJointTrajectory_Goal" in store
    assert list(names) == sorted(names)
    assert set(store.names("msg")) | set(store.names("srv")) | set(store.names("action")) == set(
        names
    )


def test_default_store_is_built_once(store: TypeStore) -> None:
    assert default_store() is store


def test_definition_prints_like_ros2_interface_show(store: TypeStore) -> None:
    text = store.definition("geometry_msgs/msg/PoseStamped")
    assert text.splitlines()[:8] == [
        "std_msgs/Header header",
        "\tbuiltin_interfaces/Time stamp",
        "\t\tint32 sec",
        "\t\tuint32 nanosec",
        "\tstring frame_id",
        "Pose pose",
        "\tPoint position",
        "\t\tfloat64 x",
    ]
    assert "\t\tfloat64 w 1" in text.splitlines()

    goal = store.definition("control_msgs/action/FollowJointTrajectory")
    lines = goal.splitlines()
    assert lines.count("---") == 2
    # Top-level comments stay; nested types follow their field without comments.
    assert lines[0].startswith("#")
    index = lines.index("JointTolerance[] path_tolerance")
    assert lines[index + 1 : index + 5] == [
        "\tstring name",
        "\tfloat64 position",
        "\tfloat64 velocity",
        "\tfloat64 acceleration",
    ]
    assert "int32 PATH_TOLERANCE_VIOLATED = -4" in lines

    trigger = store.definition("std_srvs/srv/Trigger")
    assert trigger.splitlines()[0] == "---"


def test_extra_interface_folders_are_registered(tmp_path) -> None:  # type: ignore[no-untyped-def]
    folder = tmp_path / "my_msgs" / "msg"
    folder.mkdir(parents=True)
    (folder / "Reading.msg").write_text("# A reading.\nfloat64 value 2.5\nstring unit\n")
    srv = tmp_path / "my_msgs" / "srv"
    srv.mkdir()
    (srv / "Ask.srv").write_text("Reading question\n---\nbool ok\n")
    extended = TypeStore(extra_dirs=[tmp_path])
    assert extended.new("my_msgs/msg/Reading").value == 2.5
    ask = extended.service("my_msgs/srv/Ask")
    assert extended.new(ask.request).question.__msgtype__ == "my_msgs/msg/Reading"
    assert extended.definition("my_msgs/srv/Ask").splitlines() == [
        "Reading question",
        "\tfloat64 value 2.5",
        "\tstring unit",
        "---",
        "bool ok",
    ]


def test_bad_definition_files_fail_with_the_file_named(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from ar4sim.msgs import DefinitionError

    folder = tmp_path / "bad_msgs" / "srv"
    folder.mkdir(parents=True)
    (folder / "Broken.srv").write_text("int32 a\n")
    with pytest.raises(DefinitionError, match=r"Broken\.srv.*2 section"):
        TypeStore(extra_dirs=[tmp_path])
    (folder / "Broken.srv").write_text("int32 a b c d\n---\n")
    with pytest.raises(DefinitionError, match=r"Broken\.srv.*expected int32"):
        TypeStore(extra_dirs=[tmp_path])
    (folder / "Broken.srv").write_text("uint8 level 300\n---\n")
    with pytest.raises(DefinitionError, match=r"300 is out of range for uint8"):
        TypeStore(extra_dirs=[tmp_path])
    (folder / "Broken.srv").write_text("---\n")
    clash = tmp_path / "std_srvs" / "srv"
    clash.mkdir(parents=True)
    (clash / "Trigger.srv").write_text("---\nbool success\n")
    with pytest.raises(DefinitionError, match=r"std_srvs/srv/Trigger is defined twice"):
        TypeStore(extra_dirs=[tmp_path])
    (clash / "Trigger.srv").unlink()
    with pytest.raises(DefinitionError, match=r"nowhere does not exist"):
        TypeStore(extra_dirs=[tmp_path / "nowhere"])
    (folder / "Broken.srv").write_text("std_msgs/Nope thing\n---\n")
    with pytest.raises(DefinitionError, match=r"Broken\.srv: field 'thing' .*'std_msgs/msg/Nope'"):
        TypeStore(extra_dirs=[tmp_path])


@pytest.mark.parametrize(
    "name",
    [
        "geometry_msgs/msg/PoseStamped",
        "sensor_msgs/msg/JointState",
        "control_msgs/msg/JointTrajectoryControllerState",
        "controller_manager_msgs/msg/ControllerManagerActivity",
        "control_msgs/msg/DynamicJointState",
        "moveit_msgs/msg/ServoStatus",
    ],
)
def test_schema_text_parses_back_to_the_same_types(store: TypeStore, name: str) -> None:
    from rosbags.typesys import get_types_from_msg

    text = store.schema_text(name)
    assert text.count("\nMSG: ") == len(set(text.split("\nMSG: ")[1:]))
    parsed = get_types_from_msg(text, name)
    assert name in parsed
    for type_name, (_, fields) in parsed.items():
        want = [(f, d) for f, d in store._rb.fielddefs[type_name][1]]  # noqa: SLF001
        assert [(f, d) for f, d in fields] == want, type_name


def test_schema_text_layout(store: TypeStore) -> None:
    text = store.schema_text("geometry_msgs/msg/PoseStamped")
    blocks = text.split("=" * 80 + "\n")
    assert blocks[0] == "std_msgs/Header header\nPose pose\n"
    assert blocks[1].startswith("MSG: std_msgs/msg/Header\n")
    assert {b.splitlines()[0] for b in blocks[1:]} == {
        "MSG: std_msgs/msg/Header",
        "MSG: builtin_interfaces/msg/Time",
        "MSG: geometry_msgs/msg/Pose",
        "MSG: geometry_msgs/msg/Point",
        "MSG: geometry_msgs/msg/Quaternion",
    }
    feedback = store.schema_text("example_interfaces/action/Fibonacci_FeedbackMessage")
    assert "MSG: example_interfaces/action/Fibonacci_Feedback\n" in feedback
    assert "MSG: unique_identifier_msgs/msg/UUID\nuint8[16] uuid\n" in feedback


# Hashes compiled into Jazzy-era generated C headers (rosidl_generator_c type hash constants).
BUILT_HASHES = {
    "type_description_interfaces/srv/GetTypeDescription": (
        "RIHS01_69b9c19c1021405984cc60dbbb1edceb147a6538b411d812ba6afabeed962cd5"
    ),
    "moveit_msgs/msg/RobotState": (
        "RIHS01_7c516dc15713e545cb2836c5ca745fbdcfcc10de4855a41c83e6b4bf1afc3f83"
    ),
    "moveit_msgs/msg/CollisionObject": (
        "RIHS01_74b0acd6d56be032bf4f764b2c2633f50588b5fb2bd71e97206c59052747cf7e"
    ),
    "moveit_msgs/msg/AttachedCollisionObject": (
        "RIHS01_7fdfe7951a33a857f20fc42c9ed410a38d06dd0c209ac774ecea746dc487dc41"
    ),
    "moveit_msgs/msg/MoveItErrorCodes": (
        "RIHS01_dcda8a9950cf6dd6ac221c2c0d2509f52f136afa0403dd19beacdf07e83e4a07"
    ),
    "moveit_msgs/msg/RobotTrajectory": (
        "RIHS01_af1dc87fb94d13e5f233e9c210d2662fa06143a8b3c6aec47c57ad45074fcce8"
    ),
    "moveit_msgs/msg/PlanningSceneWorld": (
        "RIHS01_e08e6a4a81ca6b6a6953ac758dadc2c949555093efea6a9a22d9accf62c2c099"
    ),
    "moveit_msgs/msg/PositionConstraint": (
        "RIHS01_3758504dabfe337a1a660b29917e3405e5e858fdd6e9976edba04275396523df"
    ),
    "object_recognition_msgs/msg/ObjectType": (
        "RIHS01_5eb3ee3976403366d7c50d7dbee8bec96b3bced1e752674a7194a35841632134"
    ),
    "sensor_msgs/msg/JointState": (
        "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e"
    ),
    "std_msgs/msg/Header": (
        "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01"
    ),
    "trajectory_msgs/msg/JointTrajectory": (
        "RIHS01_179b33eba59d676f6d967ac71fe35e7ca2f64b2f3928f4a018cec115e213796e"
    ),
    "moveit_msgs/msg/ServoStatus": (
        "RIHS01_882a75f7648d6f8a9bf528e4787f51c58f2d5d88b702e450443d99f270e6936b"
    ),
    "control_msgs/msg/JointJog": (
        "RIHS01_ba249455a20f70168a1acb7bf43b776b72ff1f7eb5fc4cfea443f749e963c6e7"
    ),
    "control_msgs/msg/DynamicJointState": (
        "RIHS01_18024c98a62697680f581108eeed40b28fb4542fa0ac5a8e36f56c62b6813d26"
    ),
    "controller_manager_msgs/srv/ListControllers": (
        "RIHS01_4f8e36bb1fa5afdeba45c2d56ae6a2097b1493a253f961dd6290c085033bd189"
    ),
    "controller_manager_msgs/srv/ListControllers_Request": (
        "RIHS01_fb985bc3dcc9b07c7d3af4b46787afa5a09ac79da6465ea42b5696f9355c1f70"
    ),
    "controller_manager_msgs/srv/ListControllers_Response": (
        "RIHS01_445459f6b387bda67942d8bea4dfee82dedf12388317e68d5bc4513993799b86"
    ),
    "controller_manager_msgs/srv/ListControllers_Event": (
        "RIHS01_33f64fb8f4d3a7415113d5b6a9fa74f91c732c5f4d491b0077cfe8f7ca15cb2b"
    ),
    "controller_manager_msgs/msg/ControllerState": (
        "RIHS01_9a8780ab9814b6032978a07c6c7033cf1a7894ac8d948a6fb72afea07b04cc83"
    ),
    "controller_manager_msgs/msg/ChainConnection": (
        "RIHS01_2daecd1da4b171f48b291c79747657a651eb1ab8821b68e38b1c88c736bba91c"
    ),
    "rcl_interfaces/srv/GetParameters": (
        "RIHS01_bf9803d5c74cf989a5de3e0c2e99444599a627c7ff75f97b8c05b01003675cbc"
    ),
    "std_srvs/srv/SetBool": (
        "RIHS01_abe9e4bb6b41b40e6789712c00ec8871923e089af3f667a79992a428cff2da0a"
    ),
    "example_interfaces/srv/SetBool": (
        "RIHS01_a69782e5631b12e15c8e218410de1685bbf13e382718295adad14037a24afbe8"
    ),
    "builtin_interfaces/msg/Time": (
        "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197"
    ),
    "control_msgs/action/FollowJointTrajectory": (
        "RIHS01_738ebcb7a2d7cfa42f9f1001cc99ce3a4383d1cfe508015d9be8485e4b1c66f6"
    ),
    "control_msgs/action/FollowJointTrajectory_Goal": (
        "RIHS01_8a9060704b269608f5a340934cc26e66869dd14bdac29e2e7fd9ec8b9882d205"
    ),
    "control_msgs/action/FollowJointTrajectory_Result": (
        "RIHS01_8002e99ed2c14c6faa522f2a93c26d744c5982f254f9e98ff9c6f19789bdb220"
    ),
    "control_msgs/action/FollowJointTrajectory_Feedback": (
        "RIHS01_3fd0aaecf71725121ae1ff7f01098a5e0da581e672be18a6b2c286cb43d96b49"
    ),
    "control_msgs/action/FollowJointTrajectory_SendGoal": (
        "RIHS01_b13789dddc325a7a962825c45e28c77d37237ec129dd0c34dc5994562938c57f"
    ),
    "control_msgs/action/FollowJointTrajectory_SendGoal_Request": (
        "RIHS01_179c93691f1f6d1d115881ff88c3917b7cc6eac2ba4bf56766cc7c4389e19ef1"
    ),
    "control_msgs/action/FollowJointTrajectory_SendGoal_Response": (
        "RIHS01_e6a48ba740ae254500129a877f0b071be8663a115da1a539b74599cc97921fbf"
    ),
    "control_msgs/action/FollowJointTrajectory_SendGoal_Event": (
        "RIHS01_906dd566308db02673c73c654f69bdd84738589629c1bc2841ddb49059ed1c6f"
    ),
    "control_msgs/action/FollowJointTrajectory_GetResult": (
        "RIHS01_e3ceb38e3e1867c8dc0f46014df26e90eb93422f27e9e97f936e07f94be4bc8b"
    ),
    "control_msgs/action/FollowJointTrajectory_GetResult_Request": (
        "RIHS01_ecf7ea8463d3beec7084bca75216d0b01b87b6e1e4e09679bb26093041efcbe9"
    ),
    "control_msgs/action/FollowJointTrajectory_GetResult_Response": (
        "RIHS01_08eefbaa146ce02ba45898d5e99160afd6c4c54a30d159aee0f2ca6035b1580f"
    ),
    "control_msgs/action/FollowJointTrajectory_FeedbackMessage": (
        "RIHS01_80398fcb9674a79081a9906e2ccf0c804dd7cb15e22e362e606ee87186beab71"
    ),
    "control_msgs/action/GripperCommand": (
        "RIHS01_e17c0e644eccf14bea84a0a93e0977182872c2eb7873ca6694900059b46dbc84"
    ),
    "std_srvs/srv/Trigger": (
        "RIHS01_eeff2cd6fa5ad9d27cdf4dec64818317839b62f212a91e6b5304b634b2062c5f"
    ),
    "example_interfaces/srv/Trigger": (
        "RIHS01_cfeeee47f8105dd7685e4c92d46d4074669cb1c477402be1dea37486542a69e0"
    ),
}


@pytest.mark.parametrize("name", sorted(BUILT_HASHES))
def test_type_hash_matches_generated_code(store: TypeStore, name: str) -> None:
    assert store.type_hash(name) == BUILT_HASHES[name]


def test_type_description_is_what_was_hashed(store: TypeStore) -> None:
    from ar4sim.msgs import to_dict
    from ar4sim.msgs.hashing import rihs01

    for name in (
        "example_interfaces/action/Fibonacci_SendGoal",
        "control_msgs/action/FollowJointTrajectory",
        "geometry_msgs/msg/PoseStamped",
    ):
        data = to_dict(store.type_description(name))
        for item in [data["type_description"], *data["referenced_type_descriptions"]]:
            for field in item["fields"]:
                field.pop("default_value")
        assert rihs01(data) == store.type_hash(name)
    request = store.type_description("type_description_interfaces/srv/GetTypeDescription_Request")
    defaults = {f.name: f.default_value for f in request.type_description.fields}
    assert defaults == {"type_name": "", "type_hash": "", "include_type_sources": "True"}


def test_type_sources_follow_rosidl_encodings(store: TypeStore) -> None:
    sources = {s.type_name: s for s in store.type_sources("example_interfaces/action/Fibonacci")}
    top = sources["example_interfaces/action/Fibonacci"]
    assert top.encoding == "action" and "int32 order" in top.raw_file_contents
    for derived in ("Fibonacci_Goal", "Fibonacci_SendGoal", "Fibonacci_SendGoal_Request"):
        item = sources[f"example_interfaces/action/{derived}"]
        assert (item.encoding, item.raw_file_contents) == ("implicit", "")
    assert sources["unique_identifier_msgs/msg/UUID"].encoding == "msg"
    assert sources["unique_identifier_msgs/msg/UUID"].raw_file_contents == "uint8[16] uuid\n"


def test_hashes_agree_with_rosbags_except_where_char_is_involved(store: TypeStore) -> None:
    from rosbags.typesys import Stores, get_typestore

    reference = get_typestore(Stores.ROS2_JAZZY)
    differ = {n for n in reference.fielddefs if reference.hash_rihs01(n) != store.type_hash(n)}
    # rosbags hashes a .msg char as CHAR; ROS hashes it as uint8 (rosidl_adapter maps it so).
    assert differ == {
        "rmw_dds_common/msg/Gid",
        "rmw_dds_common/msg/NodeEntitiesInfo",
        "rmw_dds_common/msg/ParticipantEntitiesInfo",
        "service_msgs/msg/ServiceEventInfo",
        "std_msgs/msg/Char",
    }


def test_an_actions_own_services_have_a_definition_too(store: TypeStore) -> None:
    # SendGoal, GetResult and CancelGoal come from the .action file: request --- response.
    text = store.definition("control_msgs/action/FollowJointTrajectory_GetResult")
    request, response = text.split("---\n")
    assert request.startswith("unique_identifier_msgs/UUID goal_id\n\tuint8[16] uuid")
    assert response.startswith("int8 status\ncontrol_msgs/action/FollowJointTrajectory_Result")
    assert "int32 error_code" in response
    goal = store.definition("control_msgs/action/FollowJointTrajectory_SendGoal")
    assert "FollowJointTrajectory_Goal goal" in goal.split("---\n")[0]
    assert goal.split("---\n")[1].startswith("bool accepted")
