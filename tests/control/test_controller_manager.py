import textwrap
import threading
import time

import pytest

from ar4sim.control.controller_manager import BEST_EFFORT, STRICT, ControllerManager
from ar4sim.control.controller_types import BUILTIN_TYPES, ControllerTypes
from ar4sim.control.errors import ControlError, ParameterError
from ar4sim.control.lifecycle import LifecycleState
from ar4sim.control.wall_clock_driver import WallClockDriver

from .ar4_urdf import ARM_JOINTS, ar4_urdf
from .rig import JTC, jtc_params

FAULTY = "test/Faulty"
TYPES = ControllerTypes({**BUILTIN_TYPES, FAULTY: f"{__name__.rsplit('.', 1)[0]}.faulty:"
                                                  "FaultyController"})


def manager(controllers, rate=100, urdf=None, **params):
    cm_params = {"update_rate": rate, **params}
    cm_params.update({f"{n}.type": t for n, (t, _) in controllers.items()})
    return ControllerManager(urdf or ar4_urdf(), parameters=cm_params,
                             controller_parameters={n: p for n, (_, p) in controllers.items()},
                             controller_types=TYPES)


def up(cm, *names):
    for n in names:
        cm.load_controller(n)
        cm.configure_controller(n)
    res = cm.switch_controllers(list(names), [], STRICT)
    assert res.ok, res.message


def test_update_rate_comes_from_parameters_and_is_checked():
    assert manager({}, rate=60).period_s == pytest.approx(1 / 60)
    with pytest.raises(ParameterError, match="integer > 0"):
        manager({}, rate=0)
    assert ControllerManager(ar4_urdf()).update_rate == 100


def test_load_needs_type_and_unique_name_and_known_type():
    cm = manager({"jtc": (JTC, jtc_params())})
    with pytest.raises(ControlError, match="The 'type' param was not defined for 'nothing'"):
        cm.load_controller("nothing")
    with pytest.raises(ControlError, match="available types: .*joint_state_broadcaster"):
        cm.load_controller("x", "no_such/Type")
    record = cm.load_controller("jtc")
    assert record.state is LifecycleState.UNCONFIGURED
    with pytest.raises(ControlError, match="already loaded"):
        cm.load_controller("jtc")


def test_lifecycle_configure_switch_unload():
    cm = manager({"jtc": (JTC, jtc_params())})
    cm.load_controller("jtc")
    assert cm.required_interfaces(cm.get("jtc")) == ([], [])
    cm.configure_controller("jtc")
    assert cm.get("jtc").state is LifecycleState.INACTIVE
    commands, states = cm.required_interfaces(cm.get("jtc"))
    assert commands[0] == "joint_1/position" and len(commands) == 12 and len(states) == 12
    assert cm.switch_controllers(["jtc"], [], STRICT).ok
    assert cm.get("jtc").claimed == commands
    with pytest.raises(ControlError, match="only an unconfigured or inactive"):
        cm.configure_controller("jtc")
    with pytest.raises(ControlError, match="deactivate it before unloading"):
        cm.unload_controller("jtc")
    assert cm.switch_controllers([], ["jtc"], STRICT).ok
    assert not cm.resource_manager.is_claimed("joint_1/position")
    cm.configure_controller("jtc")  # re-configure from inactive
    cm.unload_controller("jtc")
    assert cm.controllers() == []


def test_strict_switch_fails_whole_request_best_effort_drops_offenders():
    cm = manager({"a": (JTC, jtc_params()), "b": (JTC, jtc_params()),
                  "jsb": ("joint_state_broadcaster/JointStateBroadcaster", {})})
    for n in ("a", "b", "jsb"):
        cm.load_controller(n)
        cm.configure_controller(n)
    up_a = cm.switch_controllers(["a"], [], STRICT)
    assert up_a.ok
    res = cm.switch_controllers(["jsb", "b"], [], STRICT)
    assert not res.ok and "already claimed" in res.message
    assert cm.get("jsb").state is LifecycleState.INACTIVE  # nothing switched
    res = cm.switch_controllers(["jsb", "b", "ghost"], [], BEST_EFFORT)
    assert res.ok
    assert "ghost" in res.message and "already claimed" in res.message
    assert cm.get("jsb").state is LifecycleState.ACTIVE
    assert cm.get("b").state is LifecycleState.INACTIVE
    assert not cm.switch_controllers(["ghost"], [], BEST_EFFORT).ok
    assert cm.switch_controllers([], [], STRICT).ok
    # swapping owners in one request is atomic and allowed
    assert cm.switch_controllers(["b"], ["a"], STRICT).ok
    assert cm.get("b").state is LifecycleState.ACTIVE and cm.get("a").state.label == "inactive"


def test_unconfigured_controller_cannot_be_activated():
    cm = manager({"a": (JTC, jtc_params())})
    cm.load_controller("a")
    res = cm.switch_controllers(["a"], [], STRICT)
    assert not res.ok and "configure it first" in res.message


def test_a_failing_controller_is_deactivated_and_the_others_run_on():
    for mode in ("error", "raise"):
        cm = manager({"bad": (FAULTY, {"mode": mode, "joint": "joint_6"}),
                      "jtc": (JTC, jtc_params(joints=ARM_JOINTS[:5]))})
        failures = []
        cm.on_failure = failures.append
        up(cm, "bad", "jtc")
        for k in range(5):
            status = cm.cycle(k * 0.01, 0.01)
            if k == 2:
                assert status.failed_controllers == ("bad",)
        assert cm.get("bad").state is LifecycleState.INACTIVE
        assert not cm.resource_manager.is_claimed("joint_6/position")
        assert cm.get("jtc").state is LifecycleState.ACTIVE
        assert failures and failures[0].name == "bad"
        assert ("boom" in failures[0].reason) == (mode == "raise")


def test_slower_controller_runs_on_matching_ticks_with_real_period():
    cm = manager({"slow": (FAULTY, {"update_rate": 25, "after": 1000})}, rate=100)
    up(cm, "slow")
    for k in range(20):
        cm.cycle(k * 0.01, 0.01)
    ctrl = cm.get("slow").controller
    assert ctrl.updates == 5
    assert ctrl.periods[1:] == pytest.approx([0.04] * 4)


def test_advance_runs_cycles_at_the_update_rate_from_a_faster_clock():
    cm = manager({}, rate=50)
    ran = [cm.advance(k * 0.001) for k in range(1000)]
    assert sum(r is not None for r in ran) == 50


def test_params_file_and_tf_prefix_placeholders(tmp_path):
    yaml_text = textwrap.dedent("""\
        /**/jtc:
          ros__parameters:
            joints: ["$(var tf_prefix)joint_1", "$(var tf_prefix)joint_2"]
            command_interfaces: [position]
            state_interfaces: [position]
        other:
          ros__parameters:
            joints: [nope]
        """)
    path = tmp_path / "controllers.yaml"
    path.write_text(yaml_text)
    cm = ControllerManager(ar4_urdf(prefix="left/"), namespace="/left",
                           parameters={"jtc.type": JTC, "jtc.params_file": [str(path)]})
    up(cm, "jtc")
    assert cm.get("jtc").controller.joints == ["left/joint_1", "left/joint_2"]


def test_hardware_initial_state_keeps_a_component_inactive():
    cm = manager({"g": ("position_controllers/GripperActionController",
                        {"joint": "gripper_jaw1_joint"})},
                 **{"hardware_components_initial_state.inactive": ["ar_gripper"]})
    cm.load_controller("g")
    cm.configure_controller("g")
    res = cm.switch_controllers(["g"], [], STRICT)
    assert not res.ok and "not available" in res.message


def test_activate_asap_waits_for_the_loop_and_times_out_without_one():
    cm = manager({"jtc": (JTC, jtc_params())})
    cm.load_controller("jtc")
    cm.configure_controller("jtc")
    started = time.monotonic()
    res = cm.switch_controllers(["jtc"], [], STRICT, activate_asap=True, timeout_s=0.2)
    assert not res.ok and "timed out" in res.message
    assert 0.15 < time.monotonic() - started < 2.0
    driver = WallClockDriver(cm)
    driver.start()
    try:
        res = cm.switch_controllers(["jtc"], [], STRICT, activate_asap=True, timeout_s=2.0)
        assert res.ok, res.message
        assert cm.get("jtc").state is LifecycleState.ACTIVE
        count = cm.cycles
        time.sleep(0.1)
        assert cm.cycles > count
    finally:
        driver.stop()
    assert threading.active_count() >= 1


def test_hardware_failure_takes_down_its_controllers():
    cm = manager({"jtc": (JTC, jtc_params())})
    up(cm, "jtc")
    record = cm.resource_manager.components()[0]

    def broken_read(time_s, period_s):
        raise OSError("serial port gone")

    record.component.read = broken_read  # type: ignore[method-assign]
    status = cm.cycle(0.0, 0.01)
    assert status.failed_hardware == ("mk1",)
    assert "jtc" in status.failed_controllers
    assert cm.get("jtc").state is LifecycleState.INACTIVE
    assert "serial port gone" in record.last_error


def test_fallback_controllers_take_over_from_a_failed_one():
    cm = manager({"bad": (FAULTY, {"mode": "error", "joint": "joint_1"}),
                  "safe": (FAULTY, {"mode": "ok", "joint": "joint_1", "after": 1000})},
                 **{"bad.fallback_controllers": ["safe"]})
    up(cm, "bad")
    cm.load_controller("safe")
    cm.configure_controller("safe")
    for k in range(5):
        cm.cycle(k * 0.01, 0.01)
    assert cm.get("bad").state is LifecycleState.INACTIVE
    assert cm.get("safe").state is LifecycleState.ACTIVE
    assert cm.get("safe").claimed == ["joint_1/position"]


def test_set_hardware_component_state_walks_the_lifecycle():
    cm = manager({"jtc": (JTC, jtc_params())})
    up(cm, "jtc")
    rm = cm.resource_manager
    assert rm.set_component_state("ar_gripper", LifecycleState.UNCONFIGURED) is (
        LifecycleState.UNCONFIGURED)
    assert "gripper_jaw1_joint/position" not in rm.available_state_interfaces()
    assert rm.set_component_state("ar_gripper", LifecycleState.ACTIVE) is LifecycleState.ACTIVE
    with pytest.raises(ControlError, match="components: mk1, ar_gripper"):
        rm.set_component_state("nope", LifecycleState.ACTIVE)
