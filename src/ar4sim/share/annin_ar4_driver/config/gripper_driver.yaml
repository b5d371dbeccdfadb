# Settings of the AR4 servo gripper driver (Arduino board); servo angles in degrees.
use_overcurrent_protection: false
ACS712_version_current: 5
closed_servo_angle: 0
open_servo_angle: 35
