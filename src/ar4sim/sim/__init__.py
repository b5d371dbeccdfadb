"""The MuJoCo world: SDF worlds, spawning, stepping, the simulated clock, simulated hardware.

`sdf` loads world files into an MjSpec; `world.World` owns the compiled model, its state and
the step (hooks before and after each step, pause, reset, real-time pacing from `pacing`);
`hardware` holds the ros2_control systems backed by the world's joints; `control_loop` and
`ros2_control_plugin` drive a robot's controller manager in simulated time; `world_server` puts
it all on the graph. Errors derive from `errors.SimError`.
"""
