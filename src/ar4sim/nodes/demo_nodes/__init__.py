"""demo_nodes: the talker and listener of ROS 2's demo_nodes_py, on `chatter`."""
