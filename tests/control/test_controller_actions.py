"""Controller actions and topics on the graph, against mock hardware driven by the wall clock."""

import math
import textwrap
import threading
import time

import pytest

from ar4sim.graph import Context, MultiThreadedExecutor, Node
from ar4sim.graph.action import ActionClient, GoalStatus
from ar4sim.nodes.controller_manager.manager_node import ControllerManagerNode

from .ar4_urdf import ARM_JOINTS, ar4_urdf

FJT = "control_msgs/action/FollowJointTrajectory"
GRIP = "control_msgs/action/GripperCommand"


@pytest.fixture(scope="module")
def system(tmp_path_factory):
    path = tmp_path_factory.mktemp("cfg") / "controllers.yaml"
    path.write_text(textwrap.dedent(f"""\
        /**/controller_manager:
          ros__parameters:
            update_rate: 100
            joint_trajectory_controller:
              type: joint_trajectory_controller/JointTrajectoryController
            gripper_controller:
              type: position_controllers/GripperActionController
        /**/joint_trajectory_controller:
          ros__parameters:
            joints: {ARM_JOINTS}
            command_interfaces: [position, velocity]
            state_interfaces: [position, velocity]
            allow_nonzero_velocity_at_trajectory_end: true
            action_monitor_rate: 50.0
        /**/gripper_controller:
          ros__parameters:
            joint: gripper_jaw1_joint
            action_monitor_rate: 50.0
        """))
    ctx = Context()
    cm = ControllerManagerNode(ctx, ar4_urdf(), namespace="/arm",
                               cli_args=["--ros-args", "--params-file", str(path)])
    for name in ("joint_trajectory_controller", "gripper_controller"):
        cm.load_controller(name)
        cm.manager.configure_controller(name)
    assert cm.manager.switch_controllers(["joint_trajectory_controller", "gripper_controller"],
                                         [], 2).ok
    cm.spin_in_background()
    cm.start_wall_clock()
    client_node = Node(ctx, "test_client")
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(client_node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    yield ctx, cm, client_node
    executor.shutdown()
    spinner.join(5)
    client_node.destroy_node()
    cm.shutdown()
    ctx.close()


def goal_msg(store, positions, t=0.4):
    point = store.new("trajectory_msgs/msg/JointTrajectoryPoint", positions=list(positions),
                      time_from_start=store.new("builtin_interfaces/msg/Duration",
                                                sec=int(t), nanosec=int((t % 1) * 1e9)))
    traj = store.new("trajectory_msgs/msg/JointTrajectory", joint_names=list(ARM_JOINTS),
                     points=[point])
    return store.new(f"{FJT}_Goal", trajectory=traj)


def send(client, goal):
    future = client.send_goal_async(goal)
    assert future.wait(5.0)
    return future.result()


def test_follow_joint_trajectory_succeeds_and_rejects_bad_goals(system):
    ctx, cm, node = system
    client = ActionClient(node, FJT, "/arm/joint_trajectory_controller/follow_joint_trajectory")
    assert client.wait_for_server(5.0)
    target = [0.2, 0.1, -0.1, 0.3, 0.2, -0.2]
    handle = send(client, goal_msg(ctx.store, target))
    assert handle.accepted
    answer = handle.get_result(5.0)
    assert answer.status == GoalStatus.SUCCEEDED
    assert answer.result.error_code == 0
    assert answer.result.error_string == "Goal successfully reached!"
    rm = cm.manager.resource_manager
    assert rm.loan_state_interface("joint_4/position").get_value() == pytest.approx(0.3)
    assert not send(client, goal_msg(ctx.store, [math.nan] + [0.0] * 5)).accepted
    assert not send(client, goal_msg(ctx.store, [0.0, 3.0, 0, 0, 0, 0])).accepted


def test_new_goal_preempts_and_cancel_ends_as_canceled(system):
    ctx, cm, node = system
    client = ActionClient(node, FJT, "/arm/joint_trajectory_controller/follow_joint_trajectory")
    assert client.wait_for_server(5.0)
    first = send(client, goal_msg(ctx.store, [0.5] + [0.0] * 5, t=3.0))
    time.sleep(0.2)
    second = send(client, goal_msg(ctx.store, [0.6] + [0.0] * 5, t=3.0))
    old = first.get_result(5.0)
    assert old.status == GoalStatus.ABORTED and old.result.error_code == -1
    assert old.result.error_string == "Current goal preempted by new incoming action."
    time.sleep(0.2)
    second.cancel_goal(5.0)
    answer = second.get_result(5.0)
    assert answer.status == GoalStatus.CANCELED and answer.result.error_code == 0


def test_topic_state_and_query_service(system):
    ctx, cm, node = system
    got = threading.Event()
    states = []

    def on_state(msg):
        states.append(msg)
        got.set()

    sub = node.create_subscription("control_msgs/msg/JointTrajectoryControllerState",
                                   "/arm/joint_trajectory_controller/controller_state",
                                   on_state, 10)
    pub = node.create_publisher("trajectory_msgs/msg/JointTrajectory",
                                "/arm/joint_trajectory_controller/joint_trajectory", 10)
    time.sleep(0.3)  # discovery
    store = ctx.store
    pub.publish(goal_msg(store, [-0.1] * 6, t=0.3).trajectory)
    assert got.wait(5.0)
    deadline = time.monotonic() + 5
    rm = cm.manager.resource_manager
    while time.monotonic() < deadline:
        if rm.loan_state_interface("joint_2/position").get_value() == pytest.approx(-0.1):
            break
        time.sleep(0.02)
    assert rm.loan_state_interface("joint_2/position").get_value() == pytest.approx(-0.1)
    assert list(states[-1].joint_names) == ARM_JOINTS
    client = node.create_client("control_msgs/srv/QueryTrajectoryState",
                                "/arm/joint_trajectory_controller/query_state")
    assert client.wait_for_service(5.0)
    answer = client.call(client.new_request(), timeout_s=5.0)
    assert not answer.success  # time 0 is before the trajectory
    node.destroy_subscription(sub)


def test_gripper_command_reaches_goal(system):
    ctx, cm, node = system
    client = ActionClient(node, GRIP, "/arm/gripper_controller/gripper_cmd")
    assert client.wait_for_server(5.0)
    command = ctx.store.new("control_msgs/msg/GripperCommand", position=0.012, max_effort=3.0)
    handle = send(client, ctx.store.new(f"{GRIP}_Goal", command=command))
    answer = handle.get_result(5.0)
    assert answer.status == GoalStatus.SUCCEEDED
    assert answer.result.reached_goal and answer.result.effort == 3.0
    bad = ctx.store.new("control_msgs/msg/GripperCommand", position=0.5)
    assert not send(client, ctx.store.new(f"{GRIP}_Goal", command=bad)).accepted


def test_parameter_changes_reach_the_controller_and_bad_ones_are_refused(system):
    from ar4sim.graph import Parameter

    ctx, cm, node = system
    jtc = cm.manager.get("joint_trajectory_controller").controller
    client = node.create_client("rcl_interfaces/srv/SetParameters",
                                "/arm/joint_trajectory_controller/set_parameters")
    assert client.wait_for_service(5.0)
    from ar4sim.graph.parameters import parameter_to_msg

    def set_one(name, value):
        request = client.new_request(parameters=[parameter_to_msg(ctx.store,
                                                                  Parameter(name, value))])
        return client.call(request, timeout_s=5.0).results[0]

    ok = set_one("constraints.joint_1.goal", 0.05)
    assert ok.successful, ok.reason
    assert jtc.params.double("constraints.joint_1.goal") == 0.05
    bad = set_one("interpolation_method", "spline")
    assert not bad.successful and "splines, none" in bad.reason
    frozen = set_one("joints", ["joint_1"])
    assert not frozen.successful and "read-only" in frozen.reason


def test_shutdown_with_a_goal_running_ends_the_goal_and_returns(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text(textwrap.dedent(f"""\
        /**/jtc:
          ros__parameters:
            joints: {ARM_JOINTS}
            command_interfaces: [position]
            state_interfaces: [position]
        """))
    ctx = Context()
    cm = ControllerManagerNode(ctx, ar4_urdf(), namespace="/solo",
                               parameters={"jtc.type": "joint_trajectory_controller/"
                                                       "JointTrajectoryController"},
                               cli_args=["--ros-args", "--params-file", str(path)])
    cm.load_controller("jtc")
    cm.manager.configure_controller("jtc")
    assert cm.manager.switch_controllers(["jtc"], [], 2).ok
    cm.spin_in_background()
    cm.start_wall_clock()
    node = Node(ctx, "solo_client")
    client = ActionClient(node, FJT, "/solo/jtc/follow_joint_trajectory")
    try:
        assert client.wait_for_server(5.0)
        handle = send(client, goal_msg(ctx.store, [0.5] * 6, t=5.0))
        assert handle.accepted
        time.sleep(0.2)
        result = handle.get_result_async()
        started = time.monotonic()
        cm.shutdown()
        assert time.monotonic() - started < 3.0
        assert result.wait(5.0)
        answer = result.result()
        assert answer.status == GoalStatus.ABORTED
        assert answer.result.error_string == "Current goal cancelled during deactivate transition."
    finally:
        node.destroy_node()
        ctx.close()
