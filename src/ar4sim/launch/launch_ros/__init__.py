"""The launch_ros API: Node, namespaces, remaps, parameters, package look-ups."""
