"""Teleoperation logic: what a gamepad's `sensor_msgs/Joy` asks of an arm, without the graph.

`xbox` maps the axes and buttons of `joy_node`'s Xbox layout to a Cartesian twist, as the AR4
examples' `joystick_servo.py` does; `joystick` turns the stream of Joy messages into commands
(twist, pause, resume, gripper, reset, switch arm) for one of several arms. The node
`annin_ar4_joystick_servo joystick_servo.py` connects them to servo_node, the gripper
controller and move_group.
"""
