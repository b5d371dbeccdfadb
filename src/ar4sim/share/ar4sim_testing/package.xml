<?xml version="1.0"?>
<package format="3">
  <name>ar4sim_testing</name>
  <version>0.1.0</version>
  <description>Small executables for ar4sim's launch tests and benchmarks: idle waits for shutdown, echo prints what it was started with, stubborn ignores shutdown for a while.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
