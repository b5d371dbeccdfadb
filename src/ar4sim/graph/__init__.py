"""The node graph: Context, Node, topics, services, actions, parameters, clock, executors."""

from typing import TYPE_CHECKING, Any

from ar4sim.graph.callback_groups import (
    CallbackGroup,
    MutuallyExclusiveCallbackGroup,
    ReentrantCallbackGroup,
)
from ar4sim.graph.client import Client
from ar4sim.graph.clock import Clock, ClockType, Duration, Time
from ar4sim.graph.context import Context
from ar4sim.graph.errors import (
    ActionError,
    ContextClosedError,
    GraphError,
    InvalidQoSError,
    ServiceCallError,
    ServiceTimeoutError,
    ServiceUnavailableError,
)
from ar4sim.graph.executors import Executor, MultiThreadedExecutor, SingleThreadedExecutor
from ar4sim.graph.future import Future
from ar4sim.graph.node import Node
from ar4sim.graph.parameters import Parameter, ParameterDescriptor, SetResult
from ar4sim.graph.publisher import Publisher
from ar4sim.graph.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSPresetProfiles,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_action_status_default,
    qos_profile_default,
    qos_profile_latched,
    qos_profile_parameter_events,
    qos_profile_sensor_data,
    qos_profile_services_default,
    qos_profile_system_default,
)
from ar4sim.graph.rate import Rate
from ar4sim.graph.service import Service
from ar4sim.graph.subscription import Subscription
from ar4sim.graph.timer import Timer

__all__ = [
    "ActionClient",
    "ActionServer",
    "CancelResponse",
    "ClientGoalHandle",
    "GoalResponse",
    "GoalStatus",
    "ServerGoalHandle",
    "ActionError",
    "CallbackGroup",
    "Client",
    "Clock",
    "ClockType",
    "Context",
    "ContextClosedError",
    "DurabilityPolicy",
    "Duration",
    "Executor",
    "Future",
    "GraphError",
    "HistoryPolicy",
    "InvalidQoSError",
    "LivelinessPolicy",
    "MultiThreadedExecutor",
    "MutuallyExclusiveCallbackGroup",
    "Node",
    "Parameter",
    "ParameterDescriptor",
    "Publisher",
    "QoSPresetProfiles",
    "QoSProfile",
    "Rate",
    "ReentrantCallbackGroup",
    "ReliabilityPolicy",
    "ServiceCallError",
    "ServiceTimeoutError",
    "ServiceUnavailableError",
    "Service",
    "SetResult",
    "SingleThreadedExecutor",
    "Subscription",
    "Time",
    "Timer",
    "qos_profile_action_status_default",
    "qos_profile_default",
    "qos_profile_latched",
    "qos_profile_parameter_events",
    "qos_profile_sensor_data",
    "qos_profile_services_default",
    "qos_profile_system_default",
]

# The action names load with their first use: a command that only echoes a topic does not pay
# for the action machinery's import.
_ACTION_NAMES = frozenset({
    "ActionClient", "ActionServer", "CancelResponse", "ClientGoalHandle", "GoalResponse",
    "GoalStatus", "ServerGoalHandle",
})

if TYPE_CHECKING:
    from ar4sim.graph.action import (
        ActionClient,
        ActionServer,
        CancelResponse,
        ClientGoalHandle,
        GoalResponse,
        GoalStatus,
        ServerGoalHandle,
    )


def __getattr__(name: str) -> Any:
    if name in _ACTION_NAMES:
        from ar4sim.graph import action

        return getattr(action, name)
    raise AttributeError(f"module 'ar4sim.graph' has no attribute {name!r}")
