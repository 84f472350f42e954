// Navigator stand-in for the ecu_stub rostest: commands over the loopback bus, watches the node's
// pose topics and the ECU's CAN status. Waits poll with timeouts; nothing relies on a sleep.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tractor_coop_msgs/EcuStatus.h>

#include <functional>

#include "tractor_coop_can/FrameDecoder.hpp"
#include "tractor_coop_can/IsoMessages.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"

using namespace tractor_coop::can;
using namespace std::chrono_literals;

namespace {

struct Navigator {
  std::unique_ptr<LoopbackCanDriver> bus;
  FrameDecoder decoder{DecoderOptions{kNavigatorAddress, {kTractorEcuAddress}, {}}};
  geometry_msgs::PoseStamped truth, gnss;
  int truth_count = 0, gnss_count = 0;
  std::optional<WheelBasedSpeedDistance> wheel;
  std::optional<MachineSelectedSpeed> selected;
  std::optional<GuidanceMachineInfo> info;
  std::optional<tractor_coop_msgs::EcuStatus> status;
  double curvature = 0.0, speed = 0.0;
  bool commanding = false;

  void commandOnce() {
    bus->send(encodeFrame(GuidanceSystemCommand{curvature, CurvatureCommandStatus::kIntendedToSteer},
                          {kNavigatorAddress, kTractorEcuAddress, {}}));
    bus->send(encodeFrame(MachineSelectedSpeedCommand{speed, 2.0, MachineDirection::kForward},
                          {kNavigatorAddress, kGlobalAddress, {}}));
  }
  void drainBus() {
    can_frame f{};
    while (bus->receive(f, 0ms)) {
      const DecodeResult r = decoder.decode(f);
      if (!r.ok()) continue;
      if (const auto* w = std::get_if<WheelBasedSpeedDistance>(&r.frame->message)) wheel = *w;
      if (const auto* m = std::get_if<MachineSelectedSpeed>(&r.frame->message)) selected = *m;
      if (const auto* i = std::get_if<GuidanceMachineInfo>(&r.frame->message)) info = *i;
    }
  }
  // Spins at 10 Hz (commanding if enabled) until `done` or the wall-clock timeout.
  bool runUntil(const std::function<bool()>& done, double timeout_s) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    ros::WallRate rate(10.0);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      if (commanding) commandOnce();
      ros::spinOnce();
      drainBus();
      if (done()) return true;
      rate.sleep();  // the command period, not a synchronisation wait
    }
    return false;
  }
};

}  // namespace

TEST(EcuStubNode, DrivesFromCanCommandsAndStopsWhenTheyStop) {
  ros::NodeHandle nh, pnh("~");
  LoopbackOptions o;
  o.directory = pnh.param<std::string>("bus_directory", o.directory);
  Navigator nav;
  nav.bus = std::make_unique<LoopbackCanDriver>(pnh.param<std::string>("bus", "ecu_stub_rostest"), o);
  nav.bus->open();
  auto truth_sub = nh.subscribe<geometry_msgs::PoseStamped>("ground_truth/pose", 10, [&](const auto& m) {
    nav.truth = *m;
    ++nav.truth_count;
  });
  auto gnss_sub = nh.subscribe<geometry_msgs::PoseStamped>("gnss/pose", 10, [&](const auto& m) {
    nav.gnss = *m;
    ++nav.gnss_count;
  });
  auto status_sub = nh.subscribe<tractor_coop_msgs::EcuStatus>("ecu/status", 10, [&](const auto& m) { nav.status = *m; });
  // The node reports over CAN and publishes poses even before any command.
  ASSERT_TRUE(nav.runUntil([&] { return nav.truth_count > 0 && nav.gnss_count > 0 && nav.wheel && nav.status; }, 30.0));
  EXPECT_TRUE(nav.status->commands_lost);
  EXPECT_TRUE(nav.status->holding);
  EXPECT_EQ(nav.status->reason, "commands lost");
  EXPECT_TRUE(nav.status->last_valid_command.isZero());
  EXPECT_NEAR(nav.truth.pose.position.x, 10.0, 1e-9);
  EXPECT_NEAR(nav.truth.pose.position.y, 5.0, 1e-9);
  EXPECT_EQ(nav.truth.header.frame_id, "map");
  ASSERT_TRUE(nav.info.has_value());
  EXPECT_EQ(nav.info->steering_readiness, BitState::kOff);  // holding: no commands yet
  // The machine selected speed (default on, source wheel-based: no radar) says why it does not move.
  ASSERT_TRUE(nav.selected.has_value());
  EXPECT_EQ(nav.selected->source, SpeedSource::kWheelBased);
  EXPECT_EQ(nav.selected->exit_reason_code, 5);  // remote command timeout
  EXPECT_EQ(nav.selected->limit_status, LimitStatus::kOperatorLimited);

  // Left turn at 1 m/s: after the 1.8 s dead time the tractor moves forward and to the left.
  nav.curvature = 0.1;
  nav.speed = 1.0;
  nav.commanding = true;
  ASSERT_TRUE(nav.runUntil([&] { return nav.truth.pose.position.x > 11.0; }, 60.0));
  EXPECT_GT(nav.truth.pose.position.y, 5.0);
  EXPECT_NEAR(nav.gnss.pose.position.x, nav.truth.pose.position.x, 0.5);  // RTK noise 2.5 cm, 0.1 s apart
  ASSERT_TRUE(nav.wheel.has_value());
  EXPECT_GT(nav.wheel->speed, 0.1);
  EXPECT_GT(nav.selected->speed, 0.1);
  EXPECT_EQ(nav.info->steering_readiness, BitState::kOn);
  ASSERT_TRUE(nav.runUntil([&] { return !nav.status->holding; }, 10.0));
  EXPECT_FALSE(nav.status->commands_lost);
  EXPECT_EQ(nav.status->reason, "");
  EXPECT_FALSE(nav.status->last_valid_command.isZero());
  EXPECT_GT(nav.status->frames_received, 0u);
  EXPECT_EQ(nav.status->frames_rejected, 0u);

  // Commands stop: after 300 ms the ECU stops the tractor, reported over CAN as speed 0.
  nav.commanding = false;
  ASSERT_TRUE(nav.runUntil([&] { return nav.wheel && nav.wheel->speed == 0.0; }, 30.0));
  EXPECT_EQ(nav.info->steering_readiness, BitState::kOff);
  ASSERT_TRUE(nav.runUntil([&] { return nav.status->commands_lost; }, 10.0));
  EXPECT_EQ(nav.status->reason, "commands lost");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "ecu_stub_rostest");
  return RUN_ALL_TESTS();
}
