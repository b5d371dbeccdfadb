"""One arm, as upstream's two terminals have it: annin_ar4_gazebo's gazebo.launch.py, a post spawned
into the world, then annin_ar4_moveit_config's moveit.launch.py. The move_group plans in the
root namespace, and the post of the world is an obstacle of its planning scene."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from .rig import System, graph_env

pytestmark = pytest.mark.timeout(180)

READY_LINE = "You can start planning now!"
# A static post in front of the arm (an AR4 faces −y), its foot at the spawn pose.
POST = """<sdf version="1.6"><model name="post"><static>true</static><link name="link">
<collision name="c"><pose>0 0 0.3 0 0 0</pose><geometry><box><size>0.1 0.1 0.6</size></box>
</geometry></collision>
<visual name="v"><pose>0 0 0.3 0 0 0</pose><geometry><box><size>0.1 0.1 0.6</size></box>
</geometry></visual></link></model></sdf>"""
# The wrist low in front of the arm: inside the post.
INTO_THE_POST = ["0", "1.2", "-0.6", "0", "0", "0"]


@pytest.fixture(scope="module")
def one_arm() -> Iterator[tuple[System, System]]:
    world = System(["annin_ar4_gazebo", "gazebo.launch.py"], graph_env())
    moveit = System(["annin_ar4_moveit_config", "moveit.launch.py", "use_sim_time:=True"],
                    world.env)
    try:
        world.start()
        world.wait_for_line("Activated controller 'gripper_controller'", 60.0)
        world.cli("run", "ros_gz_sim", "create", "-name", "post", "-string", POST,
                  "-y", "-0.56").ok()
        moveit.start()
        moveit.wait_for_line(READY_LINE, 60.0)
        yield world, moveit
    finally:
        moveit.close()
        world.close()


def test_a_named_goal_is_planned_and_executed_in_the_root_namespace(
    one_arm: tuple[System, System],
) -> None:
    world, _moveit = one_arm
    done = world.cli("moveit", "go", "/", "--named", "upright", timeout_s=60.0).ok()
    assert "go: SUCCESS" in done.stdout, done.explain()
    state = world.echo_once("/joint_states")
    positions = dict(zip(state["name"], state["position"], strict=True))
    # The SRDF's upright state.
    assert positions["joint_2"] == pytest.approx(-0.087, abs=0.01)
    assert positions["joint_3"] == pytest.approx(-1.4, abs=0.01)


def test_the_worlds_post_is_in_the_planning_scene_and_a_goal_inside_it_is_refused(
    one_arm: tuple[System, System],
) -> None:
    world, moveit = one_arm
    scene = world.cli("service", "call", "/get_planning_scene",
                      "moveit_msgs/srv/GetPlanningScene",
                      "{components: {components: 8}}").ok()
    assert "post::link" in scene.stdout, scene.explain()
    before = world.echo_once("/joint_states")["position"]
    refused = world.cli("moveit", "go", "/", "--joints", *INTO_THE_POST, timeout_s=60.0)
    # Several attempts failing answer FAILURE (as upstream); move_group's log says why.
    assert refused.returncode != 0 and "go: FAILURE" in refused.stdout, refused.explain()
    line = moveit.wait_for_line("planning failed", 10.0)
    assert "post::link" in line, moveit.output()
    after = world.echo_once("/joint_states")["position"]
    assert after == pytest.approx(before, abs=1e-3)
