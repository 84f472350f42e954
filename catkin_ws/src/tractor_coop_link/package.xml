<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_link</name>
  <version>0.1.0</version>
  <description>Authenticated inter-robot link of tractor_coop over LCM: LCM types, HMAC-SHA256 envelope with replay protection, heartbeat and link watchdog, link statistics. The library has no ROS dependency; the link nodes (link_client, link_relay) and tractor_coop_link_ros wrap it for ROS.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>tractor_coop_core</depend>
  <!-- Debian: liblcm-dev, liblcm-bin (lcm-gen), libglib2.0-dev (lcm.pc requires glib-2.0) -->
  <depend>lcm</depend>
  <depend>libsodium-dev</depend>
  <depend>yaml-cpp</depend>
  <!-- the link nodes (nodes/) -->
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tractor_coop_msgs</depend>
  <depend>tractor_coop_ros</depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
</package>
