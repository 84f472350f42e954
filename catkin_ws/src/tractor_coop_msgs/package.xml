<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_msgs</name>
  <version>0.1.0</version>
  <description>ROS messages of tractor_coop: tractor state, cooperation commands, safety status.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
