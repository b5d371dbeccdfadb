string name                                 # controller name
string state                                # unconfigured, inactive, active or finalized
string type                                 # plugin class, e.g. joint_trajectory_controller/JointTrajectoryController
bool is_async                               # runs in its own thread
uint16 update_rate                          # Hz
string[] claimed_interfaces                 # command interfaces it owns now
string[] required_command_interfaces        # command interfaces it needs
string[] required_state_interfaces          # state interfaces it needs
bool is_chainable                           # can export references to other controllers
bool is_chained                             # its references are claimed by another controller
string[] exported_state_interfaces          # only when chainable
string[] reference_interfaces               # only when chainable
ChainConnection[] chain_connections         # controllers it is chained to, with their references
