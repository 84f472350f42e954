<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_server</name>
  <version>0.1.0</version>
  <description>Cooperation server of tractor_coop (runs on RT2): RT1's state over the authenticated LCM link, RT2's locally, the core's turning cooperation at a fixed rate, commands to both tractors and the safety status.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>diagnostic_updater</depend>
  <depend>tractor_coop_core</depend>
  <depend>tractor_coop_link</depend>
  <depend>tractor_coop_msgs</depend>
  <depend>tractor_coop_ros</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
</package>
