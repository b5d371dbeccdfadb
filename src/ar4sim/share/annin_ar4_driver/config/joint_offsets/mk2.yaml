# Calibration offsets of AR4 mk2, in degrees, one per arm joint.
joint_1: 170.0
joint_2: -42.0
joint_3: -89.0
joint_4: -165.0
joint_5: -105.0
joint_6: -155.0
