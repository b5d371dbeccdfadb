import math

import pytest

from ar4sim.control.controllers.gripper_action import GripperGoal, GripperGoalHandle
from ar4sim.control.controllers.parallel_gripper_action import (
    ParallelGripperGoal,
    ParallelGripperGoalHandle,
)
from ar4sim.control.errors import ControlError
from ar4sim.control.goal_handle import GoalStatus

from .rig import Rig

GRIPPER = "position_controllers/GripperActionController"
PARALLEL = "parallel_gripper_action_controller/GripperActionController"


def rig(params=None, **kw):
    r = Rig({"gripper": (GRIPPER, {"joint": "gripper_jaw1_joint", **(params or {})})}, **kw)
    return r, r.controller("gripper")


def goal(ctrl, position, effort=5.0):
    g = GripperGoal(position, effort)
    assert ctrl.check_goal(g) is None
    handle = GripperGoalHandle(g)
    ctrl.accept_goal(handle)
    return handle


def test_goal_reached_reports_position_and_requested_effort():
    r, ctrl = rig()
    handle = goal(ctrl, 0.014, effort=7.0)
    r.step(3)
    assert handle.status is GoalStatus.SUCCEEDED
    res = handle.result
    assert res.reached_goal and not res.stalled
    assert res.position == pytest.approx(0.014) and res.effort == 7.0
    assert r.state("gripper_jaw2_joint") == pytest.approx(0.014)  # mimic follows
    assert handle.take_feedback() is None  # never any feedback


def test_blocked_gripper_stalls_and_aborts_after_timeout():
    r, ctrl = rig({"stall_timeout": 0.3}, gripper_params={"disable_commands": "true"})
    handle = goal(ctrl, 0.014)
    r.run_for(0.2)
    assert handle.is_active
    r.run_for(0.2)
    assert handle.status is GoalStatus.ABORTED
    assert handle.result.stalled and not handle.result.reached_goal


def test_allow_stalling_turns_a_stall_into_success():
    r, ctrl = rig({"stall_timeout": 0.1, "allow_stalling": True},
                  gripper_params={"disable_commands": "true"})
    handle = goal(ctrl, 0.01)
    r.run_for(0.3)
    assert handle.status is GoalStatus.SUCCEEDED and handle.result.stalled


def test_new_goal_cancels_old_and_cancel_holds_measured():
    r, ctrl = rig(gripper_params={"disable_commands": "true"})
    first = goal(ctrl, 0.01)
    second = goal(ctrl, 0.012)
    assert first.status is GoalStatus.CANCELED and first.result is None
    r.step(2)
    assert ctrl.cancel_goal(second)
    assert second.status is GoalStatus.CANCELED
    r.step(2)
    assert ctrl.command_interfaces[0].get_value() == pytest.approx(0.0)  # measured position


@pytest.mark.parametrize(("position", "needle"), [(math.nan, "not finite"),
                                                  (0.05, "outside its URDF limits"),
                                                  (-0.01, "outside its URDF limits")])
def test_goals_no_gripper_can_take_are_rejected(position, needle):
    _, ctrl = rig()
    assert needle in ctrl.check_goal(GripperGoal(position, 1.0))


def test_empty_joint_fails_configuration():
    with pytest.raises(ControlError, match="parameter 'joint' is empty"):
        Rig({"gripper": (GRIPPER, {})})


def test_parallel_gripper_needs_exactly_one_position():
    r = Rig({"gripper": (PARALLEL, {"joint": "gripper_jaw1_joint"})})
    ctrl = r.controller("gripper")
    assert "exactly one position" in ctrl.check_parallel_goal(ParallelGripperGoal(position=[]))
    g = ParallelGripperGoal(name=["gripper_jaw1_joint"], position=[0.012])
    assert ctrl.check_parallel_goal(g) is None
    handle = ParallelGripperGoalHandle(g)
    ctrl.accept_parallel_goal(handle)
    r.step(3)
    assert handle.status is GoalStatus.SUCCEEDED
    assert handle.result.position == [pytest.approx(0.012)] and handle.result.reached_goal
