"""MoveIt Servo's `servo_node` on the graph (its logic lives in `ar4sim.servo`)."""
