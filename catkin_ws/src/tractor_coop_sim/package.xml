<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_sim</name>
  <version>0.1.0</version>
  <description>Simulation infrastructure of tractor_coop: the lock-step sim clock, scenario runner, metrics recorder.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>geometry_msgs</depend>
  <depend>roscpp</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tractor_coop_core</depend>
  <depend>tractor_coop_msgs</depend>
  <depend>tractor_coop_ros</depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>gtest</test_depend>
</package>
