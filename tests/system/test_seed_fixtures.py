"""The seed's own launch file and its XML twin, run unmodified from ../shared/fixtures.

Each file gets one running system for its checks. These runs set AR4SIM_RTF=4: every check
here waits on simulated time or on output, never on the wall clock, and the override must carry
through a launch the project did not write. (Unpaced, AR4SIM_RTF=0, the world would take a whole
core and starve the CLI processes that do the checking.)
"""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest

from . import checks
from .rig import SHARED_FIXTURES, System, seed_fixture, start_system

RTF = 4.0


@pytest.fixture(scope="module", params=["gazebo.launch.py", "gazebo.launch.xml"])
def system(request: pytest.FixtureRequest) -> Iterator[System]:
    path = seed_fixture(request.param)
    if path is None:
        pytest.skip(f"the seed's {request.param} is not beside the repository "
                    f"(looked in {SHARED_FIXTURES.resolve()})")
    running = start_system([str(path)], AR4SIM_RTF=str(RTF))
    try:
        yield running
    finally:
        running.close()


def test_joint_states_and_controllers(system: System) -> None:
    checks.run_together(checks.check_joint_states, checks.check_controllers, system=system)


def test_left_trajectory_goal_succeeds_and_right_arm_stays(system: System) -> None:
    checks.check_left_goal(checks.run_left_goal(system))


def test_right_gripper_goal_opens_both_jaws(system: System) -> None:
    checks.check_right_gripper(system)


def test_clock_runs_faster_than_real_time(system: System) -> None:
    first = system.echo_once("/clock")["clock"]
    start = time.monotonic()
    second = system.echo_once("/clock")["clock"]
    wall_s = time.monotonic() - start
    sim_s = (second["sec"] - first["sec"]) + (second["nanosec"] - first["nanosec"]) * 1e-9
    # Between the two reads lie a whole CLI start-up, so the ratio is well above 1 even with a
    # busy machine; at the world file's own factor (1.0) it could not pass.
    assert sim_s > 1.5 * wall_s, f"AR4SIM_RTF={RTF}: {sim_s:.3f} s simulated in {wall_s:.3f} s"
