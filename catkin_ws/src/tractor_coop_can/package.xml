<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_can</name>
  <version>0.1.0</version>
  <description>CAN link to the tractor ECU: ISO 11783-7 style frame codec (29-bit J1939 identifiers), CAN driver interface with SocketCAN and an inter-process loopback bus, candump-format logger, and the ecu_stub node (simulated tractor ECU). The library has no ROS dependency; only the node uses roscpp.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>tractor_coop_core</depend>
  <depend>roscpp</depend>
  <depend>diagnostic_updater</depend>
  <depend>geometry_msgs</depend>
  <depend>tractor_coop_msgs</depend>
  <depend>tractor_coop_ros</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>can-utils</test_depend>
</package>
