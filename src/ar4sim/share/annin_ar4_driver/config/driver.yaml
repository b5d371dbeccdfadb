# Settings of the AR4 arm driver (Teensy board).
# calib_sequence: the calibration type digit, then the order in which the joints are calibrated.
calib_sequence: '0012345'
velocity_control_enabled: true
