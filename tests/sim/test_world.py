"""The World steps, pauses, resets, paces and spawns while keeping what is already moving."""

from __future__ import annotations

import threading
import time

import mujoco
import numpy as np
import pytest

from ar4sim.sim.errors import SimError, SpawnError
from ar4sim.sim.pacing import Pacer, real_time_factor_from_env
from ar4sim.sim.pose import Pose
from ar4sim.sim.world import HookStage, World

BALL = """<model name="ball"><pose>0 0 5 0 0 0</pose><link name="l">
<inertial><mass>1</mass><inertia><ixx>0.01</ixx><iyy>0.01</iyy><izz>0.01</izz></inertia></inertial>
<collision name="c"><geometry><sphere><radius>0.1</radius></sphere></geometry></collision>
</link></model>"""


def _world_text(rtf: str = "1.0", body: str = BALL, gravity: str = "0 0 -9.8") -> str:
    return (
        "<sdf version='1.6'><world name='test'><physics name='1ms'>"
        f"<max_step_size>0.001</max_step_size><real_time_factor>{rtf}</real_time_factor>"
        f"</physics><gravity>{gravity}</gravity>{body}</world></sdf>"
    )


def test_clock_counts_whole_steps_and_the_ball_falls() -> None:
    world = World.from_sdf_text(_world_text(), environ={})
    assert world.time_ns == 0
    status = world.step(1000)
    assert status.ok and status.steps == 1000
    assert world.time_ns == 1_000_000_000 == status.time_ns
    z = world.model_pose("ball").position[2]
    # Free fall for 1 s from 5 m: about 5 - 9.8/2 m (semi-implicit Euler at 1 ms).
    assert z == pytest.approx(5 - 4.9, abs=0.01)


def test_hooks_run_in_fixed_order_around_the_physics_step() -> None:
    world = World.from_sdf_text(_world_text(), environ={})
    seen: list[tuple[str, int]] = []
    world.add_hook(HookStage.BEFORE_STEP, lambda w: seen.append(("before-a", w.time_ns)), "a")
    world.add_hook(HookStage.AFTER_STEP, lambda w: seen.append(("after-c", w.time_ns)), "c")
    world.add_hook(HookStage.BEFORE_STEP, lambda w: seen.append(("before-b", w.time_ns)), "b")
    assert world.hooks(HookStage.BEFORE_STEP) == ["a", "b"]
    world.step(2)
    assert seen == [
        ("before-a", 0), ("before-b", 0), ("after-c", 1_000_000),
        ("before-a", 1_000_000), ("before-b", 1_000_000), ("after-c", 2_000_000),
    ]


def test_a_failing_hook_is_removed_and_reported_not_raised() -> None:
    world = World.from_sdf_text(_world_text(), environ={})
    calls: list[int] = []

    def broken(w: World) -> None:
        raise RuntimeError("boom")

    world.add_hook(HookStage.BEFORE_STEP, broken, "broken")
    world.add_hook(HookStage.AFTER_STEP, lambda w: calls.append(w.time_ns), "fine")
    status = world.step(3)
    assert not status.ok
    assert status.errors == ("before_step hook 'broken' raised RuntimeError: boom; it was removed",)
    assert world.hooks(HookStage.BEFORE_STEP) == []
    assert calls == [1_000_000, 2_000_000, 3_000_000]


def test_pause_holds_run_and_explicit_steps_still_step() -> None:
    world = World.from_sdf_text(_world_text(rtf="0"), environ={})
    world.pause()
    stop = threading.Event()
    runner = threading.Thread(target=world.run, args=(stop,))
    runner.start()
    time.sleep(0.1)
    assert world.time_ns == 0
    world.step(5)
    assert world.time_ns == 5_000_000
    world.unpause()
    deadline = time.monotonic() + 5
    while world.time_ns < 100_000_000 and time.monotonic() < deadline:
        time.sleep(0.01)
    stop.set()
    runner.join(timeout=5)
    assert not runner.is_alive()
    assert world.time_ns >= 100_000_000


def test_reset_puts_state_and_clock_back_and_runs_reset_hooks() -> None:
    world = World.from_sdf_text(_world_text(), environ={})
    resets: list[int] = []
    world.add_hook(HookStage.RESET, lambda w: resets.append(w.time_ns), "r")
    world.step(500)
    assert world.model_pose("ball").position[2] < 4.9
    world.reset()
    assert world.time_ns == 0
    assert world.model_pose("ball").position[2] == pytest.approx(5.0)
    assert resets == [0]


def test_run_paces_to_the_real_time_factor() -> None:
    world = World.from_sdf_text(_world_text(rtf="0.5", body="", gravity="0 0 0"), environ={})
    stop = threading.Event()
    runner = threading.Thread(target=world.run, args=(stop,))
    start = time.monotonic()
    runner.start()
    time.sleep(0.4)
    stop.set()
    runner.join(timeout=5)
    wall = time.monotonic() - start
    # At half real time, 0.4 s of wall time hold about 0.2 s of sim time, never much more.
    assert 0.05 <= world.time_s <= 0.5 * wall + 0.02


def test_rtf_from_environment_overrides_the_world_file() -> None:
    world = World.from_sdf_text(_world_text(rtf="1.0"), environ={"AR4SIM_RTF": "0"})
    assert world.real_time_factor == 0.0
    world.set_real_time_factor(3.0)
    assert world.real_time_factor == 3.0
    assert real_time_factor_from_env({}) is None
    for bad in ("fast", "-1", "nan"):
        with pytest.raises(SimError, match="AR4SIM_RTF="):
            real_time_factor_from_env({"AR4SIM_RTF": bad})
    with pytest.raises(SimError, match=">= 0"):
        world.set_real_time_factor(-2.0)


def test_pacer_sleeps_until_sim_time_is_due() -> None:
    now = [100.0]
    slept: list[float] = []

    def sleep(s: float) -> None:
        slept.append(s)
        now[0] += s

    pacer = Pacer(2.0, clock=lambda: now[0], sleep=sleep)
    pacer.wait(0.0)  # anchors
    pacer.wait(1.0)  # 1 s of sim time at factor 2 is due 0.5 s later
    assert slept == [pytest.approx(0.5)]
    now[0] += 10.0  # far behind: no sprint to catch up, pacing starts over
    assert pacer.wait(1.001) == 0.0
    pacer.wait(1.201)
    assert slept[-1] == pytest.approx(0.1)


def test_spawn_keeps_the_state_of_what_is_already_there() -> None:
    world = World.from_sdf_text(_world_text(), environ={})
    world.step(300)
    qpos_before = world.data.qpos.copy()
    qvel_before = world.data.qvel.copy()
    generation = world.generation
    info = world.spawn_sdf("ball2", BALL, Pose((1.0, 0.0, 2.0)))
    assert info.name == "ball2"
    assert world.generation == generation + 1
    assert world.time_ns == 300_000_000
    np.testing.assert_array_equal(world.data.qpos[:7], qpos_before)
    np.testing.assert_array_equal(world.data.qvel[:6], qvel_before)
    np.testing.assert_allclose(world.model_pose("ball2").position, [1, 0, 2])
    assert [m.name for m in world.models] == ["ball", "ball2"]
    with pytest.raises(SpawnError, match="already in world 'test'"):
        world.spawn_sdf("ball2", BALL, Pose())


def test_failed_spawn_leaves_the_world_usable() -> None:
    world = World.from_sdf_text(_world_text(), environ={})
    broken = ("<model name='m'><link name='l'><collision name='c'><geometry><mesh>"
              "<uri>absent.stl</uri></mesh></geometry></collision></link></model>")
    with pytest.raises(SpawnError, match="cannot spawn 'm'"):
        world.spawn_sdf("m", broken, Pose())
    world.spawn_sdf("ok", BALL, Pose((0.0, 1.0, 1.0)))
    assert world.step(10).ok
    assert [m.name for m in world.models] == ["ball", "ok"]
    assert mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, "m::l") == -1


def test_unknown_model_names_the_ones_there_are() -> None:
    world = World.from_sdf_text(_world_text(), environ={})
    with pytest.raises(SimError, match="no model 'nope' in world 'test'; models: ball"):
        world.model_pose("nope")


def test_control_loop_runs_at_its_rate_in_sim_time() -> None:
    from ar4sim.sim.control_loop import ControlLoop

    world = World.from_sdf_text(_world_text(body="", gravity="0 0 0"), environ={})
    calls: list[tuple[float, float]] = []
    loop = ControlLoop(lambda t, p: calls.append((t, p)), 60.0)
    world.add_hook(HookStage.BEFORE_STEP, loop, "cm")
    world.step(1000)
    # 60 cycles in one simulated second: at 0, then the first step at or after each k/60 s.
    assert loop.cycles == len(calls) == 60
    assert calls[0] == (0.0, 0.0)
    assert calls[1] == (pytest.approx(0.017), pytest.approx(0.017))
    assert calls[-1][0] == pytest.approx(0.984)
    periods = [p for _, p in calls[1:]]
    assert min(periods) == pytest.approx(0.016) and max(periods) == pytest.approx(0.017)
    world.step(10_000)
    assert loop.cycles == 660  # no drift over 11 s
    loop.reset()
    world.reset()
    world.step(1)
    assert loop.cycles == 1 and calls[-1] == (0.0, 0.0)
    with pytest.raises(SimError, match="update_rate must be > 0 Hz"):
        ControlLoop(lambda t, p: None, 0.0)


def test_removing_a_model_keeps_the_others_moving() -> None:
    world = World.from_sdf_text(_world_text(), environ={})
    world.spawn_sdf("ball2", BALL, Pose((1.0, 0.0, 5.0)))
    world.step(200)
    kept = world.data.qpos[7:].copy()
    world.remove_model("ball")
    assert [m.name for m in world.models] == ["ball2"]
    np.testing.assert_array_equal(world.data.qpos, kept)
    assert world.step(10).ok
    with pytest.raises(SimError, match="no model 'ball'"):
        world.remove_model("ball")


def test_set_model_pose_moves_free_and_fixed_models() -> None:
    post = ("<model name='post'><static>true</static><link name='l'><collision name='c'>"
            "<geometry><box><size>0.1 0.1 1</size></box></geometry></collision></link></model>")
    world = World.from_sdf_text(_world_text(body=BALL + post, gravity="0 0 0"), environ={})
    world.step(10)
    target = Pose.from_xyz_rpy(1.0, 2.0, 3.0, 0.0, 0.0, 0.5)
    world.set_model_pose("ball", target)
    assert world.model_pose("ball").position == pytest.approx((1.0, 2.0, 3.0))
    assert world.model_pose("ball").quaternion == pytest.approx(target.quaternion)
    assert world.time_ns == 10_000_000
    generation = world.generation
    world.set_model_pose("post", Pose((0.0, -1.0, 0.5)))
    assert world.generation == generation + 1
    assert world.model_pose("post").position == pytest.approx((0.0, -1.0, 0.5))
    assert world.model_pose("ball").position == pytest.approx((1.0, 2.0, 3.0))


def test_hooks_that_say_when_they_are_due_let_the_world_step_in_runs() -> None:
    # Steps go in runs up to the earliest due time; each hook still sees the time it asked for.
    stepped = World.from_sdf_text(_world_text(), environ={})
    seen: list[tuple[str, int]] = []
    due = {"before": 10_000_000, "after": 25_000_000}

    def before(w: World) -> None:
        if w.time_ns >= due["before"]:
            seen.append(("before", w.time_ns))
            due["before"] += 10_000_000

    def after(w: World) -> None:
        if w.time_ns >= due["after"]:
            seen.append(("after", w.time_ns))
            due["after"] += 25_000_000

    stepped.add_hook(HookStage.BEFORE_STEP, before, "b", next_due_ns=lambda: due["before"])
    stepped.add_hook(HookStage.AFTER_STEP, after, "a", next_due_ns=lambda: due["after"])
    calls = []
    stepped.add_hook(HookStage.AFTER_STEP, lambda w: calls.append(w.time_ns), "count",
                     next_due_ns=lambda: 10**18)
    status = stepped.step(60)
    assert status.ok and status.steps == 60 and stepped.time_ns == 60_000_000
    assert seen == [("before", 10_000_000), ("before", 20_000_000), ("after", 25_000_000),
                    ("before", 30_000_000), ("before", 40_000_000), ("after", 50_000_000),
                    ("before", 50_000_000)]
    # Hooks ran at the ends of 7 runs, not around each of the 60 steps.
    assert calls == [10_000_000, 20_000_000, 25_000_000, 30_000_000, 40_000_000, 50_000_000,
                     60_000_000]
    # The physics is the same as one step at a time.
    single = World.from_sdf_text(_world_text(), environ={})
    for _ in range(60):
        single.step(1)
    assert np.array_equal(single.data.qpos, stepped.data.qpos)
    assert np.array_equal(single.data.qvel, stepped.data.qvel)


def test_one_hook_without_a_due_time_keeps_every_step_single() -> None:
    world = World.from_sdf_text(_world_text(), environ={})
    times: list[int] = []
    world.add_hook(HookStage.BEFORE_STEP, lambda w: None, "due", next_due_ns=lambda: 10**18)
    world.add_hook(HookStage.AFTER_STEP, lambda w: times.append(w.time_ns), "every step")
    world.step(5)
    assert times == [1_000_000, 2_000_000, 3_000_000, 4_000_000, 5_000_000]
