"""The simulated world: the one owner of the MuJoCo model, its state and the step.

Everything that acts on the physics does so from a hook: each step runs the BEFORE_STEP hooks
(in the order they were added), then `mj_step`, then the AFTER_STEP hooks (in order). A RESET
hook runs after a reset. A hook that can say when it next has work (`next_due_ns`: a controller
manager's next cycle, the next pose message) lets the world take the steps up to then in one
`mj_step(nstep=…)` call; it then runs at the ends of those runs of steps, never later than due.
Only while every hook of the world can say so are steps taken in runs: a hook without
`next_due_ns` runs around every step, as before. Spawning adds to the MjSpec and recompiles
it, keeping the state (joint positions, velocities, time) of everything already in the world.
"""

from __future__ import annotations

import enum
import math
import threading
from collections.abc import Callable, Mapping
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ar4sim.sim.errors import SimError, SpawnError, WorldFileError
from ar4sim.sim.pacing import Pacer, real_time_factor_from_env
from ar4sim.sim.pose import Pose
from ar4sim.sim.sdf import ModelInfo, SdfWorld, add_model, load_world, parse_world

if TYPE_CHECKING:
    import mujoco

NS_PER_S = 1_000_000_000
# Steps `run` takes at a time when unpaced (at most): pause and services still act within ~1 ms.
_UNPACED_BATCH = 32


# What a spawn may add to the spec, undone when the spawn fails (excludes name bodies, so first).
_SPEC_LISTS = ("excludes", "equalities", "actuators", "frames", "bodies", "meshes", "materials")


def _elements(spec: mujoco.MjSpec, kind: str) -> list[object]:
    if kind == "bodies":
        return list(spec.worldbody.bodies)
    if kind == "frames":
        return list(spec.worldbody.frames)
    return list(getattr(spec, kind))


class HookStage(enum.Enum):
    """When a hook runs: before or after each physics step, or after a reset."""

    BEFORE_STEP = "before_step"
    AFTER_STEP = "after_step"
    RESET = "reset"


Hook = Callable[["World"], None]
NextDue = Callable[[], int]
"""Returns the earliest world time (ns) at which a hook has work; it runs then at the latest."""


@dataclass(frozen=True)
class HookHandle:
    """What `add_hook` returns; pass it to `remove_hook`."""

    stage: HookStage
    name: str
    serial: int


@dataclass(frozen=True)
class StepStatus:
    """What `step` reports: steps done, the clock after them, and whatever went wrong."""

    steps: int
    time_ns: int
    errors: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """Return True when every hook ran and the physics stayed finite."""
        return not self.errors


@dataclass
class _HookEntry:
    handle: HookHandle
    hook: Hook
    next_due_ns: NextDue | None = None


class World:
    """One MuJoCo world built from an SDF world, with its simulated clock.

    `time_ns` counts whole steps of `step_size_s`, so the clock never drifts. `paused` stops
    `run`, not `step`: stepping a paused world by N is how Gazebo's step control works.
    `real_time_factor_override` (AR4SIM_RTF) replaces the world file's factor.
    """

    def __init__(self, sdf: SdfWorld, real_time_factor_override: float | None = None) -> None:
        import mujoco

        self.sdf = sdf
        self.real_time_factor_override = real_time_factor_override
        self.lock = threading.RLock()
        # Hooks are added and removed under their own lock, never the step's: a controller
        # manager thread that holds its own lock may add a hook while the world steps.
        self._hook_lock = threading.Lock()
        self._hooks: dict[HookStage, tuple[_HookEntry, ...]] = {stage: () for stage in HookStage}
        # The step's two stages as plain attributes too: looking an Enum key up costs more
        # than the hooks of an idle step.
        self._before_step: tuple[_HookEntry, ...] = ()
        self._after_step: tuple[_HookEntry, ...] = ()
        self._serial = 0
        self._steps = 0
        self._generation = 0
        self._paused = False
        self._models: list[ModelInfo] = list(self.sdf.models)
        self._wake = threading.Condition(self.lock)
        rtf = self.sdf.real_time_factor
        if self.real_time_factor_override is not None:
            rtf = self.real_time_factor_override
        self._pacer = Pacer(rtf)
        try:
            self._model = self.sdf.spec.compile()
        except ValueError as exc:
            raise WorldFileError(
                f"MuJoCo cannot compile the world: {exc}", self.sdf.source
            ) from exc
        self._data = mujoco.MjData(self._model)
        mujoco.mj_forward(self._model, self._data)
        self.step_ns = max(1, round(self.sdf.step_size_s * NS_PER_S))

    # -- construction ----------------------------------------------------------------------
    @classmethod
    def from_file(cls, path: str | Path, environ: Mapping[str, str] | None = None) -> World:
        """Load an SDF world file; AR4SIM_RTF in `environ` overrides its real-time factor."""
        return cls(load_world(path), real_time_factor_override=real_time_factor_from_env(environ))

    @classmethod
    def from_sdf_text(cls, text: str, environ: Mapping[str, str] | None = None) -> World:
        """Build a world from SDF text; AR4SIM_RTF in `environ` overrides its real-time factor."""
        return cls(parse_world(text), real_time_factor_override=real_time_factor_from_env(environ))

    # -- what is in it ---------------------------------------------------------------------
    @property
    def name(self) -> str:
        """Return the world's name (`<world name=…>`)."""
        return self.sdf.name

    @property
    def model(self) -> mujoco.MjModel:
        """Return the compiled model (replaced by every spawn; see `generation`)."""
        return self._model

    @property
    def data(self) -> mujoco.MjData:
        """Return the state (replaced by every spawn; see `generation`)."""
        return self._data

    @property
    def generation(self) -> int:
        """Return how often the model was recompiled; indices cached under another are stale."""
        return self._generation

    @property
    def models(self) -> list[ModelInfo]:
        """Return the models in the world, world-file models first, then spawned ones."""
        return list(self._models)

    def find_model(self, name: str) -> ModelInfo:
        """Return the model called `name`, or raise SimError listing the names there are."""
        for info in self._models:
            if info.name == name:
                return info
        names = ", ".join(m.name for m in self._models) or "(none)"
        raise SimError(f"no model '{name}' in world '{self.name}'; models: {names}")

    def model_pose(self, name: str) -> Pose:
        """Return the pose of model `name` in the world frame."""
        import mujoco

        info = self.find_model(name)
        with self.lock:
            body = mujoco.mj_name2id(self._model, mujoco.mjtObj.mjOBJ_BODY, info.canonical_body)
            T_world_body = Pose.from_arrays(self._data.xpos[body], self._data.xquat[body])
        return T_world_body.compose(info.T_canonical_model)

    # -- clock -------------------------------------------------------------------------------
    @property
    def step_size_s(self) -> float:
        """Return the physics step in seconds."""
        return self.step_ns / NS_PER_S

    @property
    def time_ns(self) -> int:
        """Return the simulated time in integer nanoseconds."""
        return self._steps * self.step_ns

    @property
    def time_s(self) -> float:
        """Return the simulated time in seconds."""
        return self.time_ns / NS_PER_S

    @property
    def paused(self) -> bool:
        """Return whether `run` is holding the world still."""
        return self._paused

    def pause(self) -> None:
        """Stop `run` stepping the world (explicit `step` calls still step it)."""
        with self.lock:
            self._paused = True

    def unpause(self) -> None:
        """Let `run` step the world again."""
        with self.lock:
            self._paused = False
            self._pacer.restart()
            self._wake.notify_all()

    @property
    def real_time_factor(self) -> float:
        """Return the factor `run` paces to (0 = as fast as possible)."""
        return self._pacer.real_time_factor

    def set_real_time_factor(self, value: float) -> None:
        """Pace `run` to `value` × wall time from now on (0 = as fast as possible)."""
        with self.lock:
            self._pacer.real_time_factor = value

    # -- hooks ---------------------------------------------------------------------------------
    def add_hook(
        self, stage: HookStage, hook: Hook, name: str = "", next_due_ns: NextDue | None = None
    ) -> HookHandle:
        """Run `hook(world)` at `stage`, after the hooks already added to that stage.

        With `next_due_ns`, the hook may be run only at the ends of runs of steps, none of which
        passes the time it returns (see the module docstring); it must then do nothing when
        called before that time.
        """
        with self._hook_lock:
            self._serial += 1
            handle = HookHandle(stage, name or getattr(hook, "__name__", "hook"), self._serial)
            self._hooks[stage] = (*self._hooks[stage], _HookEntry(handle, hook, next_due_ns))
            self._mirror_step_hooks()
            return handle

    def remove_hook(self, handle: HookHandle) -> None:
        """Stop running the hook `handle` names (no error if it is gone already)."""
        with self._hook_lock:
            self._hooks[handle.stage] = tuple(
                e for e in self._hooks[handle.stage] if e.handle != handle
            )
            self._mirror_step_hooks()

    def _mirror_step_hooks(self) -> None:
        self._before_step = self._hooks[HookStage.BEFORE_STEP]
        self._after_step = self._hooks[HookStage.AFTER_STEP]

    def hooks(self, stage: HookStage) -> list[str]:
        """Return the names of the hooks of `stage`, in the order they run."""
        return [e.handle.name for e in self._hooks[stage]]

    def _run_hooks(self, stage: HookStage, errors: list[str]) -> None:
        for entry in self._hooks[stage]:
            try:
                entry.hook(self)
            except Exception as exc:  # noqa: BLE001 - a failing hook must not stop the world
                self._hook_failed(entry, stage, exc, errors)

    def _hook_failed(self, entry: _HookEntry, stage: HookStage, exc: Exception,
                     errors: list[str]) -> None:
        # A hook that raised once would raise every step: it is taken out and reported.
        self.remove_hook(entry.handle)
        errors.append(
            f"{stage.value} hook '{entry.handle.name}' raised {type(exc).__name__}: "
            f"{exc}; it was removed"
        )

    # -- stepping ---------------------------------------------------------------------------
    def step(self, count: int = 1) -> StepStatus:
        """Advance the world by `count` steps (hooks, physics, hooks each); never raises."""
        return self._step(count, stop_on_pause=False)

    def _step(self, count: int, stop_on_pause: bool) -> StepStatus:
        import mujoco

        errors: list[str] = []
        done = 0
        with self.lock:
            model, data = self._model, self._data
            warning = data.warning[mujoco.mjtWarning.mjWARN_BADQACC]
            bad_before = warning.number
            mj_step = mujoco.mj_step
            step_ns = self.step_ns
            while done < count:
                if stop_on_pause and self._paused:
                    break  # a hook paused the world (run_to_sim_time): the batch ends here
                # The stages' loops are written out here: they run around every run of steps.
                before, after = self._before_step, self._after_step
                for entry in before:
                    try:
                        entry.hook(self)
                    except Exception as exc:  # noqa: BLE001 - a failing hook must not stop it
                        self._hook_failed(entry, HookStage.BEFORE_STEP, exc, errors)
                run = self._run_length(count - done, before, after, step_ns)
                mj_step(model, data, nstep=run)
                self._steps += run
                done += run
                for entry in after:
                    try:
                        entry.hook(self)
                    except Exception as exc:  # noqa: BLE001 - a failing hook must not stop it
                        self._hook_failed(entry, HookStage.AFTER_STEP, exc, errors)
            if warning.number != bad_before:
                errors.append(
                    f"physics diverged before t={self.time_s:.3f} s (bad accelerations); "
                    "MuJoCo reset the state"
                )
        return StepStatus(done, self.time_ns, tuple(errors))

    def _run_length(
        self, most: int, before: tuple[_HookEntry, ...], after: tuple[_HookEntry, ...],
        step_ns: int,
    ) -> int:
        """Return how many steps may go in one call: up to `most`, none past a hook's due time.

        A before-step hook due at T must run before the step that starts at T; an after-step
        hook due at T after the step that reaches T.
        """
        if most <= 1:
            return most
        now_ns = self._steps * step_ns
        run = most
        for entry in before:
            due = entry.next_due_ns
            if due is None:
                return 1
            run = min(run, (due() - now_ns) // step_ns)
        for entry in after:
            due = entry.next_due_ns
            if due is None:
                return 1
            run = min(run, -((now_ns - due()) // step_ns))
        return max(1, run)

    def run(self, stop: threading.Event, on_status: Callable[[StepStatus], None] | None = None,
            around_batch: Callable[[], AbstractContextManager[object]] = nullcontext) -> None:
        """Step until `stop` is set, paced to the real-time factor, idle while paused.

        Each batch of steps (see `_batch`) runs inside `around_batch()`: the world server holds
        the graph's sends to other processes there, so that a batch's messages leave together.
        """
        while not stop.is_set():
            with self.lock:
                if self._paused:
                    self._wake.wait(timeout=0.05)
                    continue
                with around_batch():
                    status = self._step(self._batch(), stop_on_pause=True)
            if not status.ok and on_status is not None:
                on_status(status)
            self._pacer.wait(status.time_ns / NS_PER_S)

    def _batch(self) -> int:
        """Return how many steps `run` takes between two looks at the wall clock.

        About a millisecond of wall time's worth: one step at real time, more when faster, so
        that pacing and pausing stay responsive and cost little per step.
        """
        rtf = self._pacer.real_time_factor
        if rtf == 0.0:
            return _UNPACED_BATCH
        return max(1, min(_UNPACED_BATCH, int(rtf * 0.001 / self.step_size_s)))

    def reset(self) -> None:
        """Put every body back where the world and spawns placed it, at time 0; run RESET hooks."""
        import mujoco

        errors: list[str] = []
        with self.lock:
            mujoco.mj_resetData(self._model, self._data)
            mujoco.mj_forward(self._model, self._data)
            self._steps = 0
            self._pacer.restart()
            self._run_hooks(HookStage.RESET, errors)
        if errors:
            raise SimError("; ".join(errors))

    # -- spawning -----------------------------------------------------------------------------
    def _check_name(self, name: str) -> None:
        if not name:
            raise SpawnError("a spawned model needs a name")
        if any(m.name == name for m in self._models):
            raise SpawnError(
                f"a model named '{name}' is already in world '{self.name}'; pick another -name"
            )

    def add_to_spec(self, name: str, build: Callable[[mujoco.MjSpec], ModelInfo]) -> ModelInfo:
        """Let `build` add a model to the spec, then recompile keeping every existing state."""
        with self.lock:
            self._check_name(name)
            spec = self.sdf.spec
            # The wrappers are kept alive, so their ids cannot be reused by new elements.
            kept = {kind: _elements(spec, kind) for kind in _SPEC_LISTS}
            before = {kind: {id(e) for e in elements} for kind, elements in kept.items()}
            try:
                info = build(spec)
                model, data = spec.recompile(self._model, self._data)
            except (ValueError, SimError) as exc:
                # Take the half-added model out again, so the next spawn compiles.
                for kind in _SPEC_LISTS:
                    for element in _elements(spec, kind):
                        if id(element) not in before[kind]:
                            spec.delete(element)
                raise SpawnError(f"cannot spawn '{name}': {exc}") from exc
            self._model, self._data = model, data
            self._generation += 1
            self._models.append(info)
            import mujoco

            mujoco.mj_forward(self._model, self._data)
            return info

    def set_model_pose(self, name: str, pose: Pose) -> None:
        """Put model `name` at `pose` (world frame); the rest of the world keeps its state.

        A free model is moved in the state and stopped; a model fixed to the world (a static
        model, a spawned robot) is moved in the spec and recompiled, its joints as they were.
        """
        import mujoco

        with self.lock:
            info = self.find_model(name)
            T_world_body = pose.compose(info.T_canonical_model.inverse())
            model, data = self._model, self._data
            body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, info.canonical_body)
            joint = int(model.body_jntadr[body]) if body >= 0 else -1
            if joint >= 0 and int(model.jnt_type[joint]) == int(mujoco.mjtJoint.mjJNT_FREE):
                adr, dof = int(model.jnt_qposadr[joint]), int(model.jnt_dofadr[joint])
                data.qpos[adr:adr + 3] = T_world_body.position
                data.qpos[adr + 3:adr + 7] = T_world_body.quaternion
                data.qvel[dof:dof + 6] = 0.0
                mujoco.mj_forward(model, data)
                return
            spec_body = self.sdf.spec.body(info.canonical_body)
            if spec_body is None:
                raise SimError(f"model '{name}' has no body '{info.canonical_body}' to move")
            frame = spec_body.frame
            if frame is not None:
                # A robot hangs from the frames it was attached with: move the innermost one.
                T_frame_body = Pose.from_arrays(spec_body.pos, spec_body.quat)
                T_world_outer = Pose()
                outer = frame.frame
                chain = []
                while outer is not None:
                    chain.append(Pose.from_arrays(outer.pos, outer.quat))
                    outer = outer.frame
                for T in reversed(chain):
                    T_world_outer = T_world_outer.compose(T)
                T_outer_frame = T_world_outer.inverse().compose(
                    T_world_body.compose(T_frame_body.inverse())
                )
                frame.pos = list(T_outer_frame.position)
                frame.quat = list(T_outer_frame.quaternion)
            else:
                spec_body.pos = list(T_world_body.position)
                spec_body.quat = list(T_world_body.quaternion)
            try:
                self._model, self._data = self.sdf.spec.recompile(model, data)
            except ValueError as exc:
                raise SimError(f"cannot move '{name}': {exc}") from exc
            self._generation += 1
            mujoco.mj_forward(self._model, self._data)

    def remove_model(self, name: str) -> ModelInfo:
        """Take model `name` out of the world, keeping the state of everything else."""
        with self.lock:
            info = self.find_model(name)
            spec = self.sdf.spec
            bodies = set(info.bodies)
            prefix = info.joint_prefix
            # What names the model's parts goes first, so the spec never refers to a gap.
            for exclude in list(spec.excludes):
                if exclude.bodyname1 in bodies or exclude.bodyname2 in bodies:
                    spec.delete(exclude)
            for equality in list(spec.equalities):
                names = (equality.name1, equality.name)
                if prefix and any(n.startswith(prefix) for n in names):
                    spec.delete(equality)
            for actuator in list(spec.actuators):
                if prefix and actuator.target.startswith(prefix):
                    spec.delete(actuator)
            for body in list(spec.worldbody.bodies):
                if body.name in bodies:
                    spec.delete(body)
            try:
                model, data = spec.recompile(self._model, self._data)
            except ValueError as exc:
                raise SpawnError(f"cannot remove '{name}': {exc}") from exc
            self._model, self._data = model, data
            self._generation += 1
            self._models = [m for m in self._models if m.name != name]
            import mujoco

            mujoco.mj_forward(self._model, self._data)
            return info

    def spawn_sdf(self, name: str, text: str, pose: Pose, source: str = "<string>") -> ModelInfo:
        """Add the `<model>` of SDF text as `name` at `pose`."""
        return self.add_to_spec(
            name, lambda spec: add_model(spec, text, source=source, name=name, pose=pose)
        )

    def spawn_urdf(self, name: str, urdf: str, pose: Pose) -> ModelInfo:
        """Add the robot of a URDF text as model `name`, its root fixed to the world at `pose`.

        Its MuJoCo names are the URDF names behind the prefix `<name>/` (leading slashes of
        `name` dropped), e.g. `left_arm/joint_1`.
        """
        from ar4sim.description.errors import DescriptionError
        from ar4sim.description.mjspec import attach_robot, robot_names
        from ar4sim.description.urdf import parse_urdf
        from ar4sim.sim.cameras import place_cameras, urdf_cameras

        prefix = name.strip("/") + "/"

        def build(spec: mujoco.MjSpec) -> ModelInfo:
            try:
                robot = parse_urdf(urdf, "<robot_description>")
                # The robot's <gazebo reference=…> cameras, checked before anything is added.
                sensors = urdf_cameras(robot, robot_names(robot, prefix).bodies)
                placed = attach_robot(spec, robot, prefix, pose)
            except DescriptionError as exc:
                raise SpawnError(str(exc)) from exc
            cameras = place_cameras(spec, sensors, prefix)
            # Gazebo's default for a model is <self_collide>false</self_collide>: its links
            # collide with the world and other models, never with each other.
            bodies = sorted(placed.bodies.values())
            for i, first in enumerate(bodies):
                for second in bodies[i + 1:]:
                    spec.add_exclude(bodyname1=first, bodyname2=second)
            return ModelInfo(
                name=name, static=False, canonical_body=placed.root_body,
                T_canonical_model=Pose(), bodies=tuple(placed.bodies.values()),
                joint_prefix=prefix, cameras=cameras,
            )

        return self.add_to_spec(name, build)

    def is_finite(self) -> bool:
        """Return True when positions and velocities are all finite."""
        with self.lock:
            return bool(
                all(math.isfinite(v) for v in self._data.qpos)
                and all(math.isfinite(v) for v in self._data.qvel)
            )
