"""rosidl-style message classes: construction, defaults, constants, checks and reprs.

Expected strings are those rclpy's generated Jazzy classes print for the same calls.
"""

from __future__ import annotations

import array
import copy

import numpy as np
import pytest

from ar4sim.msgs.errors import UnknownTypeError
from ar4sim.msgs.store import default_store
from ar4sim.rclpy.rosidl import definition as d
from ar4sim.rclpy.rosidl import from_store, interface_class, to_store, type_name_of

JointState = interface_class("sensor_msgs/msg/JointState")
Header = interface_class("std_msgs/msg/Header")
Pose = interface_class("geometry_msgs/msg/Pose")
Quaternion = interface_class("geometry_msgs/msg/Quaternion")
CameraInfo = interface_class("sensor_msgs/msg/CameraInfo")
Image = interface_class("sensor_msgs/msg/Image")
GoalStatus = interface_class("action_msgs/msg/GoalStatus")
SetBool = interface_class("std_srvs/srv/SetBool")
Int32 = interface_class("std_msgs/msg/Int32")
UInt8 = interface_class("std_msgs/msg/UInt8")
String = interface_class("std_msgs/msg/String")
Byte = interface_class("std_msgs/msg/Byte")
ByteMultiArray = interface_class("std_msgs/msg/ByteMultiArray")
NodeEntitiesInfo = interface_class("rmw_dds_common/msg/NodeEntitiesInfo")
SolidPrimitive = interface_class("shape_msgs/msg/SolidPrimitive")
FollowJointTrajectory = interface_class("control_msgs/action/FollowJointTrajectory")

TIME0 = "builtin_interfaces.msg.Time(sec=0, nanosec=0)"
HEADER0 = f"std_msgs.msg.Header(stamp={TIME0}, frame_id='')"


def test_identity_module_and_metaclass() -> None:
    assert interface_class("sensor_msgs/msg/JointState") is JointState
    assert JointState.__module__ == "sensor_msgs.msg._joint_state"
    assert JointState.__qualname__ == "JointState"
    assert type(JointState).__name__ == "Metaclass_JointState"
    assert JointState.__doc__ == "Message class 'JointState'."
    assert interface_class("std_msgs/msg/UInt8").__module__ == "std_msgs.msg._u_int8"
    assert interface_class("tf2_msgs/msg/TFMessage").__module__ == "tf2_msgs.msg._tf_message"
    assert SetBool.__module__ == "std_srvs.srv._set_bool"
    assert interface_class("std_srvs/srv/SetBool_Request") is SetBool.Request


def test_unknown_type_names_the_closest() -> None:
    with pytest.raises(UnknownTypeError, match="sensor_msgs/msg/JointState"):
        interface_class("sensor_msgs/msg/JointStat")


def test_fields_slots_and_slot_types() -> None:
    assert JointState.__slots__ == [
        "_header", "_name", "_position", "_velocity", "_effort", "_check_fields"
    ]
    assert JointState.get_fields_and_field_types() == {
        "header": "std_msgs/Header",
        "name": "sequence<string>",
        "position": "sequence<double>",
        "velocity": "sequence<double>",
        "effort": "sequence<double>",
    }
    assert JointState.get_fields_and_field_types() is not JointState._fields_and_field_types
    assert CameraInfo.get_fields_and_field_types()["k"] == "double[9]"
    assert NodeEntitiesInfo.get_fields_and_field_types()["node_name"] == "string<256>"
    assert SolidPrimitive.get_fields_and_field_types()["dimensions"] == "sequence<double, 3>"
    header, name, position = JointState.SLOT_TYPES[:3]
    assert header == d.NamespacedType(["std_msgs", "msg"], "Header")
    assert header.namespaced_name() == ("std_msgs", "msg", "Header")
    assert name == d.UnboundedSequence(d.UnboundedString())
    assert isinstance(position, d.AbstractSequence)
    assert position.value_type.typename == "double"
    k = CameraInfo.SLOT_TYPES[5]
    assert isinstance(k, d.Array) and k.size == 9
    dims = SolidPrimitive.SLOT_TYPES[1]
    assert isinstance(dims, d.BoundedSequence) and dims.maximum_size == 3
    assert type(Byte.SLOT_TYPES[0]).__name__ == "BasicType"
    assert Byte.SLOT_TYPES[0].typename == "octet"
    assert interface_class("std_msgs/msg/Char").SLOT_TYPES[0].typename == "uint8"


def test_defaults_and_reprs_as_rosidl_prints_them() -> None:
    assert repr(Header()) == HEADER0
    assert repr(Pose()) == (
        "geometry_msgs.msg.Pose(position=geometry_msgs.msg.Point(x=0.0, y=0.0, z=0.0), "
        "orientation=geometry_msgs.msg.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0))"
    )
    js = JointState(name=["a", "b"], position=[1.0, 2.5], velocity=[], effort=[0.0])
    js.header.frame_id = "base"
    assert repr(js) == (
        "sensor_msgs.msg.JointState(header=std_msgs.msg.Header(stamp="
        f"{TIME0}, frame_id='base'), name=['a', 'b'], position=[1.0, 2.5], "
        "velocity=[], effort=[0.0])"
    )
    zeros9 = "array([0., 0., 0., 0., 0., 0., 0., 0., 0.])"
    assert repr(CameraInfo()) == (
        f"sensor_msgs.msg.CameraInfo(header={HEADER0}, height=0, width=0, "
        f"distortion_model='', d=[], k={zeros9}, r={zeros9}, "
        "p=array([0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.]), binning_x=0, binning_y=0, "
        "roi=sensor_msgs.msg.RegionOfInterest(x_offset=0, y_offset=0, height=0, width=0, "
        "do_rectify=False))"
    )
    assert repr(Image(data=[1, 2, 3], height=1)) == (
        f"sensor_msgs.msg.Image(header={HEADER0}, height=1, width=0, encoding='', "
        "is_bigendian=0, step=0, data=[1, 2, 3])"
    )
    assert repr(Image(data=b"abc")).endswith("data=[97, 98, 99])")
    assert repr(SetBool.Request(data=True)) == "std_srvs.srv.SetBool_Request(data=True)"
    assert repr(SetBool.Response()) == "std_srvs.srv.SetBool_Response(success=False, message='')"
    assert repr(GoalStatus()) == (
        "action_msgs.msg.GoalStatus(goal_info=action_msgs.msg.GoalInfo(goal_id="
        "unique_identifier_msgs.msg.UUID(uuid=array([0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, "
        f"0, 0], dtype=uint8)), stamp={TIME0}), status=0)"
    )
    assert repr(ByteMultiArray(data=[b"\x01", b"\x02"])) == (
        "std_msgs.msg.ByteMultiArray(layout=std_msgs.msg.MultiArrayLayout(dim=[], "
        "data_offset=0), data=[b'\\x01', b'\\x02'])"
    )
    assert repr(Byte()) == "std_msgs.msg.Byte(data=b'\\x00')"
    goal = FollowJointTrajectory.Goal()
    assert repr(goal).startswith(
        "control_msgs.action.FollowJointTrajectory_Goal(trajectory=trajectory_msgs.msg."
        "JointTrajectory(header="
    )


def test_field_values_are_stored_as_rosidl_stores_them() -> None:
    js = JointState(position=[1])
    assert js.position == array.array("d", [1.0])
    assert JointState().name == [] and JointState().name is not JointState().name
    info = CameraInfo(k=[1.0] * 9)
    assert info.k.dtype == np.float64 and info.k.shape == (9,)
    assert Image(data=b"ab").data == array.array("B", b"ab")
    assert SolidPrimitive().dimensions == array.array("d")


def test_constants_and_written_defaults() -> None:
    assert GoalStatus.STATUS_ABORTED == 6 and GoalStatus().STATUS_ABORTED == 6
    assert GoalStatus.__doc__.split() == [
        "Message", "class", "'GoalStatus'.", "Constants:", "STATUS_UNKNOWN", "STATUS_ACCEPTED",
        "STATUS_EXECUTING", "STATUS_CANCELING", "STATUS_SUCCEEDED", "STATUS_CANCELED",
        "STATUS_ABORTED",
    ]
    with pytest.raises(AttributeError, match="has no setter"):
        GoalStatus.STATUS_ABORTED = 3
    with pytest.raises(AttributeError, match="read-only"):
        GoalStatus().STATUS_ABORTED = 3
    assert Quaternion().w == 1.0 and Quaternion.W__DEFAULT == 1.0
    assert Quaternion(w=0.5).w == 0.5
    assert "STATUS_ABORTED" not in GoalStatus.get_fields_and_field_types()


def test_keyword_arguments_and_their_check() -> None:
    with pytest.raises(AssertionError) as caught:
        Int32(foo=1, bar=2, check_fields=True)
    assert str(caught.value) == "Invalid arguments passed to constructor: bar, foo"
    assert Int32(foo=1, check_fields=False).data == 0  # rosidl ignores them unchecked
    assert Int32(data=5).data == 5


# rosidl writes a double's range in an element check with %f: 309 digits each side.
DOUBLE_RANGE = "[%f, %f]" % (-1.7976931348623157e308, 1.7976931348623157e308)  # noqa: UP031


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Int32(data=1.5, check_fields=True), "The 'data' field must be of type 'int'"),
        (lambda: String(data=1, check_fields=True), "The 'data' field must be of type 'str'"),
        (lambda: UInt8(data=300, check_fields=True),
         "The 'data' field must be an unsigned integer in [0, 255]"),
        (lambda: Int32(data=2**31, check_fields=True),
         "The 'data' field must be an integer in [-2147483648, 2147483647]"),
        (lambda: CameraInfo(k=[1.0, 2.0], check_fields=True),
         "The 'k' field must be a set or sequence with length 9 and each value of type 'float' "
         f"and each double in {DOUBLE_RANGE}"),
        (lambda: CameraInfo(k=np.zeros(3), check_fields=True),
         "The 'k' numpy.ndarray() must have a size of 9"),
        (lambda: CameraInfo(k=np.zeros(9, dtype=np.float32), check_fields=True),
         "The 'k' numpy.ndarray() must have the dtype of 'numpy.float64'"),
        (lambda: JointState(header=Pose(), check_fields=True),
         "The 'header' field must be a sub message of type 'Header'"),
        (lambda: JointState(name="abc", check_fields=True),
         "The 'name' field must be a set or sequence and each value of type 'str'"),
        (lambda: NodeEntitiesInfo(node_name="x" * 300, check_fields=True),
         "The 'node_name' field must be string value not longer than 256"),
        (lambda: SetBool.Event(request=[SetBool.Request()] * 2, check_fields=True),
         "The 'request' field must be a set or sequence with length <= 1 and each value of "
         "type 'SetBool_Request'"),
        (lambda: Byte(data=1, check_fields=True),
         "The 'data' field must be of type 'bytes' or 'ByteString' with length 1"),
        (lambda: ByteMultiArray(data=[1], check_fields=True),
         "The 'data' field must be a set or sequence and each value of type 'bytes'"),
        (lambda: SolidPrimitive(dimensions=array.array("d", [1, 2, 3, 4]), check_fields=True),
         "The 'dimensions' array.array() must have a size <= 3"),
        (lambda: setattr(Int32(check_fields=True), "data", "x"),
         "The 'data' field must be of type 'int'"),
    ],
)
def test_checked_fields_fail_as_rosidl(make: object, message: str) -> None:
    with pytest.raises(AssertionError) as caught:
        make()  # type: ignore[operator]
    assert str(caught.value) == message


def test_unchecked_fields_take_anything_but_convert_numbers() -> None:
    assert Int32(data=1.5, check_fields=False).data == 1.5
    with pytest.raises(OverflowError):
        Image(data=[300], check_fields=True)  # array.array refuses it, checked or not


def test_equality_copy_and_pickle() -> None:
    a = JointState(name=["j"], position=[1.0])
    assert a == JointState(name=["j"], position=[1.0])
    assert a != JointState(name=["j"], position=[2.0])
    assert a != Header() and a != 5
    assert CameraInfo() == CameraInfo() and CameraInfo(k=[1.0] * 9) != CameraInfo()
    for other in (copy.copy(a), copy.deepcopy(a)):
        assert other == a and other is not a
    with pytest.raises(AttributeError):
        a.foo = 1  # type: ignore[attr-defined]


def test_service_and_action_classes() -> None:
    assert (SetBool.Request, SetBool.Response, SetBool.Event) == tuple(
        interface_class(f"std_srvs/srv/SetBool_{p}") for p in ("Request", "Response", "Event")
    )
    assert type(SetBool).__name__ == "Metaclass_SetBool"
    with pytest.raises(NotImplementedError, match="Service classes can not be instantiated"):
        SetBool()
    action = FollowJointTrajectory
    assert action.__module__ == "control_msgs.action._follow_joint_trajectory"
    assert action.Goal is interface_class("control_msgs/action/FollowJointTrajectory_Goal")
    impl = action.Impl
    request = impl.SendGoalService.Request()
    assert isinstance(request.goal, action.Goal)
    assert request.goal_id.uuid.dtype == np.uint8
    assert impl.GetResultService.Response().result == action.Result()
    assert isinstance(impl.FeedbackMessage().feedback, action.Feedback)
    assert impl.CancelGoalService is interface_class("action_msgs/srv/CancelGoal")
    assert impl.GoalStatusMessage is interface_class("action_msgs/msg/GoalStatusArray")
    with pytest.raises(NotImplementedError, match="Action classes can not be instantiated"):
        action()


def test_type_support_is_marked_on_import() -> None:
    meta = type(interface_class("std_msgs/msg/Float64"))
    meta.__import_type_support__()
    assert meta._TYPE_SUPPORT == "std_msgs/msg/Float64"
    assert None not in (meta._CREATE_ROS_MESSAGE, meta._CONVERT_FROM_PY, meta._CONVERT_TO_PY)


def test_type_name_of() -> None:
    assert type_name_of(JointState) == "sensor_msgs/msg/JointState"
    assert type_name_of(JointState()) == "sensor_msgs/msg/JointState"
    assert type_name_of(SetBool) == "std_srvs/srv/SetBool"
    assert type_name_of(SetBool.Request()) == "std_srvs/srv/SetBool_Request"
    assert type_name_of(FollowJointTrajectory) == "control_msgs/action/FollowJointTrajectory"
    for wrong in (3, int, default_store().new("std_msgs/msg/Int32")):
        with pytest.raises(TypeError, match="expects a rosidl-style message"):
            type_name_of(wrong)


def test_conversion_copies_and_refuses_other_objects() -> None:
    store = default_store()
    js = JointState(name=["a"], position=[1.0], velocity=[2.0])
    obj = to_store(js, store)
    js.position[0] = 9.0
    js.name.append("b")
    assert obj.position.tolist() == [1.0] and obj.name == ["a"]
    back = from_store(JointState, obj)
    obj.velocity[0] = 7.0
    assert back.velocity == array.array("d", [2.0])
    info = CameraInfo(k=[1.0] * 9)
    info_obj = to_store(info, store)
    info.k[0] = 5.0
    assert info_obj.k[0] == 1.0
    with pytest.raises(TypeError, match="sensor_msgs/msg/JointState store message"):
        from_store(JointState, store.new("std_msgs/msg/Header"))
    with pytest.raises(TypeError, match="rosidl-style message"):
        to_store(store.new("std_msgs/msg/Header"), store)
    bad = JointState()
    bad.header = 5
    with pytest.raises(TypeError, match="cannot convert sensor_msgs/msg/JointState"):
        to_store(bad, store)
