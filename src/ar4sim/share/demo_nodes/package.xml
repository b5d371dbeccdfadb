<?xml version="1.0"?>
<package format="3">
  <name>demo_nodes</name>
  <version>0.1.0</version>
  <description>The talker and listener of ar4sim, as in ROS 2's demo_nodes_py: one publishes 'Hello World: N' on chatter, the other logs what it hears.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- The dependencies ROS 2's demo_nodes_py declares for running (exec_depend). -->
  <exec_depend>example_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
