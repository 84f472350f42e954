#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/PlanYaml.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"

using namespace tractor_coop;
using tractor_coop::test_support::errorOf;

namespace {

// Exact (bitwise for doubles) equality of everything a plan carries.
void expectSamePlan(const Plan& a, const Plan& b) {
  EXPECT_EQ(a.formation, b.formation);
  EXPECT_EQ(a.order.passes, b.order.passes);
  EXPECT_EQ(a.order.skip, b.order.skip);
  ASSERT_EQ(a.order.narrow_jumps.size(), b.order.narrow_jumps.size());
  for (std::size_t i = 0; i < a.order.narrow_jumps.size(); ++i) {
    EXPECT_EQ(a.order.narrow_jumps[i].position, b.order.narrow_jumps[i].position);
    EXPECT_EQ(a.order.narrow_jumps[i].from, b.order.narrow_jumps[i].from);
    EXPECT_EQ(a.order.narrow_jumps[i].to, b.order.narrow_jumps[i].to);
  }
  EXPECT_EQ(a.required_headland_depth, b.required_headland_depth);
  EXPECT_EQ(a.side_overshoot, b.side_overshoot);
  // Field: same spec, hence the same swaths.
  ASSERT_EQ(a.field.swaths().size(), b.field.swaths().size());
  for (std::size_t i = 0; i < a.field.swaths().size(); ++i) {
    EXPECT_EQ(a.field.swaths()[i].start, b.field.swaths()[i].start);
    EXPECT_EQ(a.field.swaths()[i].end, b.field.swaths()[i].end);
  }
  EXPECT_EQ(a.field.boundary(), b.field.boundary());
  EXPECT_EQ(a.options.turn_speed_kmh, b.options.turn_speed_kmh);
  EXPECT_EQ(a.options.work_speed_kmh, b.options.work_speed_kmh);
  EXPECT_EQ(a.options.order, b.options.order);
  EXPECT_EQ(a.options.skip, b.options.skip);
  EXPECT_EQ(a.options.longitudinal_spacing, b.options.longitudinal_spacing);
  EXPECT_EQ(a.options.max_side_overshoot, b.options.max_side_overshoot);
  ASSERT_EQ(a.start_poses.size(), b.start_poses.size());
  for (std::size_t i = 0; i < a.start_poses.size(); ++i) {
    EXPECT_EQ(a.start_poses[i].x, b.start_poses[i].x);
    EXPECT_EQ(a.start_poses[i].y, b.start_poses[i].y);
    EXPECT_EQ(a.start_poses[i].yaw, b.start_poses[i].yaw);
  }
  ASSERT_EQ(a.routes.size(), b.routes.size());
  for (std::size_t r = 0; r < a.routes.size(); ++r) {
    EXPECT_EQ(a.routes[r].tractor_id, b.routes[r].tractor_id);
    ASSERT_EQ(a.routes[r].segments.size(), b.routes[r].segments.size());
    for (std::size_t s = 0; s < a.routes[r].segments.size(); ++s) {
      const Segment& sa = a.routes[r].segments[s];
      const Segment& sb = b.routes[r].segments[s];
      EXPECT_EQ(sa.kind, sb.kind);
      EXPECT_EQ(sa.swath, sb.swath);
      EXPECT_EQ(sa.next_swath, sb.next_swath);
      ASSERT_EQ(sa.points.size(), sb.points.size());
      for (std::size_t i = 0; i < sa.points.size(); ++i) {
        const auto& pa = sa.points[i];
        const auto& pb = sb.points[i];
        ASSERT_TRUE(pa.x == pb.x && pa.y == pb.y && pa.yaw == pb.yaw && pa.curvature == pb.curvature && pa.s == pb.s &&
                    pa.turn_state == pb.turn_state && pa.direction == pb.direction && pa.speed == pb.speed)
            << "route " << r << " segment " << s << " point " << i;
      }
    }
  }
  ASSERT_EQ(a.turns.size(), b.turns.size());
  for (std::size_t i = 0; i < a.turns.size(); ++i) {
    EXPECT_EQ(a.turns[i].tractor_id, b.turns[i].tractor_id);
    EXPECT_EQ(a.turns[i].from_swath, b.turns[i].from_swath);
    EXPECT_EQ(a.turns[i].to_swath, b.turns[i].to_swath);
    EXPECT_EQ(a.turns[i].type, b.turns[i].type);
    EXPECT_EQ(a.turns[i].spacing, b.turns[i].spacing);
    EXPECT_EQ(a.turns[i].length, b.turns[i].length);
    EXPECT_EQ(a.turns[i].duration, b.turns[i].duration);
    EXPECT_EQ(a.turns[i].reverse_length, b.turns[i].reverse_length);
    EXPECT_EQ(a.turns[i].max_curvature, b.turns[i].max_curvature);
    EXPECT_EQ(a.turns[i].required_headland_depth, b.turns[i].required_headland_depth);
    EXPECT_EQ(a.turns[i].side_overshoot, b.turns[i].side_overshoot);
  }
}

}  // namespace

TEST(PlanYaml, FormationSkipPlanRoundTripsExactly) {
  PlanOptions o;
  o.order = PlanOptions::Order::Skip;
  o.skip = 1;
  const Plan p = planFormation(Field::rectangle(100.0, 12, 2.2, 7.0), o);
  const std::string text = planToYaml(p);
  const Plan back = planFromYaml(text);
  expectSamePlan(p, back);
  EXPECT_EQ(planToYaml(back), text);
}

TEST(PlanYaml, SingleAdjacentAndPolygonPlansRoundTrip) {
  const Plan single = planSingle(Field::rectangle(100.0, 12, 2.2, 7.0), PlanOptions{});
  expectSamePlan(single, planFromYaml(planToYaml(single)));

  FieldSpec s;
  s.shape = FieldSpec::Shape::Polygon;
  s.vertices = {{0, 0}, {103.3309984132, 37.7187588201}, {104.5095631934, 51.9879909318},
                {96.0200825991, 63.5797431393}, {-3.5534249627, 27.2325755490}};
  s.row_direction = 0.35;
  s.headland_depth = 10.0;
  PlanOptions o;
  o.order = PlanOptions::Order::Skip;
  const Plan poly = planFormation(Field::fromSpec(s), o);
  const Plan back = planFromYaml(planToYaml(poly));
  expectSamePlan(poly, back);
  EXPECT_EQ(back.field.spec().vertices, s.vertices);
}

TEST(PlanYaml, NarrowJumpsAndFilesRoundTrip) {
  PlanOptions o;
  o.order = PlanOptions::Order::Skip;
  o.skip = 2;
  o.require_turns_inside = false;
  const Plan p = planSingle(Field::rectangle(60.0, 5, 2.2, 7.0), o);  // 5 < 2k+3: narrow jumps
  ASSERT_FALSE(p.order.narrow_jumps.empty());
  const std::string file = testing::TempDir() + "/plan_yaml_test.yaml";
  std::ofstream(file) << planToYaml(p);
  expectSamePlan(p, planFromYamlFile(file));
  std::remove(file.c_str());
}

TEST(PlanYaml, CorruptPlansNameTheBadEntry) {
  const Plan p = planFormation(Field::rectangle(30.0, 4, 2.2, 7.0), PlanOptions{});
  YAML::Node doc = YAML::Load(planToYaml(p));
  doc["routes"][1]["segments"][1]["turn_state"][3] = 12;
  YAML::Emitter e1;
  e1 << doc;
  EXPECT_EQ(errorOf([&] { planFromYaml(e1.c_str()); }), "routes[1].segments[1].turn_state[3] = 12: must be in [0, 9]");

  doc = YAML::Load(planToYaml(p));
  doc["routes"][0]["segments"][0]["y"].push_back(1.0);
  YAML::Emitter e2;
  e2 << doc;
  EXPECT_NE(errorOf([&] { planFromYaml(e2.c_str()); }).find("routes[0].segments[0].y = "), std::string::npos);

  doc = YAML::Load(planToYaml(p));
  doc["field"]["swath_width"] = -1;
  YAML::Emitter e3;
  e3 << doc;
  EXPECT_EQ(errorOf([&] { planFromYaml(e3.c_str()); }), "field.swath_width = -1: must be in [1, 50]");
  EXPECT_NE(errorOf([&] { planFromYaml("routes: [unclosed"); }).find("plan = <text>: is not valid YAML"), std::string::npos);
}
