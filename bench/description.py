"""Time the robot description path: xacro, two arms to a compiled MuJoCo model, a live add.

Prints one JSON line; each figure is the median of several runs, in seconds. Goal:
build_two_arm_s <= 0.5.
"""

from __future__ import annotations

import json
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

import mujoco

from ar4sim.description.mjspec import attach_robot
from ar4sim.description.running import add_robot_to_running
from ar4sim.description.xacro import process_xacro, run_xacro
from ar4sim.packages.index import get_package_share_directory

RUNS = 7


@dataclass(frozen=True)
class At:
    """A pose: position (m) and quaternion (w x y z)."""

    position: tuple[float, float, float]
    quaternion: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)


def median_s(call: Callable[[], object], runs: int = RUNS) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    description = get_package_share_directory("annin_ar4_description")
    urdf_file = description / "urdf" / "ar_gazebo.urdf.xacro"
    srdf_file = get_package_share_directory("annin_ar4_moveit_config") / "srdf" / "ar.srdf.xacro"
    args = {"ar_model": "mk3", "namespace": "/left", "simulation_controllers": "/tmp/c.yaml"}
    xacro_s = median_s(lambda: run_xacro(urdf_file, args))
    xacro_in_process_s = median_s(lambda: process_xacro(urdf_file, args))
    left = process_xacro(urdf_file, args)
    right = process_xacro(urdf_file, args | {"namespace": "/right"})
    srdf = process_xacro(srdf_file, {"name": "mk3"})

    def build_two() -> tuple[mujoco.MjSpec, mujoco.MjModel, mujoco.MjData]:
        spec = mujoco.MjSpec()
        spec.option.timestep = 0.001
        attach_robot(spec, left, "left/", At((-0.5, 0.0, 0.0)), srdf)
        attach_robot(spec, right, "right/", At((0.5, 0.0, 0.0)), srdf)
        model = spec.compile()
        return spec, model, mujoco.MjData(model)

    build_two_arm_s = median_s(build_two)

    def add_third() -> None:
        spec, model, data = build_two()
        mujoco.mj_step(model, data, nstep=10)
        start = time.perf_counter()
        add_robot_to_running(model, data, spec, left, "third/", At((0.0, 1.0, 0.0)), srdf)
        timings.append(time.perf_counter() - start)

    timings: list[float] = []
    for _ in range(RUNS):
        add_third()
    print(json.dumps({
        "bench": "description",
        "xacro_s": round(xacro_s, 4),
        "xacro_in_process_s": round(xacro_in_process_s, 4),
        "build_two_arm_s": round(build_two_arm_s, 4),
        "build_two_arm_goal_s": 0.5,
        "add_arm_to_running_s": round(statistics.median(timings), 4),
        "runs": RUNS,
    }))


if __name__ == "__main__":
    main()
