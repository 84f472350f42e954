<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_ros</name>
  <version>0.1.0</version>
  <description>Thin ROS bridges shared by the tractor_coop nodes: parameter reading with validation, node entry point, message conversions.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>tractor_coop_core</depend>
  <depend>tractor_coop_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>
