<?xml version="1.0"?>
<package format="3">
  <name>moveit_ros_move_group</name>
  <version>0.1.0</version>
  <description>The move_group of ar4sim: motion planning, kinematics, state validity and trajectory execution for one arm in a planning scene that also holds every other arm of the running world.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- What MoveIt's move_group declares for running; ar4sim's Python stand-in needs none installed. -->
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>moveit_core</exec_depend>
  <exec_depend>moveit_msgs</exec_depend>
  <exec_depend>moveit_ros_planning</exec_depend>
  <exec_depend>moveit_kinematics</exec_depend>
  <exec_depend>moveit_planners_ompl</exec_depend>
  <exec_depend>moveit_simple_controller_manager</exec_depend>
  <exec_depend>control_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
