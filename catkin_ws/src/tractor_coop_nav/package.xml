<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_nav</name>
  <version>0.1.0</version>
  <description>The navigator of one robot tractor: follows its planned route through the CAN link to the tractor ECU.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>diagnostic_updater</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tractor_coop_core</depend>
  <depend>tractor_coop_can</depend>
  <depend>tractor_coop_msgs</depend>
  <depend>tractor_coop_ros</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
</package>
