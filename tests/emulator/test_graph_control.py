"""The emulator's controls on the graph: the e-stop service, the fault topic, its joint states."""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Iterator
from typing import Any

import pytest

from ar4sim.emulator import Emulator, EmulatorOptions
from ar4sim.emulator.control import NODE_NAME, GraphControl
from ar4sim.graph import Context, Node, SingleThreadedExecutor


@pytest.fixture(scope="module")
def on_graph() -> Iterator[tuple[Emulator, Node, list[str]]]:
    said: list[str] = []
    emu = Emulator(EmulatorOptions(gripper=True), log=said.append).start()
    ctx = Context()
    control = GraphControl(ctx, emu, said.append)
    user = Node(ctx, "emulator_test_user", start_parameter_services=False)
    yield emu, user, said
    user.destroy_node()
    control.close()
    ctx.close()
    emu.close()


def _spin_until(node: Node, done: Any, timeout_s: float = 10.0) -> None:
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + timeout_s
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_s=0.05)
    executor.remove_node(node)


def test_estop_service_presses_and_releases(on_graph: tuple[Emulator, Node, list[str]]) -> None:
    emu, user, _ = on_graph
    client = user.create_client("std_srvs/srv/SetBool", f"/{NODE_NAME}/estop")
    assert client.wait_for_service(timeout_s=10.0)
    store = user.context.store
    pressed = client.call(store.new("std_srvs/srv/SetBool_Request", data=True))
    assert pressed.success and emu.estop_held and emu.estop_latched
    assert pressed.message == "e-stop pressed and held"
    released = client.call(store.new("std_srvs/srv/SetBool_Request", data=False))
    assert released.success and not emu.estop_held and emu.estop_latched


def test_fault_topic_and_joint_states(on_graph: tuple[Emulator, Node, list[str]]) -> None:
    emu, user, said = on_graph
    states: list[Any] = []
    got = threading.Event()

    def keep(message: Any) -> None:
        states.append(message)
        got.set()

    user.create_subscription("sensor_msgs/msg/JointState", f"/{NODE_NAME}/joint_states", keep, 10)
    _spin_until(user, got.is_set)
    assert states, "no joint state from the emulator"
    state = states[-1]
    assert list(state.name)[:6] == [f"joint_{i}" for i in range(1, 7)]
    # Parked at rest: the URDF pose is within a fraction of a degree of zero (spec §2.2).
    assert all(abs(p) < math.radians(0.7) for p in list(state.position)[:6])
    assert list(state.position)[6] == pytest.approx(30 / 35 * 0.014)
    publisher = user.create_publisher("std_msgs/msg/String", f"/{NODE_NAME}/fault", 10)
    store = user.context.store
    deadline = time.monotonic() + 10.0
    while "fault nano:stall" not in said and time.monotonic() < deadline:
        publisher.publish(store.new("std_msgs/msg/String", data="nano:stall"))
        time.sleep(0.2)
    assert "fault nano:stall" in said
    publisher.publish(store.new("std_msgs/msg/String", data="bogus"))
    deadline = time.monotonic() + 5.0
    while not any("unknown fault 'bogus'" in s for s in said) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert any("unknown fault 'bogus'" in s for s in said)
