# What to add to a simulated world, and where.
string name
bool allow_renaming false
# One of sdf (the text, SDF or URDF), sdf_filename or clone_name.
string sdf
string sdf_filename
string clone_name
geometry_msgs/Pose pose
string relative_to "world"
