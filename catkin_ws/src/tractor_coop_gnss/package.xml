<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_gnss</name>
  <version>0.1.0</version>
  <description>GNSS/IMU input of a robot tractor: sensor_msgs/NavSatFix and sensor_msgs/Imu to the base_link pose in the field's map frame (GeographicLib LocalCartesian around a surveyed datum, antenna lever arm removed), with fix-quality checks that stop the tractor on a degraded fix.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>geographiclib</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>tractor_coop_core</depend>
  <depend>tractor_coop_ros</depend>
  <test_depend>gtest</test_depend>
  <test_depend>tractor_coop_link</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>tractor_coop_msgs</test_depend>
  <test_depend>tractor_coop_sim</test_depend>
</package>
