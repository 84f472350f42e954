#include <gtest/gtest.h>

#include <cmath>

#include "tractor_coop_ros/Conversions.hpp"
#include "tractor_coop_ros/SimAcknowledger.hpp"

using namespace tractor_coop;
using namespace tractor_coop_ros;

TEST(Conversions, Pose2RoundTrip) {
  const Pose2 p{12.5, -3.25, 2.9};
  const Pose2 q = fromMessage(toMessage(p));
  EXPECT_EQ(q.x, p.x);
  EXPECT_EQ(q.y, p.y);
  EXPECT_EQ(q.yaw, p.yaw);
}

TEST(Conversions, YawSurvivesQuaternion) {
  for (double yaw : {-3.0, -1.2, 0.0, 0.7, 3.1}) {
    EXPECT_NEAR(yawOf(toPose3d({1.0, 2.0, yaw}).orientation), yaw, 1e-12);
  }
}

TEST(Conversions, PathHasEveryPointInOrder) {
  TractorRoute route;
  route.tractor_id = "rt1";
  Segment a, b;
  for (int i = 0; i < 3; ++i) a.points.push_back({double(i), 0.0, 0.0, 0.0, double(i)});
  for (int i = 0; i < 2; ++i) b.points.push_back({2.0, double(i + 1), M_PI / 2, 0.0, double(i)});
  route.segments = {a, b};
  const nav_msgs::Path path = toPath(route, "map", ros::Time(5.0));
  ASSERT_EQ(path.poses.size(), 5u);
  EXPECT_EQ(path.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(path.poses[2].pose.position.x, 2.0);
  EXPECT_DOUBLE_EQ(path.poses[4].pose.position.y, 2.0);
  EXPECT_NEAR(yawOf(path.poses[4].pose.orientation), M_PI / 2, 1e-12);
}

TEST(CycleTime, NominalWhileOnTimeActualWhenTheTimerFellBehind) {
  ros::TimerEvent ev;
  ev.current_expected = ros::Time(100.0);
  ev.current_real = ros::Time(100.03);  // within a period: the cycle is the nominal one
  EXPECT_EQ(cycleTime(ev, 0.1), ros::Time(100.0));
  // A respawned node whose timer began before its first /clock: roscpp's first callback still
  // expects 0.1 s while the clock says 141.6 s; that cycle is now, not long before the kill.
  ev.current_expected = ros::Time(0.1);
  ev.current_real = ros::Time(141.6);
  EXPECT_EQ(cycleTime(ev, 0.1), ros::Time(141.6));
}
