"""Descriptors of service and action types: the message types and wire names they are made of."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class ServiceType:
    """A service type: its request and response message types and its wire identity."""

    name: str  #: e.g. ``example_interfaces/srv/AddTwoInts``
    request: str  #: request message type name, ``<name>_Request``
    response: str  #: response message type name, ``<name>_Response``
    type_hash: str  #: RIHS01 hash of the service type (request, response, event)
    dds_type_name: str  #: e.g. ``example_interfaces::srv::dds_::AddTwoInts_``
    event: str  #: service introspection message type, ``<name>_Event``
    request_class: type = field(compare=False, repr=False)  #: class of the request
    response_class: type = field(compare=False, repr=False)  #: class of the response


@dataclass(frozen=True)
class ActionType:
    """An action type: goal, result and feedback, and the services and topics it runs on."""

    name: str  #: e.g. ``control_msgs/action/FollowJointTrajectory``
    goal: str  #: goal message type name, ``<name>_Goal``
    result: str  #: result message type name, ``<name>_Result``
    feedback: str  #: feedback message type name, ``<name>_Feedback``
    send_goal: ServiceType  #: ``<name>_SendGoal`` on ``<action>/_action/send_goal``
    get_result: ServiceType  #: ``<name>_GetResult`` on ``<action>/_action/get_result``
    feedback_message: str  #: ``<name>_FeedbackMessage``, topic ``<action>/_action/feedback``
    feedback_message_hash: str  #: RIHS01 hash of the feedback message type
    feedback_message_dds_type_name: str  #: e.g. ``pkg::action::dds_::Name_FeedbackMessage_``
    cancel_goal: ServiceType  #: ``action_msgs/srv/CancelGoal`` on ``<action>/_action/cancel_goal``
    status: str  #: ``action_msgs/msg/GoalStatusArray`` on ``<action>/_action/status``
    status_hash: str  #: RIHS01 hash of the status message type
    status_dds_type_name: str  #: ``action_msgs::msg::dds_::GoalStatusArray_``
    type_hash: str  #: RIHS01 hash of the action type itself
