<!-- The XML form of features.launch.py. ROS 2's XML has no tag for event handlers
     (OnExecutionComplete, UnregisterEventHandler) nor for LaunchConfigurationNotEquals:
     `if="$(not-equals …)"` is its way to say the latter. -->
<launch>
  <arg name="arm" default="left" description="which arm the messages are about">
    <choice value="left"/>
    <choice value="right"/>
  </arg>
  <log message="greeting: $(file-content $(dirname)/greeting.txt)"/>
  <log message="side: $(if $(not-equals $(var arm) left) 'not the left arm' 'the left arm')"/>
  <log message="to the right arm only" if="$(not-equals $(var arm) left)"/>
  <executable cmd="python3 -c &quot;print('worker ran')&quot;" name="worker" output="screen"/>
</launch>
