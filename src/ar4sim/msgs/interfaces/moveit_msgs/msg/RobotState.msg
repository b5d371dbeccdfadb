# Joint values of a robot plus the objects attached to it; is_diff marks a partial update.

sensor_msgs/JointState joint_state
sensor_msgs/MultiDOFJointState multi_dof_joint_state
AttachedCollisionObject[] attached_collision_objects
bool is_diff
