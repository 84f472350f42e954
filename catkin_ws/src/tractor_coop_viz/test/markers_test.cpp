// Marker building and route playback without a ROS master: plain functions on messages.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/safety/CircleZone.hpp"
#include "tractor_coop_core/safety/RectangleZone.hpp"
#include "tractor_coop_viz/CoopMarkers.hpp"
#include "tractor_coop_viz/Markers.hpp"

namespace tv = tractor_coop_viz;
namespace tc = tractor_coop;
using visualization_msgs::Marker;

namespace {

tc::Plan paperPlan() { return tc::planFormation(tc::Field::rectangle(100.0, 12, 2.2, 7.0), tc::PlanOptions{}); }

tc::TractorFootprint footprint(double w, double f, double r) {
  tc::TractorFootprint fp;
  fp.l_width = w;
  fp.l_front = f;
  fp.l_rear = r;
  return fp;
}

tractor_coop_msgs::TractorState stateAt(const std::string& id, double x, double y, double yaw, int segment) {
  tractor_coop_msgs::TractorState s;
  s.tractor_id = id;
  s.pose.x = x;
  s.pose.y = y;
  s.pose.theta = yaw;
  s.segment_index = segment;
  return s;
}

tv::MarkerInputs inputs(const tc::Plan* plan) {
  tv::MarkerInputs in;
  in.plan = plan;
  tv::TractorView a{"rt1", footprint(2.3, 3.0, 2.7), tv::tractorColour(0), std::nullopt};
  tv::TractorView b{"rt2", footprint(2.3, 3.3, 2.4), tv::tractorColour(1), std::nullopt};
  in.tractors = {a, b};
  return in;
}

tractor_coop_msgs::SafetyStatus status(const std::string& model, double zone_distance, double limit, bool link_ok) {
  tractor_coop_msgs::SafetyStatus s;
  s.model = model;
  s.zone_distance = zone_distance;
  s.zone_limit = limit;
  s.antenna_distance = 7.25;
  s.link_ok = link_ok;
  s.coop_step = 2;
  s.rt2_wait_reason = "zone 0.3 m < 0.5 m";
  return s;
}

std::vector<Marker> inNamespace(const std::vector<Marker>& all, const std::string& ns) {
  std::vector<Marker> out;
  for (const auto& m : all)
    if (m.ns == ns) out.push_back(m);
  return out;
}

bool sameColour(const std_msgs::ColorRGBA& a, const std_msgs::ColorRGBA& b) {
  return std::abs(a.r - b.r) < 1e-6 && std::abs(a.g - b.g) < 1e-6 && std::abs(a.b - b.b) < 1e-6;
}

}  // namespace

TEST(ZoneColour, RedAtOrBelowLimitYellowJustAboveGreenFarAway) {
  const auto below = tv::zoneColour(0.3, 0.5, 2.0);
  const auto at = tv::zoneColour(0.5, 0.5, 2.0);
  const auto just = tv::zoneColour(0.51, 0.5, 2.0);
  const auto far = tv::zoneColour(10.0, 0.5, 2.0);
  EXPECT_GT(below.r, 0.9f);
  EXPECT_LT(below.g, 0.2f);
  EXPECT_TRUE(sameColour(below, at));
  EXPECT_GT(just.r, 0.9f);  // yellow: red and green both high
  EXPECT_GT(just.g, 0.8f);
  EXPECT_LT(far.r, 0.2f);
  EXPECT_GT(far.g, 0.8f);
  EXPECT_TRUE(sameColour(tv::zoneColour(std::nan(""), 0.5, 2.0), below));  // unknown is never "safe"
}

TEST(SwathState, PendingInWorkDoneFollowTheSegmentIndex) {
  auto s = stateAt("rt1", 0, 0, 0, 2);
  EXPECT_EQ(tv::swathState(0, s), tv::SwathState::Done);
  EXPECT_EQ(tv::swathState(2, s), tv::SwathState::InWork);
  EXPECT_EQ(tv::swathState(4, s), tv::SwathState::Pending);
  EXPECT_EQ(tv::swathState(4, std::nullopt), tv::SwathState::Pending);
  s.route_done = true;
  EXPECT_EQ(tv::swathState(4, s), tv::SwathState::Done);
}

TEST(Markers, SwathsColouredByTheirTractorsProgressWithOrderNumbers) {
  const auto plan = paperPlan();
  auto in = inputs(&plan);
  // RT1 on its second pass (segment 2): its first pass is done, its second in work, the rest pending.
  in.tractors[0].state = stateAt("rt1", 50, 20, 0, 2);
  const auto& rt1 = plan.route("rt1");
  ASSERT_EQ(rt1.segments[0].kind, tc::Segment::Kind::Pass);
  ASSERT_EQ(rt1.segments[2].kind, tc::Segment::Kind::Pass);
  const auto markers = tv::swathMarkers(in, tv::MarkerStyle{});
  const auto boxes = inNamespace(markers, "swaths");
  ASSERT_EQ(boxes.size(), plan.field.swaths().size());
  EXPECT_TRUE(sameColour(boxes[rt1.segments[0].swath].color, tv::swathColour(tv::SwathState::Done)));
  EXPECT_TRUE(sameColour(boxes[rt1.segments[2].swath].color, tv::swathColour(tv::SwathState::InWork)));
  EXPECT_TRUE(sameColour(boxes[rt1.segments[4].swath].color, tv::swathColour(tv::SwathState::Pending)));
  // RT2 has no state yet: all its swaths pending.
  EXPECT_TRUE(sameColour(boxes[plan.route("rt2").segments[0].swath].color, tv::swathColour(tv::SwathState::Pending)));
  // Swath boxes are one swath wide (less the drawing gap) and as long as the swath.
  const auto& sw = plan.field.swaths()[0];
  EXPECT_NEAR(boxes[0].scale.x, sw.length(), 1e-9);
  EXPECT_NEAR(boxes[0].scale.y, 0.95 * 2.2, 1e-9);
  const auto texts = inNamespace(markers, "swath_order");
  std::set<std::string> labels;
  for (const auto& t : texts) labels.insert(t.text);
  EXPECT_TRUE(labels.count("rt1 1"));
  EXPECT_TRUE(labels.count("rt2 6"));
  EXPECT_EQ(inNamespace(markers, "field").size(), 1u);
}

TEST(Markers, RectangleZoneCornersAreTheSafetyModels) {
  auto in = inputs(nullptr);
  in.tractors[0].state = stateAt("rt1", 10, 5, 0.3, 0);
  in.tractors[1].state = stateAt("rt2", 0, 5, -0.2, 0);
  in.safety = status("rectangle", 3.0, 0.5, true);
  const auto zones = tv::zoneMarkers(in, tv::MarkerStyle{});
  const auto outlines = inNamespace(zones, "zone_outline");
  ASSERT_EQ(outlines.size(), 2u);
  // In the tractor's frame, moved by tf: the safety model's corners of a zone at the origin.
  EXPECT_EQ(outlines[0].header.frame_id, "rt1/base_link");
  EXPECT_EQ(outlines[1].header.frame_id, "rt2/base_link");
  EXPECT_TRUE(outlines[0].frame_locked);
  const auto zone = tc::RectangleZone::fromPose({0, 0, 0}, footprint(2.3, 3.0, 2.7));
  ASSERT_EQ(outlines[0].points.size(), 5u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(outlines[0].points[i].x, zone.corners[i].x(), 1e-9);
    EXPECT_NEAR(outlines[0].points[i].y, zone.corners[i].y(), 1e-9);
    EXPECT_GT(outlines[0].points[i].z, 2.68);  // above RT2's 2.68 m body: not hidden under the model seen from above
  }
  EXPECT_TRUE(sameColour(outlines[0].color, tv::zoneColour(3.0, 0.5, 2.0)));
  EXPECT_EQ(inNamespace(zones, "zone_fill")[0].points.size(), 6u);  // two triangles
}

TEST(Markers, CircleZoneHasTheEq1Radius) {
  auto in = inputs(nullptr);
  in.tractors[1].state = stateAt("rt2", 4, -2, 1.0, 0);
  in.safety = status("circle", -0.4, 0.0, true);
  const auto outlines = inNamespace(tv::zoneMarkers(in, tv::MarkerStyle{}), "zone_outline");
  ASSERT_EQ(outlines.size(), 1u);  // only the tractor with a state
  const double r = tc::circleRadius(footprint(2.3, 3.3, 2.4));
  EXPECT_EQ(outlines[0].header.frame_id, "rt2/base_link");
  for (const auto& p : outlines[0].points) EXPECT_NEAR(std::hypot(p.x, p.y), r, 1e-9);
  EXPECT_TRUE(sameColour(outlines[0].color, tv::zoneColour(-0.4, 0.0, 2.0)));  // overlap: red
}

TEST(Markers, ZonesGreyWithoutSafetyStatus) {
  auto in = inputs(nullptr);
  in.tractors[0].state = stateAt("rt1", 0, 0, 0, 0);
  const auto outlines = inNamespace(tv::zoneMarkers(in, tv::MarkerStyle{}), "zone_outline");
  ASSERT_EQ(outlines.size(), 1u);
  EXPECT_TRUE(sameColour(outlines[0].color, tv::unknownZoneColour()));
}

TEST(Markers, DistanceLineAndTextStatusAndLink) {
  auto in = inputs(nullptr);
  in.tractors[0].state = stateAt("rt1", 0, 0, 0, 0);
  in.tractors[0].state->turn_state = 5;
  in.tractors[1].state = stateAt("rt2", 6, 4, 0, 0);
  in.safety = status("rectangle", 1.25, 0.5, false);
  const auto d = tv::distanceMarkers(in, tv::MarkerStyle{});
  const auto line = inNamespace(d, "distance");
  ASSERT_EQ(line.size(), 1u);
  ASSERT_EQ(line[0].points.size(), 2u);
  EXPECT_DOUBLE_EQ(line[0].points[1].x, 6.0);
  const auto text = inNamespace(d, "distance_text");
  ASSERT_EQ(text.size(), 1u);
  EXPECT_NE(text[0].text.find("antennas 7.2"), std::string::npos) << text[0].text;
  EXPECT_NE(text[0].text.find("zones 1.25 m"), std::string::npos) << text[0].text;

  const auto s = tv::statusMarkers(in, tv::MarkerStyle{});
  const auto per_tractor = inNamespace(s, "tractor_status");
  ASSERT_EQ(per_tractor.size(), 2u);
  EXPECT_NE(per_tractor[0].text.find("RT1 T_F=5"), std::string::npos) << per_tractor[0].text;
  EXPECT_EQ(per_tractor[0].text.find("wait"), std::string::npos);
  EXPECT_NE(per_tractor[1].text.find("wait: zone 0.3 m < 0.5 m"), std::string::npos) << per_tractor[1].text;
  const auto link = inNamespace(s, "link");
  ASSERT_EQ(link.size(), 1u);
  EXPECT_NE(link[0].text.find("LINK LOST"), std::string::npos);
  EXPECT_GT(link[0].color.r, 0.9f);
  EXPECT_LT(link[0].color.g, 0.3f);
}

TEST(Markers, TrajectoryIsCurrentAndNextSegmentReverseInWhite) {
  const auto plan = paperPlan();
  auto in = inputs(&plan);
  in.tractors[0].state = stateAt("rt1", 0, 0, 0, 1);  // in its first turn (adjacent: 9-state, reverses)
  const auto traj = inNamespace(tv::trajectoryMarkers(in, tv::MarkerStyle{}), "trajectory/rt1");
  ASSERT_EQ(traj.size(), 1u);
  const auto& route = plan.route("rt1");
  ASSERT_EQ(route.segments[1].kind, tc::Segment::Kind::Turn);
  EXPECT_EQ(traj[0].points.size(), route.segments[1].points.size() + route.segments[2].points.size());
  ASSERT_EQ(traj[0].colors.size(), traj[0].points.size());
  bool any_white = false;
  for (std::size_t i = 0; i < route.segments[1].points.size(); ++i) {
    const bool reverse = route.segments[1].points[i].direction == tc::Direction::Reverse;
    const bool white = traj[0].colors[i].r == 1.0f && traj[0].colors[i].g == 1.0f && traj[0].colors[i].b == 1.0f;
    EXPECT_EQ(reverse, white) << "point " << i;
    any_white = any_white || white;
  }
  EXPECT_TRUE(any_white);
}

TEST(Markers, BuildStartsWithDeleteAllAndIdsAreUniquePerNamespace) {
  const auto plan = paperPlan();
  auto in = inputs(&plan);
  in.tractors[0].state = stateAt("rt1", 50, 20, 0, 2);
  in.tractors[1].state = stateAt("rt2", 38, 18, 0, 2);
  in.safety = status("rectangle", 2.0, 0.5, true);
  const auto arr = tv::buildMarkers(in, tv::MarkerStyle{}, ros::Time(12.5));
  ASSERT_GT(arr.markers.size(), 10u);
  EXPECT_EQ(arr.markers[0].action, Marker::DELETEALL);
  std::set<std::pair<std::string, int>> keys;
  for (std::size_t i = 1; i < arr.markers.size(); ++i) {
    const auto& m = arr.markers[i];
    EXPECT_TRUE(keys.insert({m.ns, m.id}).second) << m.ns << " " << m.id;
    const bool zone = m.ns == "zone_fill" || m.ns == "zone_outline";
    EXPECT_EQ(m.header.frame_id, zone ? (m.id == 0 ? "rt1/base_link" : "rt2/base_link") : "map") << m.ns;
    EXPECT_EQ(m.header.stamp, zone ? ros::Time() : ros::Time(12.5)) << m.ns;
  }
  for (const char* ns : {"swaths", "swath_order", "field", "trajectory/rt1", "trajectory/rt2", "zone_fill", "zone_outline",
                         "distance", "distance_text", "tractor_status", "link"}) {
    EXPECT_FALSE(inNamespace(arr.markers, ns).empty()) << ns;
  }
}

TEST(MarkerStyle, RejectsBadValuesByName) {
  tv::MarkerStyle s;
  s.default_model = "square";
  EXPECT_THROW(s.validate(), tc::InvalidInput);
  s = tv::MarkerStyle{};
  s.text_height = 0.0;
  try {
    s.validate();
    FAIL() << "no throw";
  } catch (const tc::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("text_height"), std::string::npos);
  }
}
