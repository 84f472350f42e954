// Round trips of the link nodes' conversions: CooperationCommand <-> CoopCommand msg <-> coop_command_t,
// TractorState <-> tractor_state_t, and the link statistics as a DiagnosticStatus.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "tractor_coop_link_ros/Conversions.hpp"

namespace {

using tractor_coop::CooperationCommand;
using tractor_coop_lcm::coop_command_t;
using tractor_coop_lcm::tractor_state_t;
namespace tl = tractor_coop_link_ros;

constexpr double kInf = std::numeric_limits<double>::infinity();

void expectSame(const CooperationCommand& a, const CooperationCommand& b) {
  EXPECT_EQ(a.stop, b.stop);
  ASSERT_EQ(a.speed_setpoint.has_value(), b.speed_setpoint.has_value());
  if (a.speed_setpoint) {
    EXPECT_EQ(*a.speed_setpoint, *b.speed_setpoint);
  }
  EXPECT_EQ(a.speed_limit, b.speed_limit);
  EXPECT_EQ(a.skip_turn_step, b.skip_turn_step);
  EXPECT_EQ(a.wait_reason, b.wait_reason);
}

TEST(LinkConversions, CommandRoundTripsThroughLcmAndMessage) {
  CooperationCommand held;
  held.stop = true;
  held.speed_limit = 0.97;
  held.wait_reason = "zone distance 0.31 m < 0.50 m";
  CooperationCommand formation;
  formation.speed_setpoint = 0.8125;
  formation.speed_limit = kInf;
  CooperationCommand skip;
  skip.skip_turn_step = true;
  skip.speed_setpoint = 0.0;
  for (const CooperationCommand& c : {held, formation, skip, CooperationCommand{}}) {
    const coop_command_t wire = tl::toLcm(c, 123456789);
    EXPECT_EQ(wire.stamp_ns, 123456789);
    expectSame(tl::fromLcm(wire, false), c);
    expectSame(tl::fromMessage(tl::toMessage(c, "rt1", ros::Time(5, 0))), c);
  }
}

TEST(LinkConversions, EmptySetpointTravelsAsNanAndMeansPlanSpeed) {
  const CooperationCommand c;
  const coop_command_t wire = tl::toLcm(c, 1);
  EXPECT_TRUE(std::isnan(wire.target_speed));
  EXPECT_TRUE(std::isinf(wire.speed_limit));
  EXPECT_EQ(wire.action, +coop_command_t::ACTION_RESUME);
  EXPECT_EQ(wire.skip_turn_state, 0);
  EXPECT_FALSE(tl::fromLcm(wire, true).speed_setpoint.has_value());
  EXPECT_TRUE(std::isnan(tl::toMessage(c, "rt2", ros::Time(1, 0)).speed_setpoint));
}

TEST(LinkConversions, StopSkipAndActionNoneMapping) {
  CooperationCommand c;
  c.stop = true;
  c.skip_turn_step = true;
  const coop_command_t wire = tl::toLcm(c, 1);
  EXPECT_EQ(wire.action, +coop_command_t::ACTION_STOP);
  EXPECT_EQ(wire.skip_turn_state, 7);
  coop_command_t none = wire;
  none.action = coop_command_t::ACTION_NONE;
  EXPECT_TRUE(tl::fromLcm(none, true).stop);    // keeps the receiver's state
  EXPECT_FALSE(tl::fromLcm(none, false).stop);
  none.skip_turn_state = 5;                      // only step 7 can be skipped
  EXPECT_FALSE(tl::fromLcm(none, false).skip_turn_step);
}

TEST(LinkConversions, BrokenLimitMeansStandStillAndLongReasonIsCut) {
  coop_command_t wire = tl::toLcm(CooperationCommand{}, 1);
  wire.speed_limit = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(tl::fromLcm(wire, false).speed_limit, 0.0);
  wire.speed_limit = -1.0;
  EXPECT_EQ(tl::fromLcm(wire, false).speed_limit, 0.0);
  CooperationCommand c;
  c.wait_reason = std::string(100, 'x');
  EXPECT_EQ(tl::fromLcm(tl::toLcm(c, 1), false).wait_reason, std::string(47, 'x'));
}

TEST(LinkConversions, StateRoundTripKeepsWhatTheWireCarries) {
  tractor_coop_msgs::TractorState m;
  m.header.stamp = ros::Time(12, 345);
  m.pose.x = 10.5;
  m.pose.y = -3.25;
  m.pose.theta = 1.5;
  m.speed = -0.4;
  m.pass_index = 3;
  m.turn_state = 7;
  m.d1 = 2.5;
  m.stopped = true;
  m.route_done = false;
  const tractor_state_t wire = tl::toLcm(m, true);
  EXPECT_EQ(wire.flags & tractor_state_t::FLAG_LINK_LOST, +tractor_state_t::FLAG_LINK_LOST);
  EXPECT_EQ(wire.flags & tractor_state_t::FLAG_STOPPED, +tractor_state_t::FLAG_STOPPED);
  EXPECT_EQ(wire.flags & tractor_state_t::FLAG_ROUTE_DONE, 0);
  EXPECT_TRUE(std::isnan(wire.d2));
  const tractor_coop_msgs::TractorState back = tl::fromLcm(wire, "rt1", "map");
  EXPECT_EQ(back.header.stamp, m.header.stamp);
  EXPECT_EQ(back.tractor_id, "rt1");
  EXPECT_EQ(back.header.frame_id, "map");
  EXPECT_EQ(back.pose.x, m.pose.x);
  EXPECT_EQ(back.pose.y, m.pose.y);
  EXPECT_EQ(back.pose.theta, m.pose.theta);
  EXPECT_EQ(back.speed, m.speed);
  EXPECT_EQ(back.pass_index, 3);
  EXPECT_EQ(back.turn_state, 7);
  EXPECT_EQ(back.d1, 2.5);
  EXPECT_TRUE(back.stopped);
  EXPECT_FALSE(back.route_done);
  EXPECT_EQ(back.status, tl::kLinkLostReason);
  const tractor_coop::TractorObservation o = tl::toObservation(back);
  EXPECT_EQ(o.turn_state, 7);
  EXPECT_EQ(o.pass_index, 3);
  EXPECT_EQ(o.speed, -0.4);
}

TEST(LinkConversions, PredictionFieldsReachTheObservationOnlyWhenFilled) {
  tractor_coop_msgs::TractorState m;
  m.pass_end.x = 1.0;
  m.curvature = 0.25;
  m.has_prediction = true;
  m.intended_speed = -0.9;
  m.stop_distance = 3.5;
  m.rollout_distance = 0.75;
  m.rest_distance = 0.6;
  const tractor_state_t wire = tl::toLcm(m, false);
  EXPECT_EQ(wire.flags & tractor_state_t::FLAG_PREDICTION, +tractor_state_t::FLAG_PREDICTION);
  const tractor_coop::TractorObservation o = tl::toObservation(tl::fromLcm(wire, "rt1", "map"));
  EXPECT_EQ(o.curvature, 0.25);
  EXPECT_EQ(o.intended_speed, -0.9);
  EXPECT_EQ(o.stop_distance, 3.5);
  EXPECT_EQ(o.rollout_distance, 0.75);
  EXPECT_EQ(o.rest_distance, 0.6);
  // A sender without the fields (has_prediction false) leaves them unknown, not zero.
  m.has_prediction = false;
  const tractor_coop::TractorObservation u = tl::toObservation(tl::fromLcm(tl::toLcm(m, false), "rt1", "map"));
  EXPECT_TRUE(std::isnan(u.intended_speed));
  EXPECT_TRUE(std::isinf(u.stop_distance));
  EXPECT_TRUE(std::isinf(u.rollout_distance));
  EXPECT_TRUE(std::isinf(u.rest_distance));
  EXPECT_EQ(u.curvature, 0.0);
}

TEST(LinkConversions, DiagnosticCarriesStateLatencyAndEveryDropReason) {
  tractor_coop::LinkStats s;
  s.self_id = "rt1";
  s.peer_id = "rt2";
  s.link_state = "lost";
  s.rtt_mean_s = 0.002;
  s.dropped[static_cast<int>(tractor_coop::DropReason::BadTag)] = 17;
  s.heartbeat_age_max_s = 0.125;
  s.datagrams.received = 30;
  s.datagrams.accepted = 20;
  s.datagrams.own_echo = 5;
  s.datagrams.dropped[static_cast<int>(tractor_coop::UdpmDrop::BadFragment)] = 3;
  s.datagrams.dropped[static_cast<int>(tractor_coop::UdpmDrop::UnknownChannel)] = 2;
  const diagnostic_msgs::DiagnosticStatus d = tl::toDiagnostic(s, "link");
  EXPECT_EQ(d.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  std::map<std::string, std::string> values;
  for (const auto& kv : d.values) values[kv.key] = kv.value;
  EXPECT_EQ(values.at("link_state"), "lost");
  EXPECT_EQ(values.at("dropped_bad_tag"), "17");
  EXPECT_EQ(values.at("dropped_total"), "17");
  EXPECT_EQ(values.at("latency_one_way_est_s"), "0.001");
  for (int r = 0; r < tractor_coop::kDropReasonCount; ++r)
    EXPECT_EQ(values.count(std::string("dropped_") + tractor_coop::dropReasonName(static_cast<tractor_coop::DropReason>(r))), 1u);
  EXPECT_EQ(values.at("heartbeat_age_max_s"), "0.125");
  EXPECT_EQ(values.at("udpm_received"), "30");
  EXPECT_EQ(values.at("udpm_accepted"), "20");
  EXPECT_EQ(values.at("udpm_own_echo"), "5");
  EXPECT_EQ(values.at("udpm_dropped_bad_fragment"), "3");
  EXPECT_EQ(values.at("udpm_dropped_unknown_channel"), "2");
  EXPECT_EQ(values.at("udpm_dropped_total"), "5");
  for (int r = 0; r < tractor_coop::kUdpmDropCount; ++r)
    EXPECT_EQ(values.count(std::string("udpm_dropped_") + tractor_coop::udpmDropName(static_cast<tractor_coop::UdpmDrop>(r))), 1u);
  s.link_state = "healthy";
  EXPECT_EQ(tl::toDiagnostic(s, "link").level, diagnostic_msgs::DiagnosticStatus::OK);
  s.link_state = "recovering";
  EXPECT_EQ(tl::toDiagnostic(s, "link").level, diagnostic_msgs::DiagnosticStatus::WARN);
}

}  // namespace
