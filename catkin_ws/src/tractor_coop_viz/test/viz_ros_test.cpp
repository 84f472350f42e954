// Against the running simulation (viz_ros.test): the tf tree map -> rtN/base_link -> every URDF link resolves
// for both tractors without shared frame names, and coop_markers publishes zones, status and paths.
// Waits poll with deadlines; nothing sleeps for synchronisation.
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <urdf/model.h>

#include <set>

#include "tractor_coop_msgs/SafetyStatus.h"
#include "tractor_coop_viz/Markers.hpp"

namespace {

template <typename Done>
bool spinUntil(Done done, double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    if (done()) return true;
    ros::WallDuration(0.01).sleep();  // poll period, not a synchronisation sleep
  }
  return done();
}

std::vector<std::string> urdfLinks(const std::string& param) {
  std::string xml;
  EXPECT_TRUE(ros::param::get(param, xml)) << param;
  urdf::Model model;
  EXPECT_TRUE(model.initString(xml)) << param;
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::vector<std::string> names;
  for (const auto& l : links) names.push_back(l->name);
  return names;
}

TEST(Tf, EveryFrameOfBothTractorsResolvesToMap) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  std::set<std::string> seen;
  for (const std::string id : {"rt1", "rt2"}) {
    const auto links = urdfLinks("/" + id + "/robot_description");
    EXPECT_GE(links.size(), 8u) << id;
    for (const auto& link : links) {
      EXPECT_TRUE(seen.insert(link).second) << link << " is used by both tractors";
      std::string err;
      EXPECT_TRUE(buffer.canTransform("map", link, ros::Time(0), ros::Duration(20.0), &err)) << link << ": " << err;
    }
    for (const char* child : {"/implement", "/gnss", "/chassis"}) EXPECT_TRUE(seen.count(id + child)) << id + child;
  }
  // The implement is behind base_link (negative body x), the antenna above it.
  const auto imp = buffer.lookupTransform("rt1/base_link", "rt1/implement", ros::Time(0));
  EXPECT_LT(imp.transform.translation.x, -1.0);
  const auto gnss = buffer.lookupTransform("rt2/base_link", "rt2/gnss", ros::Time(0));
  EXPECT_GT(gnss.transform.translation.z, 2.0);
}

TEST(Markers, ZonesStatusAndPathsForBothTractors) {
  ros::NodeHandle nh;
  visualization_msgs::MarkerArray last;
  tractor_coop_msgs::SafetyStatus safety;
  bool have_safety = false;
  int paths = 0;
  auto ms = nh.subscribe<visualization_msgs::MarkerArray>("markers", 5, [&](const auto& m) { last = *m; });
  auto ss = nh.subscribe<tractor_coop_msgs::SafetyStatus>("safety_status", 5, [&](const auto& m) {
    safety = *m;
    have_safety = true;
  });
  auto p1 = nh.subscribe<nav_msgs::Path>("rt1/planned_path", 1, [&](const auto& p) { paths += p->poses.size() > 100; });
  auto p2 = nh.subscribe<nav_msgs::Path>("rt2/planned_path", 1, [&](const auto& p) { paths += p->poses.size() > 100; });
  auto count = [&](const std::string& ns) {
    int n = 0;
    for (const auto& m : last.markers) n += m.ns == ns;
    return n;
  };
  // Both tractors' zones and a safety status drawn into them.
  ASSERT_TRUE(spinUntil([&] { return have_safety && count("zone_outline") == 2 && paths == 2 && count("link") == 1; }, 30.0))
      << "zones " << count("zone_outline") << ", paths " << paths << ", safety " << have_safety;
  EXPECT_EQ(count("tractor_status"), 2);
  EXPECT_EQ(count("distance"), 1);
  EXPECT_EQ(count("swaths"), 12);  // the paper field of config/scenarios/adjacent_rectangle.yaml
  EXPECT_EQ(last.markers.front().action, visualization_msgs::Marker::DELETEALL);
  for (const auto& m : last.markers) {
    if (m.ns != "zone_outline") continue;
    // The server publishes a fresh status each cycle; the marker must carry a zone colour, never the grey.
    EXPECT_FALSE(m.color.r == tractor_coop_viz::unknownZoneColour().r && m.color.g == tractor_coop_viz::unknownZoneColour().g);
    EXPECT_EQ(m.points.size(), 5u);  // rectangle model: closed outline of 4 corners
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "viz_ros_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
