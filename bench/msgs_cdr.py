"""CDR speed on the cross-process hot path: JointState and a trajectory goal, per message."""

from __future__ import annotations

import json
import time
from collections.abc import Callable

from ar4sim.msgs import default_store, fill_message


def per_call_us(call: Callable[[], object], seconds: float = 0.3) -> float:
    """Return the best mean time of one call in microseconds over a few timed batches."""
    best = float("inf")
    batch = 1000
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(batch):
            call()
        elapsed = time.perf_counter() - start
        best = min(best, elapsed / batch * 1e6)
        if elapsed < seconds / 5:
            batch *= 2
    return best


def main() -> None:
    started = time.perf_counter()
    store = default_store()
    build_s = time.perf_counter() - started

    js_name = "sensor_msgs/msg/JointState"
    joints = [f"joint_{i}" for i in range(1, 9)]
    js = store.new(js_name, name=joints, position=[0.1] * 8, velocity=[0.2] * 8, effort=[0.0] * 8)
    js_raw = store.serialize(js, js_name)

    goal_name = "control_msgs/action/FollowJointTrajectory_Goal"
    points = [
        {"positions": [0.01 * i] * 6, "velocities": [0.0] * 6, "time_from_start": {"sec": i}}
        for i in range(100)
    ]
    goal = fill_message(
        store, goal_name, {"trajectory": {"joint_names": joints[:6], "points": points}}
    )
    goal_raw = store.serialize(goal, goal_name)

    result = {
        "bench": "msgs_cdr",
        "store_build_s": round(build_s, 4),
        "joint_state_8_serialize_us": round(per_call_us(lambda: store.serialize(js, js_name)), 2),
        "joint_state_8_deserialize_us": round(
            per_call_us(lambda: store.deserialize(js_raw, js_name)), 2
        ),
        "joint_state_8_round_trip_us": round(
            per_call_us(lambda: store.deserialize(store.serialize(js, js_name), js_name)), 2
        ),
        "trajectory_goal_100_points_bytes": len(goal_raw),
        "trajectory_goal_100_points_round_trip_us": round(
            per_call_us(lambda: store.deserialize(store.serialize(goal, goal_name), goal_name)), 2
        ),
        "joint_state_8_round_trip_goal_us": 100.0,
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
