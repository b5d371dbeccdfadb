"""Collision scaling against the arm's planning scene: free, slowing near a box, halted in one."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from ar4sim.planning.objects import CollisionObject, Shape
from ar4sim.planning.scene import PlanningScene
from ar4sim.servo.collision import CollisionScale
from ar4sim.servo.commands import CommandType, TwistCommand
from ar4sim.servo.loop import ServoLoop
from ar4sim.servo.servo import Servo
from ar4sim.servo.status import ServoStatus
from ar4sim.sim.pose import Pose
from planning.test_kinematics import robot

from .helpers import GROUP, READY, drive, params, servo_robot


@pytest.mark.parametrize("rtf", [1.0, 0.05], ids=["real time", "a slow simulation"])
def test_driving_the_tip_at_a_box_decelerates_and_halts_short_of_it(rtf: float) -> None:
    p = params(check_collisions=True, collision_check_rate=10.0)
    arm = servo_robot()
    tip = arm.tip_pose(READY)[:3, 3]
    scene = PlanningScene(*robot(), GROUP)
    # Servo's loop keeps its wall-time pace: one publish period per cycle. The checks follow
    # that clock (10 Hz: every tenth step), however slowly the node's simulated clock runs.
    clock = itertools.count(0.0, p.publish_period)
    # A wall 5 cm below the tip (base_link is the scene frame here).
    wall = CollisionObject("wall", (Shape.box(0.4, 0.4, 0.02),),
                           Pose((tip[0], tip[1], tip[2] - 0.09)))
    scene.add_object(wall)
    assert scene.is_state_valid(READY.tolist()).valid
    collision = CollisionScale(scene.is_state_valid, arm, p.self_collision_proximity_threshold,
                               p.scene_collision_proximity_threshold, p.collision_check_rate,
                               clock=clock.__next__)
    loop = ServoLoop(Servo(p, arm, collision))
    assert loop.switch_command_type(int(CommandType.TWIST))
    down = np.array([0.0, 0.0, -0.05, 0.0, 0.0, 0.0])
    seen = drive(loop, READY, 150, lambda now: TwistCommand(now, "base_link", down), rtf=rtf)
    statuses = seen.statuses
    assert ServoStatus.DECELERATE_FOR_COLLISION in statuses
    first_slow = statuses.index(ServoStatus.DECELERATE_FOR_COLLISION)
    assert set(statuses[:first_slow]) == {ServoStatus.NO_WARNING}
    # Never into the wall, and (nearly) stopped at the end.
    assert all(scene.is_state_valid(q.tolist()).valid for q in seen.positions)
    tips = np.array([arm.tip_pose(q)[:3, 3] for q in seen.positions])
    assert tips[-1][2] < tip[2] - 0.01  # it did move down first
    assert abs(tips[-1][2] - tips[-2][2]) < 0.1 * 0.05 * p.publish_period


def test_a_state_in_collision_halts() -> None:
    arm = servo_robot()
    tip = arm.tip_pose(READY)[:3, 3]
    scene = PlanningScene(*robot(), GROUP)
    scene.add_object(CollisionObject("block", (Shape.box(0.1, 0.1, 0.1),), Pose(tuple(tip))))
    collision = CollisionScale(scene.is_state_valid, arm, 0.01, 0.02, 10.0)
    assert collision.update(READY, READY + 0.01) == 0.0
