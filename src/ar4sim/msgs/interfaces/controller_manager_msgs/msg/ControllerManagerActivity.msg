# Published when a controller or hardware component changes lifecycle state.

std_msgs/Header header

# Lifecycle state of every controller.
NamedLifecycleState[] controllers

# Lifecycle state of every hardware component.
NamedLifecycleState[] hardware_components
