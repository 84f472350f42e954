<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_core</name>
  <version>0.1.0</version>
  <description>ROS-free algorithms of tractor_coop: safety zones, coverage planning, vehicle plants, path tracking, formation control, turning cooperation, batch simulator.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>fcl</depend>
  <depend>ompl</depend>
  <depend>yaml-cpp</depend>
  <depend>gdal</depend>
  <depend>geos</depend>
  <depend>geographiclib</depend>
  <build_depend>libcairo2-dev</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
</package>
