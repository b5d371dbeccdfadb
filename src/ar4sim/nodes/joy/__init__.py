"""The joy package's `joy_node` and `game_controller_node` on the graph (logic: `ar4sim.joy`)."""
