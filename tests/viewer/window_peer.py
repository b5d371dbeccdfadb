"""Open the world's window on the display of $DISPLAY, spawn a second arm, step, close.

Run as a script (an X error ends a process, so the test keeps it out of its own); prints one
line per stage.
"""

from __future__ import annotations

from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory as share
from ar4sim.sim.pose import Pose
from ar4sim.sim.world import World
from ar4sim.viewer.gazebo_window import open_gazebo_window


def main() -> None:
    urdf = process_xacro(share("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
                         {"ar_model": "mk3", "namespace": "/left",
                          "simulation_controllers": "controllers.yaml"})
    world = World.from_file(share("annin_ar4_gazebo") / "worlds" / "empty.world", environ={})
    world.spawn_urdf("/left_arm", urdf, Pose((-0.5, 0.0, 0.0)))
    window = open_gazebo_window(world, server_only=False)
    assert window is not None and window.is_open
    print(f"open bodies={window.handle.m.nbody}", flush=True)
    world.spawn_urdf("/right_arm", urdf, Pose((0.5, 0.0, 0.0)))
    for _ in range(50):
        world.step(20)
    print(f"reopened bodies={window.handle.m.nbody} open={window.is_open}", flush=True)
    window.close()
    print("closed", flush=True)


if __name__ == "__main__":
    main()
