string name                            # component name
string type                            # system, actuator or sensor
bool is_async                          # runs in its own thread
uint16 rw_rate                         # read/write rate, Hz
string class_type                      # deprecated, kept for compatibility
string plugin_name                     # plugin that implements the component
lifecycle_msgs/State state             # lifecycle state
HardwareInterface[] command_interfaces
HardwareInterface[] state_interfaces
