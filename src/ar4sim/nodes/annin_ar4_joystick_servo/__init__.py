"""`annin_ar4_joystick_servo`: Xbox teleoperation of AR4 arms through moveit_servo."""
