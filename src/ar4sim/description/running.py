"""Add a robot to a world that is already simulating, keeping every other body's state.

The spec is compiled anew, then positions, velocities, activations and controls are copied
from the old data into the new one by joint and actuator name, so that indices that moved do
not matter.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.description.actuation import ActuationOptions
from ar4sim.description.errors import DescriptionError
from ar4sim.description.mjspec import PoseLike, attach_robot, remove_robot
from ar4sim.description.srdf import SemanticModel
from ar4sim.description.urdf import UrdfModel

if TYPE_CHECKING:
    import mujoco

# Coordinates per joint type, in MuJoCo's order: free, ball, slide, hinge.
_QPOS_SIZE = (7, 4, 1, 1)
_DOF_SIZE = (6, 3, 1, 1)


def copy_state_by_name(
    old_model: mujoco.MjModel,
    old_data: mujoco.MjData,
    new_model: mujoco.MjModel,
    new_data: mujoco.MjData,
) -> list[str]:
    """Copy qpos, qvel, act, ctrl and time from old to new by name; return the joints copied."""
    import mujoco

    copied: list[str] = []
    for j in range(old_model.njnt):
        name = mujoco.mj_id2name(old_model, mujoco.mjtObj.mjOBJ_JOINT, j)
        k = mujoco.mj_name2id(new_model, mujoco.mjtObj.mjOBJ_JOINT, name) if name else -1
        if k < 0 or new_model.jnt_type[k] != old_model.jnt_type[j]:
            continue
        kind = int(old_model.jnt_type[j])
        qa, qb = old_model.jnt_qposadr[j], new_model.jnt_qposadr[k]
        new_data.qpos[qb:qb + _QPOS_SIZE[kind]] = old_data.qpos[qa:qa + _QPOS_SIZE[kind]]
        da, db = old_model.jnt_dofadr[j], new_model.jnt_dofadr[k]
        new_data.qvel[db:db + _DOF_SIZE[kind]] = old_data.qvel[da:da + _DOF_SIZE[kind]]
        new_data.qacc_warmstart[db:db + _DOF_SIZE[kind]] = old_data.qacc_warmstart[
            da:da + _DOF_SIZE[kind]
        ]
        copied.append(name)
    for a in range(old_model.nactuator):
        name = mujoco.mj_id2name(old_model, mujoco.mjtObj.mjOBJ_ACTUATOR, a)
        b = mujoco.mj_name2id(new_model, mujoco.mjtObj.mjOBJ_ACTUATOR, name) if name else -1
        if b < 0:
            continue
        _copy_block(old_model.actuator_ctrladr, old_model.actuator_ctrlnum, old_data.ctrl,
                    new_model.actuator_ctrladr, new_model.actuator_ctrlnum, new_data.ctrl, a, b)
        _copy_block(old_model.actuator_actadr, old_model.actuator_actnum, old_data.act,
                    new_model.actuator_actadr, new_model.actuator_actnum, new_data.act, a, b)
    new_data.time = old_data.time
    return copied


def _copy_block(
    old_adr: object, old_num: object, old: object,
    new_adr: object, new_num: object, new: object, a: int, b: int,
) -> None:
    import numpy as np

    oa, on = int(np.asarray(old_adr)[a]), int(np.asarray(old_num)[a])
    na, nn = int(np.asarray(new_adr)[b]), int(np.asarray(new_num)[b])
    if oa < 0 or na < 0 or on != nn or on == 0:
        return
    np.asarray(new)[na:na + nn] = np.asarray(old)[oa:oa + on]


def add_robot_to_running(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    spec: mujoco.MjSpec,
    robot: UrdfModel | str,
    name_prefix: str,
    pose: PoseLike | None = None,
    semantic: SemanticModel | str | None = None,
    options: ActuationOptions | None = None,
) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """Attach `robot` to `spec` and return the new model and a data that keeps every state.

    `spec` is the spec `model` was compiled from; the new data holds every earlier joint's and
    actuator's state. `robot_names(robot, name_prefix)` gives the new robot's MuJoCo names.

    If the new model does not compile, the robot is taken out of `spec` again and
    DescriptionError says why; `model` and `data` are untouched either way.
    """
    import mujoco

    placed = attach_robot(spec, robot, name_prefix, pose, semantic, options)
    try:
        new_model = spec.compile()
    except ValueError as exc:
        remove_robot(spec, placed)
        raise DescriptionError(
            f"the world does not compile with robot '{name_prefix}': {exc}"
        ) from exc
    new_data = mujoco.MjData(new_model)
    copy_state_by_name(model, data, new_model, new_data)
    mujoco.mj_forward(new_model, new_data)
    return new_model, new_data
