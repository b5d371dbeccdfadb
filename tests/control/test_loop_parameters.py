"""What the loop keeps between cycles follows runtime parameter changes and the latest cycle."""

from __future__ import annotations

import pytest

from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint

from .ar4_urdf import ARM_JOINTS
from .rig import JTC, Rig, jtc_params

JSB = "joint_state_broadcaster/JointStateBroadcaster"


def _ramp() -> JointTrajectory:
    """Return joint_1 from 0 to 1 rad in 1 s (linear: positions only)."""
    return JointTrajectory(list(ARM_JOINTS), [
        TrajectoryPoint([1.0] + [0.0] * 5, [], [], [], 1.0)])


def test_speed_scaling_changed_at_runtime_slows_the_reference_from_then_on() -> None:
    r = Rig({"jtc": (JTC, jtc_params())})
    ctrl = r.controller("jtc")
    assert ctrl.submit_trajectory(_ramp()) is None
    r.step(21)  # the first cycle captures the start; 20 periods of 10 ms follow
    before = ctrl.state_sample.reference.positions[0]
    assert before == pytest.approx(0.2, abs=1e-9)
    assert ctrl.set_parameters({"speed_scaling.initial_scaling_factor": 0.5}) is None
    r.step(20)
    sample = ctrl.state_sample
    assert sample.reference.positions[0] == pytest.approx(0.3, abs=1e-9)
    assert sample.speed_scaling_factor == 0.5


def test_interpolation_method_changed_at_runtime_takes_effect() -> None:
    r = Rig({"jtc": (JTC, jtc_params())})
    ctrl = r.controller("jtc")
    assert ctrl.submit_trajectory(JointTrajectory(list(ARM_JOINTS), [
        TrajectoryPoint([0.5] + [0.0] * 5, [], [], [], 0.5),
        TrajectoryPoint([1.0] + [0.0] * 5, [], [], [], 1.0)])) is None
    r.step(11)
    assert ctrl.state_sample.reference.positions[0] == pytest.approx(0.1, abs=1e-9)
    assert ctrl.set_parameters({"interpolation_method": "none"}) is None
    r.step()
    # Without interpolation, a time before the first point gives the state it started from.
    assert ctrl.state_sample.reference.positions[0] == 0.0
    r.run_for(0.5)
    assert ctrl.state_sample.reference.positions[0] == 1.0


def test_state_sample_is_the_last_cycles_and_the_same_object_when_read_twice() -> None:
    r = Rig({"jtc": (JTC, jtc_params())})
    ctrl = r.controller("jtc")
    seen = []
    ctrl.on_state = lambda: seen.append(ctrl.state_sample)
    assert ctrl.submit_trajectory(_ramp()) is None
    r.step(5)
    assert len(seen) == 5
    assert ctrl.state_sample is seen[-1] and ctrl.state_sample is ctrl.state_sample
    assert [s.stamp_s for s in seen] == sorted({s.stamp_s for s in seen})
    ctrl.on_state = None
    r.step(3)
    latest = ctrl.state_sample
    assert latest.stamp_s == pytest.approx(r.time_s - r.cm.period_s)
    # The command written in the cycle, as the hardware got it, not a later value.
    command = r.cm.resource_manager.command_value("joint_1/position")
    assert latest.output.positions[0] == command
    assert latest.feedback.time_from_start_s == pytest.approx(latest.stamp_s - seen[0].stamp_s)


def test_joint_state_follows_the_latest_cycle_and_runtime_extra_joints() -> None:
    r = Rig({"jtc": (JTC, jtc_params()), "jsb": (JSB, {})})
    jsb = r.controller("jsb")
    seen = []
    jsb.on_state = lambda: seen.append((jsb.joint_state, jsb.dynamic_joint_state))
    assert r.controller("jtc").submit_trajectory(JointTrajectory(list(ARM_JOINTS), [
        TrajectoryPoint([0.1] * 6, [], [], [], 0.0)])) is None
    r.step(4)
    js, dyn = seen[-1]
    assert jsb.joint_state is js and jsb.dynamic_joint_state is dyn
    assert js.position[js.name.index("joint_1")] == pytest.approx(0.1)
    row = dyn.joint_names.index("joint_1")
    assert dyn.values[row][dyn.interface_names[row].index("position")] == pytest.approx(0.1)
    assert jsb.set_parameters({"extra_joints": ["fake"], "frame_id": "world"}) is None
    r.step()
    latest = jsb.joint_state
    assert latest is not js and latest.name[-1] == "fake" and latest.position[-1] == 0.0
    assert latest.frame_id == "world"
    assert jsb.set_parameters({"publish_dynamic_joint_states": False}) is None
    r.step()
    assert jsb.dynamic_joint_state is None and seen[-1][1] is None
