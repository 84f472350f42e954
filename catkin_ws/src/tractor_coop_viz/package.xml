<?xml version="1.0"?>
<package format="2">
  <name>tractor_coop_viz</name>
  <version>0.1.0</version>
  <description>Visualisation of tractor_coop: rviz markers of the plan, trajectories, safety zones and link status; an offscreen librviz snapshot tool.</description>
  <maintainer email="dev@tractor-coop.invalid">tractor_coop developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>tractor_coop_core</depend>
  <depend>tractor_coop_msgs</depend>
  <depend>tractor_coop_ros</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <build_depend>rviz</build_depend>
  <exec_depend>rviz</exec_depend>
  <build_depend>urdf</build_depend>
  <exec_depend>urdf</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <!-- The rostests run launch/sim_pair.launch: every node of the simulation. -->
  <test_depend>tractor_coop_can</test_depend>
  <test_depend>tractor_coop_nav</test_depend>
  <test_depend>tractor_coop_link</test_depend>
  <test_depend>tractor_coop_server</test_depend>
  <test_depend>tractor_coop_sim</test_depend>
  <test_depend>gtest</test_depend>
</package>
