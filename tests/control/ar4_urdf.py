"""A small AR4-shaped URDF (six arm joints, two jaws) with mock hardware, for the control tests."""

from __future__ import annotations

import math

# mk1 limits in degrees, converted as the description does
ARM_LIMITS_DEG = {
    "joint_1": (-170, 170),
    "joint_2": (-42, 90),
    "joint_3": (-89, 52),
    "joint_4": (-165, 165),
    "joint_5": (-105, 105),
    "joint_6": (-155, 155),
}
ARM_JOINTS = list(ARM_LIMITS_DEG)
VELOCITY_LIMIT = 1.0472


def ar4_urdf(
    prefix: str = "",
    plugin: str = "mock_components/GenericSystem",
    hardware_params: dict[str, str] | None = None,
    gripper: bool = True,
    gripper_params: dict[str, str] | None = None,
) -> str:
    """Return URDF text with an arm system and (optionally) a gripper system."""
    joints = []
    parent = "base_link"
    links = ['<link name="world"/>', f'<link name="{prefix}base_link"/>']
    joints.append(
        f'<joint name="{prefix}base_joint" type="fixed"><parent link="world"/>'
        f'<child link="{prefix}base_link"/></joint>'
    )
    arm_ctrl = []
    for i, (name, (lo, hi)) in enumerate(ARM_LIMITS_DEG.items(), start=1):
        child = f"link_{i}"
        links.append(f'<link name="{prefix}{child}"/>')
        lo_r, hi_r = math.radians(lo), math.radians(hi)
        joints.append(
            f'<joint name="{prefix}{name}" type="revolute"><parent link="{prefix}{parent}"/>'
            f'<child link="{prefix}{child}"/><axis xyz="0 0 1"/>'
            f'<limit lower="{lo_r}" upper="{hi_r}" velocity="{VELOCITY_LIMIT}" effort="-1"/>'
            "</joint>"
        )
        parent = child
        arm_ctrl.append(
            f'<joint name="{prefix}{name}">'
            f'<command_interface name="position"><param name="min">{lo_r}</param>'
            f'<param name="max">{hi_r}</param></command_interface>'
            '<command_interface name="velocity"/>'
            '<state_interface name="position"><param name="initial_value">0.0</param>'
            "</state_interface>"
            '<state_interface name="velocity"><param name="initial_value">0.0</param>'
            "</state_interface></joint>"
        )
    params = {"tf_prefix": prefix, **(hardware_params or {})}
    param_xml = "".join(f'<param name="{k}">{v}</param>' for k, v in params.items())
    systems = [
        f'<ros2_control name="mk1" type="system"><hardware><plugin>{plugin}</plugin>{param_xml}'
        f"</hardware>{''.join(arm_ctrl)}</ros2_control>"
    ]
    if gripper:
        for jaw in ("gripper_jaw1", "gripper_jaw2"):
            links.append(f'<link name="{prefix}{jaw}_link"/>')
            mimic = f'<mimic joint="{prefix}gripper_jaw1_joint"/>' if jaw.endswith("2") else ""
            joints.append(
                f'<joint name="{prefix}{jaw}_joint" type="prismatic">'
                f'<parent link="{prefix}link_6"/><child link="{prefix}{jaw}_link"/>'
                '<axis xyz="-1 0 0"/><limit lower="0" upper="0.014" velocity="1.0" effort="1000"/>'
                f"{mimic}</joint>"
            )
        systems.append(
            f'<ros2_control name="ar_gripper" type="system"><hardware><plugin>{plugin}</plugin>'
            f'<param name="tf_prefix">{prefix}</param>'
            + "".join(f'<param name="{k}">{v}</param>' for k, v in (gripper_params or {}).items())
            + "</hardware>"

            f'<joint name="{prefix}gripper_jaw1_joint">'
            '<command_interface name="position"><param name="min">0</param>'
            '<param name="max">0.014</param></command_interface>'
            '<state_interface name="position"/><state_interface name="velocity"/></joint>'
            f'<joint name="{prefix}gripper_jaw2_joint">'
            f'<param name="mimic">{prefix}gripper_jaw1_joint</param>'
            '<param name="multiplier">1</param>'
            '<state_interface name="position"/><state_interface name="velocity"/></joint>'
            "</ros2_control>"
        )
    return f'<robot name="mk1">{"".join(links)}{"".join(joints)}{"".join(systems)}</robot>'
