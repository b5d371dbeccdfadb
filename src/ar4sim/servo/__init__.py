"""MoveIt Servo's logic without the graph: real-time jogging of one planning group.

Parameters, the command → joint step (Jacobian, singularity and joint-limit scaling), smoothing,
collision scaling, the halt on stale commands and the output window; the `servo_node` of
`ar4sim.nodes.moveit_servo` puts it on the graph.
"""
