"""Tracking of the left arm in the MuJoCo world, following a fixed 6-joint trajectory.

The trajectory peaks at 80 % of the velocity limits; it runs through the AR4 driver's
controllers.yaml, the controller manager at 60 Hz and the simulated GazeboSimSystem. Prints one
JSON line: rms_rad and max_rad of the trajectory controller's position error (reference −
measured) over the motion; the goal is max ≤ 0.005.
"""

from __future__ import annotations

import json
import math
import time

from ar4sim.control.controller_manager import STRICT, ControllerManager
from ar4sim.control.controllers.joint_trajectory import (
    JointTrajectoryController,
    TrajectoryGoal,
    TrajectoryGoalHandle,
)
from ar4sim.control.hardware.component_parser import parse_joint_limits
from ar4sim.control.parameter_files import read_parameter_file
from ar4sim.control.trajectory.point import JointTrajectory, TrajectoryPoint
from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.control_loop import ControlLoop
from ar4sim.sim.hardware import sim_hardware
from ar4sim.sim.pose import Pose
from ar4sim.sim.world import HookStage, World

VELOCITY_LIMIT = 1.0472
SPEED_FRACTION = 0.8
DURATION_S = 3.0
SIGNS = (1.0, 1.0, -1.0, 1.0, 1.0, 1.0)
JOINTS = [f"joint_{i}" for i in range(1, 7)]


def trajectory() -> JointTrajectory:
    """Return q(t) = s·A·(1 − cos(2πt/T))/2 per joint, whose peak speed is 80 % of the limit."""
    amplitude = SPEED_FRACTION * VELOCITY_LIMIT * DURATION_S / math.pi
    w = 2.0 * math.pi / DURATION_S
    points = []
    steps = 30
    for k in range(1, steps + 1):
        t = DURATION_S * k / steps
        points.append(TrajectoryPoint(
            [s * amplitude * (1.0 - math.cos(w * t)) / 2.0 for s in SIGNS],
            [s * amplitude * w * math.sin(w * t) / 2.0 for s in SIGNS],
            [s * amplitude * w * w * math.cos(w * t) / 2.0 for s in SIGNS],
            [], t))
    return JointTrajectory(JOINTS, points)


def main() -> None:
    share = get_package_share_directory
    urdf = process_xacro(share("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
                         {"ar_model": "mk3", "namespace": "/left",
                          "simulation_controllers": "controllers.yaml"})
    world = World.from_file(share("annin_ar4_gazebo") / "worlds" / "empty.world", environ={})
    world.spawn_urdf("/left_arm", urdf, Pose((-0.5, 0.0, 0.0)))
    config = share("annin_ar4_driver") / "config" / "controllers.yaml"
    cm_params = read_parameter_file(config, "/left/controller_manager")
    for name in ("joint_trajectory_controller", "joint_state_broadcaster"):
        cm_params[f"{name}.params_file"] = [str(config)]
    cm = ControllerManager(urdf, parameters=cm_params, namespace="/left",
                           hardware=sim_hardware(world, parse_joint_limits(urdf), "left_arm/"))
    for name in ("joint_state_broadcaster", "joint_trajectory_controller"):
        cm.load_controller(name)
        cm.configure_controller(name)
    assert cm.switch_controllers(["joint_state_broadcaster", "joint_trajectory_controller"],
                                 [], STRICT).ok
    world.add_hook(HookStage.BEFORE_STEP, ControlLoop(cm.cycle, cm.update_rate), "control")
    jtc = cm.get("joint_trajectory_controller").controller
    assert isinstance(jtc, JointTrajectoryController)
    world.step(200)
    handle = TrajectoryGoalHandle(TrajectoryGoal(trajectory()))
    why = jtc.check_goal(TrajectoryGoal(trajectory()))
    assert why is None, why
    jtc.accept_goal(handle)
    errors: list[float] = []
    started = time.perf_counter()
    last_stamp = -1.0
    while handle.is_active and world.time_s < 10.0:
        world.step(1)
        sample = jtc.state_sample
        if sample is not None and sample.stamp_s != last_stamp and not jtc.is_holding:
            last_stamp = sample.stamp_s
            errors.extend(sample.error.positions)
    wall_s = time.perf_counter() - started
    rms = math.sqrt(sum(e * e for e in errors) / len(errors)) if errors else math.nan
    print(json.dumps({
        "bench": "tracking",
        "rms_rad": round(rms, 6),
        "max_rad": round(max((abs(e) for e in errors), default=math.nan), 6),
        "goal_max_rad": 0.005,
        "samples": len(errors) // 6,
        "result": handle.status.name.lower(),
        "sim_s": round(world.time_s, 3),
        "wall_s": round(wall_s, 3),
    }))


if __name__ == "__main__":
    main()
