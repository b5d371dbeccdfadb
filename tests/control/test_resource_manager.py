import math

import pytest

from ar4sim.control.errors import DescriptionError, InterfaceError
from ar4sim.control.hardware.component_parser import parse_control_resources, parse_joint_limits
from ar4sim.control.lifecycle import LifecycleState
from ar4sim.control.resource_manager import ResourceManager

from .ar4_urdf import ARM_JOINTS, ar4_urdf


def test_parse_reads_components_interfaces_limits_and_mimic():
    infos = parse_control_resources(ar4_urdf(prefix="left/"))
    assert [i.name for i in infos] == ["mk1", "ar_gripper"]
    arm, grip = infos
    assert arm.plugin_name == "mock_components/GenericSystem"
    assert arm.tf_prefix == "left/"
    assert [j.name for j in arm.joints] == [f"left/{j}" for j in ARM_JOINTS]
    pos = arm.joints[1].command_interfaces[0]
    assert pos.name == "position"
    assert pos.min == pytest.approx(math.radians(-42))
    assert pos.max == pytest.approx(math.radians(90))
    assert arm.joints[0].state_interfaces[0].initial_value == 0.0
    assert len(grip.mimic_joints) == 1
    assert grip.mimic_joints[0].joint_index == 1 and grip.mimic_joints[0].mimicked_joint_index == 0
    limits = parse_joint_limits(ar4_urdf())
    assert limits["joint_3"].upper == pytest.approx(math.radians(52))
    assert limits["gripper_jaw2_joint"].mimic == "gripper_jaw1_joint"


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("<robot", "not valid XML"),
        ("<model/>", "starts with <robot>"),
        ('<robot name="r"><ros2_control name="x" type="weird"><hardware><plugin>p</plugin>'
         "</hardware></ros2_control></robot>", "valid: system, actuator, sensor"),
        ('<robot name="r"><ros2_control name="x" type="system"></ros2_control></robot>',
         "<hardware><plugin>"),
    ],
)
def test_parse_errors_say_what_is_wrong(text, needle):
    with pytest.raises(DescriptionError, match=needle):
        parse_control_resources(text)


def test_unknown_plugin_lists_available():
    with pytest.raises(DescriptionError, match="mock_components/GenericSystem"):
        ResourceManager(ar4_urdf(plugin="nope/Nothing"))


def test_generic_system_mirrors_commands_and_mimic_follows():
    rm = ResourceManager(ar4_urdf())
    assert all(r.state is LifecycleState.ACTIVE for r in rm.components())
    cmd = rm.claim_command_interface("joint_2/position")
    jaw = rm.claim_command_interface("gripper_jaw1_joint/position")
    state = rm.loan_state_interface("joint_2/position")
    jaw2 = rm.loan_state_interface("gripper_jaw2_joint/position")
    cmd.set_value(0.5)
    jaw.set_value(0.01)
    assert rm.write(0.0, 0.01) == []
    assert state.get_value() == 0.0  # the mock mirrors in read, not in write
    assert rm.read(0.01, 0.01) == []
    assert state.get_value() == 0.5
    assert jaw2.get_value() == pytest.approx(0.01)


def test_command_interfaces_are_exclusive_and_released():
    rm = ResourceManager(ar4_urdf())
    rm.claim_command_interface("joint_1/position")
    with pytest.raises(InterfaceError, match="already claimed"):
        rm.claim_command_interface("joint_1/position")
    rm.release_command_interface("joint_1/position")
    assert not rm.is_claimed("joint_1/position")
    rm.claim_command_interface("joint_1/position")
    with pytest.raises(InterfaceError, match="no command interface 'joint_9/position'"):
        rm.claim_command_interface("joint_9/position")


def test_position_commands_are_clamped_to_described_limits():
    rm = ResourceManager(ar4_urdf())
    cmd = rm.claim_command_interface("joint_3/position")
    cmd.set_value(3.0)
    rm.write(0.0, 0.01)
    rm.read(0.01, 0.01)
    assert rm.loan_state_interface("joint_3/position").get_value() == pytest.approx(
        math.radians(52)
    )


def test_following_offset_and_inactive_components():
    rm = ResourceManager(
        ar4_urdf(hardware_params={"position_state_following_offset": "0.1"}),
        initial_states={"ar_gripper": LifecycleState.INACTIVE},
    )
    cmd = rm.claim_command_interface("joint_1/position")
    cmd.set_value(0.2)
    rm.read(0.0, 0.01)
    assert rm.loan_state_interface("joint_1/position").get_value() == pytest.approx(0.3)
    assert "gripper_jaw1_joint/position" not in rm.available_command_interfaces()
    assert "gripper_jaw1_joint/position" in rm.available_state_interfaces()
    with pytest.raises(InterfaceError, match="not active"):
        rm.claim_command_interface("gripper_jaw1_joint/position")
    assert rm.set_component_state("ar_gripper", LifecycleState.ACTIVE) is LifecycleState.ACTIVE
    rm.claim_command_interface("gripper_jaw1_joint/position")


def test_calculate_dynamics_integrates_velocity():
    rm = ResourceManager(ar4_urdf(hardware_params={"calculate_dynamics": "true"}, gripper=False))
    vel = rm.claim_command_interface("joint_1/velocity")
    vel.set_value(0.5)
    for k in range(10):
        rm.read(k * 0.1, 0.1)
    assert rm.loan_state_interface("joint_1/position").get_value() == pytest.approx(0.5)
    assert rm.loan_state_interface("joint_1/velocity").get_value() == pytest.approx(0.5)
