"""A world server (with its scene service) holding two AR4 arms and a crate, as a process.

Run as a script: prints `ready` once serving (paused), moves the left arm's joint_1 to 1.0 rad
when a line `turn` arrives on stdin, runs the world's clock on `run` and holds it on `pause`
(answering `running`, `paused`), and stops at end of input.
"""

from __future__ import annotations

import sys
import threading

from ar4sim.description.xacro import process_xacro
from ar4sim.graph import Context, MultiThreadedExecutor
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.pose import Pose
from ar4sim.sim.world import World
from ar4sim.sim.world_server import WorldServer

# A blue box behind the arms: a world model that is no robot.
CRATE = """<sdf version="1.6"><model name="crate"><static>true</static><link name="link">
<visual name="v"><geometry><box><size>0.2 0.2 0.2</size></box></geometry>
<material><diffuse>0 0 1 1</diffuse></material></visual></link></model></sdf>"""


def main() -> None:
    share = get_package_share_directory
    urdf = process_xacro(share("annin_ar4_description") / "urdf" / "ar_gazebo.urdf.xacro",
                         {"ar_model": "mk3", "namespace": "/left",
                          "simulation_controllers": "controllers.yaml"})
    world = World.from_file(share("annin_ar4_gazebo") / "worlds" / "empty.world", environ={})
    # Without controllers the arms hold still only in the world's zero gravity: enough here.
    world.spawn_urdf("/left_arm", urdf, Pose((-0.5, 0.0, 0.0)))
    world.spawn_urdf("/right_arm", urdf, Pose((0.5, 0.0, 0.0)))
    world.spawn_sdf("crate", CRATE, Pose((0.0, 0.6, 0.1)))
    context = Context()
    server = WorldServer(context, world)
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(server.node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    server.start(paused=True)
    print("ready", flush=True)
    for line in sys.stdin:
        if line.strip() == "turn":
            import mujoco

            with world.lock:
                joint = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_JOINT,
                                          "left_arm/joint_1")
                world.data.qpos[world.model.jnt_qposadr[joint]] = 1.0
                mujoco.mj_forward(world.model, world.data)
            print("turned", flush=True)
        elif line.strip() == "run":
            world.unpause()
            print("running", flush=True)
        elif line.strip() == "pause":
            world.pause()
            print("paused", flush=True)
    server.close()
    executor.shutdown()
    context.close()


if __name__ == "__main__":
    main()
