import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ar4sim.control.controllers.joint_trajectory import (
    GOAL_TOLERANCE_VIOLATED,
    INVALID_GOAL,
    PATH_TOLERANCE_VIOLATED,
    SUCCESSFUL,
    JointTrajectoryController,
    TrajectoryGoal,
    TrajectoryGoalHandle,
)
from ar4sim.control.goal_handle import GoalStatus
from ar4sim.control.lifecycle import LifecycleState
from ar4sim.control.trajectory.point import JointTolerance, JointTrajectory, TrajectoryPoint
from ar4sim.control.trajectory.spline import interpolate

from .ar4_urdf import ARM_JOINTS
from .rig import JTC, Rig, jtc_params


def rig(**params: object) -> tuple[Rig, JointTrajectoryController]:
    r = Rig({"jtc": (JTC, jtc_params(**params))})
    return r, r.controller("jtc")


def point(positions, t, velocities=None, accelerations=None):
    return TrajectoryPoint(list(positions), list(velocities or []), list(accelerations or []),
                           [], t)


def traj(*points, joints=ARM_JOINTS, stamp=0.0):
    return JointTrajectory(list(joints), list(points), stamp)


def send(ctrl, trajectory, **kw) -> TrajectoryGoalHandle:
    goal = TrajectoryGoal(trajectory, **kw)
    assert ctrl.check_goal(goal) is None, ctrl.check_goal(goal)
    handle = TrajectoryGoalHandle(goal)
    ctrl.accept_goal(handle)
    return handle


# --- validation (spec 1.3 plus limits and finiteness) ----------------------------------------
Z6 = [0.0] * 6


@pytest.mark.parametrize(
    ("trajectory", "params", "needle"),
    [
        (traj(point([0.1] * 3, 1.0), joints=ARM_JOINTS[:3]), {}, "allow_partial_joints_goal"),
        (traj(), {}, "no points"),
        (traj(point(Z6, 1.0), joints=[*ARM_JOINTS[:5], "joint_9"]), {}, "unknown joint"),
        (traj(point(Z6, 1.0, [0.1] * 6)), {"allow_nonzero_velocity_at_trajectory_end": False},
         "non-zero velocities"),
        (traj(point(Z6, 1.0), stamp=0.5), {}, "ends in the past"),
        (traj(point(Z6, 1.0), point(Z6, 1.0)), {}, "increase strictly"),
        (traj(point([0.0] * 5, 1.0)), {}, "5 positions for 6 joints"),
        (traj(point(Z6, 1.0, [0.0] * 2)), {}, "2 velocities"),
        (traj(TrajectoryPoint(Z6, [], [], Z6, 1.0)), {}, "no effort command interface"),
        (traj(point([0, 0, math.nan, 0, 0, 0], 1.0)), {},
         "point 0: positions of joint_3 are NaN, not finite"),
        (traj(point(Z6, 1.0, [0, math.inf, 0, 0, 0, 0])), {},
         "point 0: velocities of joint_2 are inf, not finite"),
        (traj(point([0, 0, 1.2, 0, 0, 0], 1.0)), {}, "outside its URDF limits"),
        (traj(point(Z6, 1.0), joints=["joint_1"] * 6), {}, "repeat"),
    ],
)
def test_invalid_trajectories_are_rejected(trajectory, params, needle):
    r, ctrl = rig(**params)
    r.time_s = 2.0
    r.step()
    why = ctrl.check_goal(TrajectoryGoal(trajectory))
    assert why is not None and needle in why
    assert ctrl.submit_trajectory(trajectory) is not None


def test_empty_joint_names_rejected_with_partial_goals():
    _, ctrl = rig(allow_partial_joints_goal=True)
    assert "empty joint_names" in ctrl.check_goal(TrajectoryGoal(traj(point([], 1), joints=[])))


def test_stamp_in_past_with_end_in_future_is_accepted():
    r, ctrl = rig()
    r.run_for(1.0)
    assert ctrl.check_goal(TrajectoryGoal(traj(point(Z6, 2.0), stamp=0.5))) is None


def test_inactive_controller_rejects_goals():
    r = Rig({"jtc": (JTC, jtc_params())}, activate=False)
    assert "not active" in r.controller("jtc").check_goal(TrajectoryGoal(traj(point(Z6, 1.0))))


# --- following, timing, success -----------------------------------------------------------
def test_goal_is_followed_linearly_and_succeeds_then_holds_last_point():
    r, ctrl = rig()
    target = [0.5, 0.2, -0.3, 0.1, 0.4, -0.2]
    handle = send(ctrl, traj(point(target, 1.0)))
    start = r.time_s
    r.step()  # first sample captures the start state at `start`
    r.run_for(0.49)
    # the last cycle ran at t - 0.01 and read back the command sampled at t - 0.01 (one period
    # ahead of the cycle before it)
    t = r.time_s - start
    assert r.state("joint_1") == pytest.approx(0.5 * (t - 0.01), abs=1e-9)
    assert handle.is_active
    r.run_for(0.7)
    assert handle.status is GoalStatus.SUCCEEDED
    assert handle.result.error_code == SUCCESSFUL
    assert handle.result.error_string == "Goal successfully reached!"
    assert [r.state(j) for j in ARM_JOINTS] == pytest.approx(target, abs=1e-9)
    assert ctrl.is_holding
    r.run_for(0.2)
    assert [r.state(j) for j in ARM_JOINTS] == pytest.approx(target, abs=1e-9)


def test_command_is_sampled_one_period_ahead_of_the_reference():
    r, ctrl = rig()
    ctrl.submit_trajectory(traj(point([1.0] + [0.0] * 5, 1.0)))
    r.step(11)  # first sample at t0, then 10 more cycles
    sample = ctrl.state_sample
    ref = sample.reference.positions[0]
    out = sample.output.positions[0]
    assert out - ref == pytest.approx(0.01 * 1.0, abs=1e-9)  # slope 1 rad/s, one period
    assert sample.reference.time_from_start_s == pytest.approx(0.10, abs=1e-9)


def test_zero_time_point_jumps_without_blend():
    r, ctrl = rig()
    ctrl.submit_trajectory(traj(point([0.1] + [0.0] * 5, 0.0)))
    r.step(2)
    assert r.state("joint_1") == pytest.approx(0.1)


def test_zero_time_jump_beyond_path_tolerance_holds_on_first_sample():
    r, ctrl = rig()
    ctrl.submit_trajectory(traj(point([0.3] + [0.0] * 5, 0.0)))
    r.step(3)
    assert ctrl.is_holding and r.state("joint_1") == 0.0


def test_cubic_first_segment_blends_from_measured_state_with_zero_velocity():
    r, ctrl = rig()
    ctrl.submit_trajectory(traj(point([1.0] + [0.0] * 5, 1.0, Z6)))
    r.step()
    r.run_for(0.5)
    ref = ctrl.state_sample.reference
    # cubic from (0, v0=0) to (1, v1=0) at half time: 0.5, velocity 1.5
    assert ref.positions[0] == pytest.approx(0.5, abs=1e-9)
    assert ref.velocities[0] == pytest.approx(1.5, abs=1e-9)


def test_stamped_trajectory_skips_points_already_due():
    r, ctrl = rig()
    r.run_for(1.0)
    now = r.time_s
    ctrl.submit_trajectory(traj(point([0.2] + [0.0] * 5, 0.5), point([0.4] + [0.0] * 5, 2.0),
                                stamp=now - 1.0))
    r.step()
    ref = ctrl.state_sample.reference
    # at stamp+1.0 we are in the second segment: 0.2 + (0.5/1.5)*0.2
    assert ref.positions[0] == pytest.approx(0.2 + 0.2 * (0.5 / 1.5), abs=1e-6)


def test_interpolation_none_outputs_next_point():
    r, ctrl = rig(interpolation_method="none")
    ctrl.submit_trajectory(traj(point([0.2] + [0.0] * 5, 0.5), point([0.4] + [0.0] * 5, 1.0)))
    r.step()
    r.run_for(0.6)
    assert ctrl.state_sample.reference.positions[0] == pytest.approx(0.4)


# --- splines --------------------------------------------------------------------------------
def test_splines_match_boundaries_and_degrade_outside():
    a = point([0.0], 0.0, [0.5], [0.1])
    b = point([1.0], 2.0, [-0.2], [0.3])
    for t, p, v, acc in ((0.0, 0.0, 0.5, 0.1), (2.0, 1.0, -0.2, 0.3)):
        s = interpolate(a, 0.0, b, 2.0, t)
        assert (s.positions[0], s.velocities[0], s.accelerations[0]) == pytest.approx((p, v, acc))
    cubic = interpolate(point([0.0], 0, [0.5]), 0.0, point([1.0], 2, [-0.2]), 2.0, 2.0)
    assert (cubic.positions[0], cubic.velocities[0]) == pytest.approx((1.0, -0.2))
    outside = interpolate(a, 0.0, b, 2.0, 3.0)
    assert outside.positions[0] == 1.0 and outside.accelerations[0] == 0.0


# --- partial goals and order ---------------------------------------------------------------
def test_partial_goal_reorders_and_fills_missing_from_position_command():
    r, ctrl = rig(allow_partial_joints_goal=True)
    ctrl.submit_trajectory(traj(point([0.0] * 5 + [0.15], 0.0)))
    r.step(3)
    handle = send(ctrl, traj(point([0.3, 0.1], 0.5), joints=["joint_3", "joint_1"]))
    r.run_for(1.0)
    assert handle.status is GoalStatus.SUCCEEDED
    assert r.state("joint_1") == pytest.approx(0.1)
    assert r.state("joint_3") == pytest.approx(0.3)
    assert r.state("joint_6") == pytest.approx(0.15)  # kept from its position command


# --- tolerances -------------------------------------------------------------------------------
def test_path_tolerance_violation_aborts_and_holds_measured_position():
    r = Rig({"jtc": (JTC, jtc_params())},
            hardware_params={"position_state_following_offset": "0.3"})
    ctrl = r.controller("jtc")
    handle = send(ctrl, traj(point([0.5] + [0.0] * 5, 2.0)))
    r.run_for(0.3)
    assert handle.status is GoalStatus.ABORTED
    assert handle.result.error_code == PATH_TOLERANCE_VIOLATED
    assert handle.result.error_string == "Aborted due to path tolerance violation"
    assert ctrl.is_holding


def test_goal_time_exceeded_aborts_with_code_minus_5():
    r = Rig({"jtc": (JTC, jtc_params(**{"constraints.goal_time": 0.2}))},
            hardware_params={"position_state_following_offset": "0.05"})
    ctrl = r.controller("jtc")
    for j in ARM_JOINTS:
        ctrl.set_parameters({f"constraints.{j}.trajectory": 0.0})
    handle = send(ctrl, traj(point([0.5] + [0.0] * 5, 0.5)))
    r.run_for(0.6)
    assert handle.is_active  # outside goal tolerance, still within goal_time
    r.run_for(0.3)
    assert handle.status is GoalStatus.ABORTED
    assert handle.result.error_code == GOAL_TOLERANCE_VIOLATED
    assert handle.result.error_string.startswith("Aborted due to goal_time_tolerance exceeding by")


def test_goal_time_zero_waits_forever_outside_goal_tolerance():
    r = Rig({"jtc": (JTC, jtc_params(**{f"constraints.{j}.trajectory": 0.0 for j in ARM_JOINTS}))},
            hardware_params={"position_state_following_offset": "0.05"})
    handle = send(r.controller("jtc"), traj(point([0.5] + [0.0] * 5, 0.3)))
    r.run_for(2.0)
    assert handle.is_active


def test_goal_tolerances_from_the_goal_override_defaults():
    r = Rig({"jtc": (JTC, jtc_params(**{f"constraints.{j}.trajectory": 0.0 for j in ARM_JOINTS}))},
            hardware_params={"position_state_following_offset": "0.05"})
    handle = send(r.controller("jtc"), traj(point([0.5] + [0.0] * 5, 0.3)),
                  goal_tolerance=[JointTolerance(j, position=0.1) for j in ARM_JOINTS])
    r.run_for(0.6)
    assert handle.status is GoalStatus.SUCCEEDED


def test_goal_path_tolerance_minus_one_disables_the_check():
    r = Rig({"jtc": (JTC, jtc_params())},
            hardware_params={"position_state_following_offset": "0.3"})
    handle = send(r.controller("jtc"), traj(point([0.5] + [0.0] * 5, 1.0)),
                  path_tolerance=[JointTolerance(j, position=-1.0) for j in ARM_JOINTS],
                  goal_tolerance=[JointTolerance(j, position=0.5) for j in ARM_JOINTS])
    r.run_for(1.5)
    assert handle.status is GoalStatus.SUCCEEDED


def test_topic_path_violation_holds_without_goal():
    r = Rig({"jtc": (JTC, jtc_params())},
            hardware_params={"position_state_following_offset": "0.3"})
    ctrl = r.controller("jtc")
    ctrl.submit_trajectory(traj(point([0.5] + [0.0] * 5, 2.0)))
    r.run_for(0.2)
    assert ctrl.is_holding


# --- preemption, cancel, topic override, lifecycle -------------------------------------------
def test_new_goal_preempts_old_with_invalid_goal():
    r, ctrl = rig()
    first = send(ctrl, traj(point([0.5] + [0.0] * 5, 2.0)))
    r.run_for(0.3)
    second = send(ctrl, traj(point([-0.2] + [0.0] * 5, 0.5)))
    assert first.status is GoalStatus.ABORTED
    assert first.result.error_code == INVALID_GOAL
    assert first.result.error_string == "Current goal preempted by new incoming action."
    r.run_for(1.0)
    assert second.status is GoalStatus.SUCCEEDED
    assert r.state("joint_1") == pytest.approx(-0.2)


def test_cancel_holds_measured_position():
    r, ctrl = rig()
    handle = send(ctrl, traj(point([0.8] + [0.0] * 5, 2.0)))
    r.run_for(0.5)
    assert ctrl.cancel_goal(handle)
    assert handle.status is GoalStatus.CANCELED and handle.result is None
    r.step(2)
    held = r.state("joint_1")
    assert 0.1 < held < 0.4
    r.run_for(1.0)
    assert r.state("joint_1") == pytest.approx(held, abs=1e-9)
    other = TrajectoryGoalHandle(TrajectoryGoal(traj(point(Z6, 1.0))))
    assert not ctrl.cancel_goal(other)


def test_topic_message_replaces_trajectory_but_not_the_goal():
    r, ctrl = rig()
    handle = send(ctrl, traj(point([0.8] + [0.0] * 5, 2.0)))
    r.run_for(0.2)
    assert ctrl.submit_trajectory(traj(point([0.1] + [0.0] * 5, 0.3))) is None
    r.run_for(0.6)
    assert handle.status is GoalStatus.SUCCEEDED  # judged against the topic trajectory
    assert r.state("joint_1") == pytest.approx(0.1)


def test_deactivation_aborts_goal_and_zeroes_velocity_commands():
    r, ctrl = rig()
    handle = send(ctrl, traj(point([0.8] + [0.0] * 5, 2.0)))
    r.run_for(0.5)
    velocity_cmd = ctrl.command_interfaces[6]
    assert velocity_cmd.name == "joint_1/velocity" and velocity_cmd.get_value() != 0.0
    assert r.cm.switch_controllers([], ["jtc"], strictness=2).ok
    assert handle.status is GoalStatus.ABORTED
    assert handle.result.error_string == "Current goal cancelled during deactivate transition."
    assert ctrl.state is LifecycleState.INACTIVE
    assert r.cm.resource_manager.command_value("joint_1/velocity") == 0.0


def test_reactivation_starts_from_last_command_without_jump():
    r, ctrl = rig()
    ctrl.submit_trajectory(traj(point([0.4] + [0.0] * 5, 0.3)))
    r.run_for(0.5)
    r.cm.switch_controllers([], ["jtc"])
    r.cm.switch_controllers(["jtc"], [])
    r.run_for(0.2)
    assert r.state("joint_1") == pytest.approx(0.4)


def test_query_state_answers_inside_the_trajectory_only():
    r, ctrl = rig()
    ctrl.submit_trajectory(traj(point([1.0] + [0.0] * 5, 1.0)))
    r.step()
    start = ctrl.state_sample.stamp_s
    inside = ctrl.query_state(start + 0.5)
    assert inside.success and inside.point.positions[0] == pytest.approx(0.5)
    assert not ctrl.query_state(start + 1.5).success
    assert not ctrl.query_state(start - 0.5).success


def test_velocity_only_without_gains_commands_zero_velocity():
    r = Rig({"jtc": (JTC, jtc_params(command_interfaces=["velocity"]))})
    ctrl = r.controller("jtc")
    ctrl.submit_trajectory(traj(point([0.5] + [0.0] * 5, 1.0)))
    r.run_for(0.5)
    assert ctrl.command_interfaces[0].get_value() == 0.0


def test_velocity_only_pid_drives_toward_reference():
    gains = {f"gains.{j}.p": 5.0 for j in ARM_JOINTS}
    gains.update({f"gains.{j}.ff_velocity_scale": 1.0 for j in ARM_JOINTS})
    r = Rig({"jtc": (JTC, jtc_params(command_interfaces=["velocity"], **gains))},
            hardware_params={"calculate_dynamics": "true"})
    ctrl = r.controller("jtc")
    handle = send(ctrl, traj(point([0.5] + [0.0] * 5, 1.0)))
    r.run_for(0.5)
    assert ctrl.command_interfaces[0].get_value() > 0.3
    r.run_for(1.5)
    assert handle.status is GoalStatus.SUCCEEDED
    assert r.state("joint_1") == pytest.approx(0.5, abs=0.02)


@pytest.mark.parametrize(
    ("params", "needle"),
    [
        ({"command_interfaces": ["velocity", "effort"]}, "legal combination"),
        ({"state_interfaces": ["velocity"]}, "must include 'position'"),
        ({"command_interfaces": ["effort"], "state_interfaces": ["position"]}, "need"),
        ({"interpolation_method": "spline"}, "splines, none"),
        ({"joints": []}, "at least one"),
    ],
)
def test_bad_configuration_fails_before_anything_moves(params, needle):
    from ar4sim.control.errors import ControlError

    with pytest.raises(ControlError, match=needle):
        Rig({"jtc": (JTC, jtc_params(**params))})


_finite = st.floats(-3.0, 3.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(p0=_finite, v0=_finite, a0=_finite, p1=_finite, v1=_finite, a1=_finite,
       duration=st.floats(0.05, 5.0))
def test_quintic_segment_meets_both_boundaries(p0, v0, a0, p1, v1, a1, duration):
    a = point([p0], 0.0, [v0], [a0])
    b = point([p1], duration, [v1], [a1])
    start = interpolate(a, 1.0, b, 1.0 + duration, 1.0)
    end = interpolate(a, 1.0, b, 1.0 + duration, 1.0 + duration - 1e-12)
    assert (start.positions[0], start.velocities[0], start.accelerations[0]) == pytest.approx(
        (p0, v0, a0), abs=1e-9)
    assert (end.positions[0], end.velocities[0]) == pytest.approx((p1, v1), abs=1e-6)
    assert end.accelerations[0] == pytest.approx(a1, abs=1e-4)
