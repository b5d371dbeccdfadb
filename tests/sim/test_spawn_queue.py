"""Many spawn requests at once: the world server keeps and answers every one, as Gazebo does."""

from __future__ import annotations

import time

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.graph.qos import HistoryPolicy
from ar4sim.packages.index import get_package_share_directory
from ar4sim.sim.world import World
from ar4sim.sim.world_server import SPAWN_QOS, WorldServer, create_service

CRATE = """<sdf version="1.6"><model name="crate"><link name="l"><inertial><mass>1</mass>
<inertia><ixx>0.01</ixx><iyy>0.01</iyy><izz>0.01</izz></inertia></inertial>
<collision name="c"><geometry><box><size>0.1 0.1 0.1</size></box></geometry></collision>
</link></model></sdf>"""
REQUESTS = 24  # more than the default service queue of 10


def test_spawn_requests_beyond_the_default_queue_are_all_answered() -> None:
    assert SPAWN_QOS.history == HistoryPolicy.KEEP_ALL
    assert SPAWN_QOS.queue_limit >= 1000
    context = Context()
    try:
        world = World.from_file(
            get_package_share_directory("annin_ar4_gazebo") / "worlds" / "empty.world",
            environ={},
        )
        server = WorldServer(context, world)
        server.start(paused=True)
        probe = Node(context, "spawn_crowd")
        client = probe.create_client(
            "ros_gz_interfaces/srv/SpawnEntity", create_service(world.name)
        )
        assert client.wait_for_service(5.0)
        futures = []
        for i in range(REQUESTS):
            request = context.store.new("ros_gz_interfaces/srv/SpawnEntity_Request")
            factory = request.entity_factory
            factory.name, factory.sdf = f"crate_{i}", CRATE
            factory.pose.position.x = float(i)
            factory.pose.orientation.w = 1.0
            futures.append(client.call_async(request, timeout_s=20.0))
        # Nothing spins the server yet: every request waits in its queue, none is pushed out.
        deadline = time.monotonic() + 10.0
        while sum(f.done() for f in futures) == 0 and time.monotonic() < deadline:
            if len(server.world.models) == 0 and _queued(server) == REQUESTS:
                break
            time.sleep(0.01)
        assert [f for f in futures if f.done()] == [], "a request was answered unspun (dropped)"
        executor = SingleThreadedExecutor()
        executor.add_node(server.node)
        deadline = time.monotonic() + 20.0
        while not all(f.done() for f in futures) and time.monotonic() < deadline:
            executor.spin_once(timeout_s=0.05)
        executor.shutdown()
        assert all(f.done() for f in futures)
        assert [bool(f.result().success) for f in futures] == [True] * REQUESTS
        assert sorted(m.name for m in server.world.models) == sorted(
            f"crate_{i}" for i in range(REQUESTS)
        )
        server.close()
    finally:
        context.close()


def _queued(server: WorldServer) -> int:
    """Return how many requests the create service holds (read through the node's services)."""
    name = create_service(server.world.name)
    return sum(s._pending() for s in server.node.services if s.service_name == name)
