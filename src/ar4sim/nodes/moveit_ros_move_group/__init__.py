"""The `move_group` node of MoveIt, over ar4sim.planning."""
