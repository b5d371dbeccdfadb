# AR4 mk2: joint limits (degrees, converted to radians by the !degrees tag) and link_6 length.
mesh_set: ar4
l6_length: 0.03625
joint_limits:
  joint_1: {min: !degrees -170, max: !degrees 170}
  joint_2: {min: !degrees -42, max: !degrees 90}
  joint_3: {min: !degrees -89, max: !degrees 52}
  joint_4: {min: !degrees -165, max: !degrees 165}
  joint_5: {min: !degrees -105, max: !degrees 105}
  joint_6: {min: !degrees -155, max: !degrees 155}
