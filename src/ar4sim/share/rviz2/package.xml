<?xml version="1.0"?>
<package format="3">
  <name>rviz2</name>
  <version>0.1.0</version>
  <description>The robot viewer of ar4sim, started as rviz2: a web page (viser) that shows every robot of the graph and prints its address; RViz's own display options are accepted and ignored.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- The dependencies ROS 2's rviz2 declares for running (depend, exec_depend);
       ar4sim's Python stand-in needs none of them installed. -->
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>rviz_common</exec_depend>
  <exec_depend>rviz_default_plugins</exec_depend>
  <exec_depend>rviz_ogre_vendor</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
