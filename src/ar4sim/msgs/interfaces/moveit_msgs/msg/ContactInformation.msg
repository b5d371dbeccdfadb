# One contact between two bodies of a planning scene.

std_msgs/Header header

# Where the bodies touch, and the direction of the contact
geometry_msgs/Point position
geometry_msgs/Vector3 normal

# How far one body goes into the other
float64 depth

# The two bodies and what kind each one is (one of the constants below)
string contact_body_1
uint32 body_type_1
string contact_body_2
uint32 body_type_2

uint32 ROBOT_LINK=0
uint32 WORLD_OBJECT=1
uint32 ROBOT_ATTACHED=2
