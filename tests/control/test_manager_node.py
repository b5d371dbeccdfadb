"""The controller manager on the graph: services, spawner and `ar4sim control`, end to end."""

import textwrap
import threading
import time

import pytest

from ar4sim.cli.main import main as cli_main
from ar4sim.graph import Context, Node
from ar4sim.nodes.controller_manager import spawner
from ar4sim.nodes.controller_manager.manager_node import ControllerManagerNode
from ar4sim.nodes.registry import RunContext

from .ar4_urdf import ARM_JOINTS, ar4_urdf

JSB = "joint_state_broadcaster/JointStateBroadcaster"
POS = "position_controllers/JointGroupPositionController"


@pytest.fixture
def ctx():
    context = Context()
    yield context
    context.close()


@pytest.fixture
def manager(ctx, tmp_path):
    params = tmp_path / "controllers.yaml"
    params.write_text(textwrap.dedent(f"""\
        /**/controller_manager:
          ros__parameters:
            update_rate: 50
            joint_state_broadcaster:
              type: {JSB}
            arm_position:
              type: {POS}
        /**/arm_position:
          ros__parameters:
            joints: {ARM_JOINTS}
        """))
    cm = ControllerManagerNode(ctx, ar4_urdf(), namespace="/left",
                               cli_args=["--ros-args", "--params-file", str(params)])
    cm.spin_in_background()
    cm.start_wall_clock()
    yield cm
    cm.shutdown()


def spawn(ctx, *argv):
    return spawner.main(RunContext(argv=list(argv), graph=ctx))


def test_spawner_brings_controllers_up_and_cli_lists_them(ctx, manager, capsys):
    assert manager.manager.update_rate == 50
    got = threading.Event()
    seen = {}
    listener = Node(ctx, "listener")

    def on_js(msg):
        seen["names"] = list(msg.name)
        seen["stamp"] = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        seen["received"] = time.time()
        got.set()

    listener.create_subscription("sensor_msgs/msg/JointState", "/left/joint_states", on_js, 10)
    from ar4sim.graph import SingleThreadedExecutor

    ex = SingleThreadedExecutor()
    ex.add_node(listener)
    assert spawn(ctx, "joint_state_broadcaster", "arm_position", "-c", "/left/controller_manager",
                 "--controller-manager-timeout", "5") == 0
    deadline = time.monotonic() + 5
    while not got.is_set() and time.monotonic() < deadline:
        ex.spin_once(0.05)
    assert "joint_1" in seen.get("names", [])
    # On the wall clock the manager's time is ROS time, as ros2_control_node's now(): the
    # stamps are the system clock's, not seconds since the manager started.
    assert abs(seen["received"] - seen["stamp"]) < 5.0
    # the position group is active and claims the arm's position commands
    record = manager.manager.get("arm_position")
    assert record.state.label == "active" and "joint_1/position" in record.claimed
    capsys.readouterr()
    assert cli_main(["control", "list_controllers", "-c", "/left/controller_manager"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["joint_state_broadcaster", JSB, "active"]
    assert lines[1].split() == ["arm_position", POS, "active"]
    assert cli_main(["control", "list_hardware_interfaces", "-c",
                     "/left/controller_manager"]) == 0
    out = capsys.readouterr().out
    assert "\tjoint_1/position [available] [claimed]" in out
    assert "\tjoint_1/velocity [available] [unclaimed]" in out
    # a spawner for a loaded, active controller just skips it
    assert spawn(ctx, "arm_position", "-c", "/left/controller_manager") == 0
    # the CLI switches it off, then unloads it
    assert cli_main(["control", "switch_controllers", "--deactivate", "arm_position",
                     "--strict", "-c", "/left/controller_manager"]) == 0
    assert cli_main(["control", "unload_controller", "arm_position", "-c",
                     "/left/controller_manager"]) == 0
    assert [r.name for r in manager.manager.controllers()] == ["joint_state_broadcaster"]
    listener.destroy_node()


def test_spawner_times_out_on_a_missing_manager(ctx, capsys):
    started = time.monotonic()
    assert spawn(ctx, "jsb", "-c", "/nowhere/controller_manager",
                 "--controller-manager-timeout", "0.5") == 1
    assert time.monotonic() - started < 5


def test_spawner_fails_for_a_controller_without_type(ctx, manager):
    assert spawn(ctx, "no_such_controller", "-c", "/left/controller_manager",
                 "--controller-manager-timeout", "5") == 1
    assert manager.manager.controllers() == []


def test_cli_reports_a_missing_manager(ctx, capsys):
    code = cli_main(["control", "list_controllers", "-c", "/ghost", "--timeout", "0.3"])
    assert code == 1
    assert "controller manager /ghost not found" in capsys.readouterr().err


def test_spawner_inactive_then_group_activation(ctx, manager):
    assert spawn(ctx, "joint_state_broadcaster", "arm_position", "--inactive",
                 "-c", "/left/controller_manager", "--controller-manager-timeout", "5") == 0
    assert [r.state.label for r in manager.manager.controllers()] == ["inactive", "inactive"]
    assert spawn(ctx, "joint_state_broadcaster", "arm_position", "--activate-as-group",
                 "-c", "/left/controller_manager") == 0
    assert [r.state.label for r in manager.manager.controllers()] == ["active", "active"]


def test_spawner_unload_on_kill_removes_what_it_started(ctx, manager):
    run = RunContext(argv=["arm_position", "-u", "-c", "/left/controller_manager",
                           "--controller-manager-timeout", "5"], graph=ctx)
    result = {}
    thread = threading.Thread(target=lambda: result.setdefault("code", spawner.main(run)))
    thread.start()
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline:
        loaded = {r.name: r.state.label for r in manager.manager.controllers()}
        if loaded.get("arm_position") == "active":
            break
        time.sleep(0.02)
    assert loaded.get("arm_position") == "active"
    run.shutdown.set()
    thread.join(10)
    assert result["code"] == 0
    assert manager.manager.controllers() == []


def test_cli_load_and_set_controller_state(ctx, manager, capsys):
    cm = ["-c", "/left/controller_manager"]
    assert cli_main(["control", "load_controller", "arm_position", "--set-state", "inactive",
                     *cm]) == 0
    out = capsys.readouterr().out
    assert "Successfully loaded controller arm_position" in out
    assert "Successfully configured arm_position" in out
    assert cli_main(["control", "set_controller_state", "arm_position", "active", *cm]) == 0
    assert "Successfully activated arm_position" in capsys.readouterr().out
    assert manager.manager.get("arm_position").state.label == "active"
    assert cli_main(["control", "load_controller", "nothing", *cm]) == 1
    assert "Error loading controller nothing" in capsys.readouterr().err
    assert cli_main(["control", "list_controller_types", *cm]) == 0
    types = capsys.readouterr().out
    assert "joint_trajectory_controller/JointTrajectoryController" in types
    assert "controller_interface::ControllerInterface" in types
    assert cli_main(["control", "list_hardware_components", *cm]) == 0
    comps = capsys.readouterr().out
    assert "\tname: mk1" in comps and "\tstate: id=3 label=active" in comps


def test_ros2_control_node_takes_the_description_from_its_topic(ctx):
    from ar4sim.graph import QoSProfile
    from ar4sim.graph.qos import DurabilityPolicy
    from ar4sim.nodes.controller_manager import ros2_control_node

    publisher_node = Node(ctx, "description_publisher", namespace="/solo")
    qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pub = publisher_node.create_publisher("std_msgs/msg/String", "robot_description", qos)
    pub.publish(ctx.store.new("std_msgs/msg/String", data=ar4_urdf(gripper=False)))
    run = RunContext(argv=["--ros-args", "-r", "__ns:=/solo", "-p", "update_rate:=40"],
                     graph=ctx)
    thread = threading.Thread(target=ros2_control_node.main, args=(run,))
    thread.start()
    try:
        assert spawn(ctx, "arm_state", "-c", "/solo/controller_manager",
                     "--controller-manager-timeout", "5") == 1  # no type given for it
        client = publisher_node.create_client(
            "controller_manager_msgs/srv/ListHardwareComponents",
            "/solo/controller_manager/list_hardware_components")
        deadline = time.monotonic() + 5
        names = []
        while time.monotonic() < deadline and not names:
            names = [c.name for c in client.call(client.new_request(), 5.0).component]
            time.sleep(0.05)
        assert names == ["mk1"]
    finally:
        run.shutdown.set()
        thread.join(5)
        publisher_node.destroy_node()
    assert not thread.is_alive()


def test_spawner_param_file_gives_type_and_parameters(ctx, manager, tmp_path):
    path = tmp_path / "extra.yaml"
    path.write_text(textwrap.dedent("""\
        /**/wrist_velocity:
          ros__parameters:
            type: velocity_controllers/JointGroupVelocityController
            joints: [joint_5, joint_6]
        """))
    assert spawn(ctx, "wrist_velocity", "-p", str(path), "-c", "/left/controller_manager",
                 "--controller-manager-timeout", "5") == 0
    record = manager.manager.get("wrist_velocity")
    assert record.state.label == "active"
    assert record.claimed == ["joint_5/velocity", "joint_6/velocity"]
    assert manager.node.get_parameter("wrist_velocity.params_file").value == [str(path)]


def test_cli_sets_a_hardware_component_state(ctx, manager, capsys):
    cm = ["-c", "/left/controller_manager"]
    assert cli_main(["control", "set_hardware_component_state", "ar_gripper", "inactive",
                     *cm]) == 0
    assert "Successfully set ar_gripper to state inactive" in capsys.readouterr().out
    rm = manager.manager.resource_manager
    assert "gripper_jaw1_joint/position" not in rm.available_command_interfaces()
    assert cli_main(["control", "set_hardware_component_state", "nope", "active", *cm]) == 1
    assert "Error setting nope to active" in capsys.readouterr().err
