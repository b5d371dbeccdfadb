# AR4 mk3: joint limits (degrees, converted to radians by the !degrees tag) and link_6 length.
mesh_set: ar4_mk3
l6_length: 0.041
joint_limits:
  joint_1: {min: !degrees -170, max: !degrees 170}
  joint_2: {min: !degrees -42, max: !degrees 90}
  joint_3: {min: !degrees -89, max: !degrees 52}
  joint_4: {min: !degrees -180, max: !degrees 180}
  joint_5: {min: !degrees -105, max: !degrees 105}
  joint_6: {min: !degrees -180, max: !degrees 180}
