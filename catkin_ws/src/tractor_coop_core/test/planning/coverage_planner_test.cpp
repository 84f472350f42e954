#include <gtest/gtest.h>

#include <cmath>
#include <dirent.h>
#include <functional>
#include <set>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"

using namespace tractor_coop;
using tractor_coop::test_support::errorOf;

namespace {

const Field kPaper = Field::rectangle(100.0, 12, 2.2, 7.0);

PlanOptions skipOptions(int k) {
  PlanOptions o;
  o.order = PlanOptions::Order::Skip;
  o.skip = k;
  return o;
}

// Segments alternate pass, turn, pass, ...; turns join the passes they sit between.
void expectWellFormed(const TractorRoute& r, double turn_speed, double work_speed) {
  ASSERT_FALSE(r.segments.empty());
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    const Segment& s = r.segments[i];
    ASSERT_FALSE(s.points.empty());
    EXPECT_EQ(s.kind, i % 2 == 0 ? Segment::Kind::Pass : Segment::Kind::Turn) << r.tractor_id << " segment " << i;
    for (const auto& p : s.points) {
      if (s.kind == Segment::Kind::Pass) {
        EXPECT_EQ(p.turn_state, kWorking);
        EXPECT_DOUBLE_EQ(p.speed, work_speed);
      } else {
        EXPECT_GE(p.turn_state, 1);
        EXPECT_LE(p.turn_state, 9);
        EXPECT_DOUBLE_EQ(p.speed, turn_speed);
      }
    }
    if (s.kind == Segment::Kind::Turn) {
      const auto& before = r.segments[i - 1].points.back();
      const auto& after = r.segments[i + 1].points.front();
      EXPECT_NEAR(s.points.front().x, before.x, 1e-9);
      EXPECT_NEAR(s.points.front().y, before.y, 1e-9);
      EXPECT_NEAR(s.points.back().x, after.x, 1e-6);
      EXPECT_NEAR(s.points.back().y, after.y, 1e-6);
      EXPECT_EQ(s.swath, r.segments[i - 1].swath);
      EXPECT_EQ(s.next_swath, r.segments[i + 1].swath);
    }
  }
}

std::vector<int> passSwaths(const TractorRoute& r) {
  std::vector<int> out;
  for (const auto& s : r.segments) {
    if (s.kind == Segment::Kind::Pass) out.push_back(s.swath);
  }
  return out;
}

// Every turn point within the headland (along the rows) and at most max_side_overshoot beside the
// field; formation plans never leave the field at all.
void expectTurnsInsideField(const Plan& p) {
  for (const auto& r : p.routes) {
    for (const auto& s : r.segments) {
      if (s.kind != Segment::Kind::Turn) continue;
      for (const auto& pt : s.points) {
        const Field::Overshoot o = p.field.overshoot({pt.x, pt.y});
        ASSERT_LE(o.along_rows, 1e-9) << r.tractor_id << " turn " << s.swath << "->" << s.next_swath
                                      << " leaves the headland at (" << pt.x << ", " << pt.y << ")";
        ASSERT_LE(o.across_rows, p.options.max_side_overshoot + 1e-9);
        if (p.formation) {
          ASSERT_TRUE(p.field.contains({pt.x, pt.y}));
        }
        ASSERT_LE(std::abs(pt.curvature), 1.0 / p.options.min_turn_radius + 1e-12);
      }
    }
  }
}

}  // namespace

TEST(CoveragePlanner, PaperFormationAdjacent) {
  const PlanOptions o;
  const Plan p = planFormation(kPaper, o);
  ASSERT_EQ(p.routes.size(), 2u);
  EXPECT_EQ(p.routes[0].tractor_id, "rt1");
  EXPECT_EQ(p.routes[1].tractor_id, "rt2");
  EXPECT_EQ(p.order.passes, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  // RT1 on the high-y swath of each formation pass (towards which the formation advances).
  EXPECT_EQ(passSwaths(p.route("rt1")), (std::vector<int>{1, 3, 5, 7, 9, 11}));
  EXPECT_EQ(passSwaths(p.route("rt2")), (std::vector<int>{0, 2, 4, 6, 8, 10}));
  for (const auto& r : p.routes) expectWellFormed(r, o.turnSpeed(), o.workSpeed());
  // Passes alternate direction; both tractors drive each pass the same way.
  for (std::size_t i = 0; i < p.routes[0].segments.size(); i += 2) {
    const double yaw1 = p.routes[0].segments[i].points.front().yaw;
    const double yaw2 = p.routes[1].segments[i].points.front().yaw;
    EXPECT_NEAR(yaw1, (i / 2) % 2 == 0 ? 0.0 : M_PI, 1e-12);
    EXPECT_NEAR(yaw1, yaw2, 1e-12);
  }
  // Paper Fig. 6b: when RT1 is already back on its next pass and RT2 still on the old one, they are
  // 6.6 m (three swaths) apart laterally, driving opposite ways.
  const double lateral = p.routes[0].segments[2].points.front().y - p.routes[1].segments[0].points.front().y;
  EXPECT_NEAR(lateral, 6.6, 1e-9);
  // Adjacent formation passes are 4.4 m apart < 2r: every turn is the reversing 9-state turn.
  ASSERT_EQ(p.turns.size(), 10u);
  for (const auto& t : p.turns) {
    EXPECT_EQ(t.type, TurnType::UTurn9);
    EXPECT_NEAR(std::abs(t.spacing), 4.4, 1e-9);
    EXPECT_NEAR(t.reverse_length, 5.6, 1e-9);
    EXPECT_NEAR(t.duration, 52.3, 0.5);
    EXPECT_NEAR(t.required_headland_depth, 6.0, 1e-9);
  }
  // RT2 starts the set longitudinal distance behind RT1, on its own first swath.
  EXPECT_NEAR(p.start_poses[0].x, 7.0, 1e-12);
  EXPECT_NEAR(p.start_poses[0].y, 3.3, 1e-12);
  EXPECT_NEAR(p.start_poses[1].x, 7.0 - 12.0, 1e-12);
  EXPECT_NEAR(p.start_poses[1].y, 1.1, 1e-12);
  expectTurnsInsideField(p);
}

TEST(CoveragePlanner, PaperFormationSkipOneTurnsForwardOnly) {
  const PlanOptions o = skipOptions(1);
  const Plan p = planFormation(kPaper, o);
  EXPECT_EQ(p.order.passes, (std::vector<int>{0, 3, 1, 4, 2, 5}));
  EXPECT_TRUE(p.order.narrow_jumps.empty());
  EXPECT_EQ(passSwaths(p.route("rt1")), (std::vector<int>{1, 7, 3, 9, 5, 11}));
  for (const auto& r : p.routes) expectWellFormed(r, o.turnSpeed(), o.workSpeed());
  for (const auto& t : p.turns) {
    EXPECT_EQ(t.type, TurnType::Forward);
    EXPECT_DOUBLE_EQ(t.reverse_length, 0.0);
    // Fixed sides: both tractors' turns are as wide as the jump (13.2 m or 8.8 m), never narrower.
    EXPECT_TRUE(std::abs(std::abs(t.spacing) - 13.2) < 1e-9 || std::abs(std::abs(t.spacing) - 8.8) < 1e-9)
        << t.spacing;
  }
  for (const auto& r : p.routes) {
    for (const auto& s : r.segments) {
      for (const auto& pt : s.points) EXPECT_EQ(pt.direction, Direction::Forward);
    }
  }
  expectTurnsInsideField(p);
}

// Every swath exactly once over both routes of a formation plan.
void expectEverySwathOnce(const Plan& p) {
  std::vector<int> count(p.field.swaths().size(), 0);
  for (const auto& r : p.routes)
    for (int s : passSwaths(r)) ++count.at(static_cast<std::size_t>(s));
  for (std::size_t s = 0; s < count.size(); ++s) EXPECT_EQ(count[s], 1) << "swath " << s;
}

TEST(CoveragePlanner, InnerSideSkipOnePutsRt1InsideEveryTurn) {
  PlanOptions o = skipOptions(1);
  o.formation_side = PlanOptions::FormationSide::Inner;
  const Plan p = planFormation(kPaper, o);
  EXPECT_EQ(p.order.passes, (std::vector<int>{0, 3, 1, 4, 2, 5}));
  // Towards the next pass: high-y before a +y jump, low-y before a -y jump; the last pass towards 2.
  EXPECT_EQ(passSwaths(p.route("rt1")), (std::vector<int>{1, 6, 3, 8, 5, 10}));
  EXPECT_EQ(passSwaths(p.route("rt2")), (std::vector<int>{0, 7, 2, 9, 4, 11}));
  expectEverySwathOnce(p);
  for (const auto& r : p.routes) expectWellFormed(r, o.turnSpeed(), o.workSpeed());
  // RT1 one swath narrower than the jump (5 or 3 swaths), RT2 one wider (7 or 5): RT2's loop
  // encloses RT1's. The 3-swath turn (6.6 m < 2r) is the reversing 9-state turn.
  ASSERT_EQ(p.turns.size(), 10u);
  for (std::size_t i = 0; i < 5; ++i) {
    const TurnSummary& t1 = p.turns[i];
    const TurnSummary& t2 = p.turns[i + 5];
    ASSERT_EQ(t1.tractor_id, "rt1");
    ASSERT_EQ(t2.tractor_id, "rt2");
    EXPECT_NEAR(std::abs(t1.spacing), i % 2 == 0 ? 11.0 : 6.6, 1e-9) << i;
    EXPECT_NEAR(std::abs(t2.spacing), i % 2 == 0 ? 15.4 : 11.0, 1e-9) << i;
    EXPECT_EQ(t1.type, i % 2 == 0 ? TurnType::Forward : TurnType::UTurn9) << i;
    EXPECT_EQ(t2.type, TurnType::Forward) << i;
  }
  expectTurnsInsideField(p);
}

TEST(CoveragePlanner, InnerSideSkipTwoIsForwardOnlyAndAdjacentUnchanged) {
  PlanOptions o = skipOptions(2);
  o.formation_side = PlanOptions::FormationSide::Inner;
  const Plan p = planFormation(Field::rectangle(100.0, 16, 2.2, 7.0), o);
  EXPECT_EQ(p.order.passes, (std::vector<int>{0, 4, 1, 5, 2, 6, 3, 7}));
  EXPECT_EQ(passSwaths(p.route("rt1")), (std::vector<int>{1, 8, 3, 10, 5, 12, 7, 14}));
  expectEverySwathOnce(p);
  for (const auto& r : p.routes) expectWellFormed(r, o.turnSpeed(), o.workSpeed());
  for (const auto& t : p.turns) {
    EXPECT_EQ(t.type, TurnType::Forward);
    const double w = std::abs(t.spacing);
    if (t.tractor_id == "rt1") {
      EXPECT_TRUE(std::abs(w - 15.4) < 1e-9 || std::abs(w - 11.0) < 1e-9) << w;
    } else {
      EXPECT_TRUE(std::abs(w - 19.8) < 1e-9 || std::abs(w - 15.4) < 1e-9) << w;
    }
  }
  expectTurnsInsideField(p);

  // The adjacent order has no inside on both ends of a turn: Inner plans it exactly as Fixed.
  PlanOptions a;
  a.formation_side = PlanOptions::FormationSide::Inner;
  const Plan inner = planFormation(kPaper, a);
  const Plan fixed = planFormation(kPaper, PlanOptions{});
  EXPECT_EQ(passSwaths(inner.route("rt1")), passSwaths(fixed.route("rt1")));
  EXPECT_EQ(passSwaths(inner.route("rt2")), passSwaths(fixed.route("rt2")));
}

TEST(CoveragePlanner, FormationSideFromYaml) {
  EXPECT_EQ(PlanOptions::fromYaml(YamlReader(YAML::Load("{}"), "planner")).formation_side,
            PlanOptions::FormationSide::Fixed);
  const PlanOptions o = PlanOptions::fromYaml(YamlReader(YAML::Load("{formation_side: inner}"), "planner"));
  EXPECT_EQ(o.formation_side, PlanOptions::FormationSide::Inner);
  EXPECT_EQ(PlanOptions::fromYaml(YamlReader(o.toYaml(), "planner")).formation_side, PlanOptions::FormationSide::Inner);
  EXPECT_EQ(errorOf([] { PlanOptions::fromYaml(YamlReader(YAML::Load("{formation_side: left}"), "planner")); }),
            "planner.formation_side = left: must be fixed or inner");
}

TEST(CoveragePlanner, SingleTractorCoversEverySwathOnce) {
  for (int k : {0, 1, 3}) {
    const Plan p = planSingle(kPaper, skipOptions(k));
    ASSERT_EQ(p.routes.size(), 1u);
    std::vector<int> sw = passSwaths(p.routes[0]);
    std::set<int> unique(sw.begin(), sw.end());
    EXPECT_EQ(sw.size(), 12u);
    EXPECT_EQ(unique.size(), 12u);
    expectWellFormed(p.routes[0], p.options.turnSpeed(), p.options.workSpeed());
    expectTurnsInsideField(p);
  }
  // Skip-3 jumps of 4 and 5 swaths (8.8 m, 11 m) are wide enough for forward turns.
  const Plan p3 = planSingle(kPaper, skipOptions(3));
  for (const auto& t : p3.turns) EXPECT_EQ(t.type, TurnType::Forward);
  // Adjacent single-tractor turns are 2.2 m: reversing.
  const Plan p0 = planSingle(kPaper, PlanOptions{});
  for (const auto& t : p0.turns) EXPECT_EQ(t.type, TurnType::UTurn9);
  // Its first turn backs up r - w = 1.8 m beyond swath 0, i.e. 0.7 m beside the field.
  EXPECT_NEAR(p0.turns.front().side_overshoot, 0.7, 1e-9);
  EXPECT_NEAR(p0.side_overshoot, 0.7, 1e-9);
  PlanOptions strict;
  strict.max_side_overshoot = 0.5;
  EXPECT_EQ(errorOf([&] { planSingle(kPaper, strict); }),
            "planner.max_side_overshoot = 0.5: is exceeded: the u_turn turn of rt1 from swath index 0 to 1 (w = 2.2 m) "
            "reaches 0.7 m beyond the side of the field"
            "; the turns: planner.min_turn_radius = 4 m, planner.lead_in = 2 m, planner.settle = 2 m, planner.back_up = 2 m; "
            "the field: field.row_length = 100 m, field.swaths = 12, field.swath_width = 2.2 m, field.headland_depth = 7 m");
}

TEST(CoveragePlanner, ShallowHeadlandReportsTheDepthNeeded) {
  const Field shallow = Field::rectangle(100.0, 12, 2.2, 4.0);
  EXPECT_EQ(errorOf([&] { planFormation(shallow, PlanOptions{}); }),
            "field.headland_depth = 4: is too shallow: the u_turn turn of rt1 from swath index 1 to 3 (w = 4.4 m) "
            "needs 6 m"
            "; the turns: planner.min_turn_radius = 4 m, planner.lead_in = 2 m, planner.settle = 2 m, planner.back_up = 2 m; "
            "the field: field.row_length = 100 m, field.swaths = 12, field.swath_width = 2.2 m, field.headland_depth = 4 m");
  PlanOptions lenient;
  lenient.require_turns_inside = false;
  const Plan p = planFormation(shallow, lenient);
  EXPECT_NEAR(p.required_headland_depth, 6.0, 1e-9);
  PlanOptions margin;
  margin.boundary_margin = 1.5;
  EXPECT_NE(errorOf([&] { planFormation(kPaper, margin); }).find("needs 7.5 m"), std::string::npos);
  // A forward bulb turn at 4.4 m needs more than the 9-state turn.
  PlanOptions bulb;
  bulb.turn_type = PlanOptions::TurnChoice::Forward;
  bulb.require_turns_inside = false;
  EXPECT_GT(planFormation(kPaper, bulb).required_headland_depth, 7.0);
}

TEST(CoveragePlanner, FormationNeedsAnEvenSwathCount) {
  EXPECT_EQ(errorOf([] { planFormation(Field::rectangle(100.0, 11, 2.2, 7.0), PlanOptions{}); }),
            "field swath count = 11: a formation plan needs an even number of swaths (each formation pass works two; "
            "field.row_length = 100 m, field.swaths = 11, field.swath_width = 2.2 m, field.headland_depth = 7 m)");
}

TEST(CoveragePlanner, PolygonFieldTurnsStayInside) {
  const YamlReader cfg = YamlReader::fromFile(std::string(TRACTOR_COOP_REPO_DIR) + "/config/fields/polygon_example.yaml");
  const Field f = Field::fromYaml(cfg.child("field"));
  ASSERT_EQ(f.swaths().size(), 12u);
  for (PlanOptions::Order order : {PlanOptions::Order::Adjacent, PlanOptions::Order::Skip}) {
    PlanOptions o = PlanOptions::fromYaml(cfg.child("planner"));
    o.order = order;
    const Plan formation = planFormation(f, o);
    EXPECT_LE(formation.required_headland_depth, f.spec().headland_depth);
    expectTurnsInsideField(formation);
    for (const auto& r : formation.routes) expectWellFormed(r, o.turnSpeed(), o.workSpeed());
    const Plan single = planSingle(f, o);
    expectTurnsInsideField(single);
  }
  // Slanted row ends: a turn towards a shorter row needs more headland than the rectangle's 6 m.
  PlanOptions o = PlanOptions::fromYaml(cfg.child("planner"));
  EXPECT_GT(planFormation(f, o).required_headland_depth, 6.0 + 0.5);
}

TEST(CoveragePlanner, EveryShippedFieldConfigPlans) {
  const std::string dir = std::string(TRACTOR_COOP_REPO_DIR) + "/config/fields";
  DIR* d = opendir(dir.c_str());
  ASSERT_NE(d, nullptr) << dir;
  int count = 0;
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() < 5 || name.substr(name.size() - 5) != ".yaml") continue;
    SCOPED_TRACE(name);
    const YamlReader cfg = YamlReader::fromFile(dir + "/" + name);
    cfg.rejectUnknownKeys({"field", "planner"});
    const Field f = Field::fromYaml(cfg.child("field"));
    const PlanOptions o = PlanOptions::fromYaml(cfg.child("planner"));
    EXPECT_NO_THROW(planFormation(f, o));
    EXPECT_NO_THROW(planSingle(f, o));
    ++count;
  }
  closedir(d);
  EXPECT_GE(count, 2);
}

TEST(CoveragePlanner, OptionErrorsNameTheParameter) {
  EXPECT_EQ(errorOf([] { PlanOptions::fromYaml(YamlReader(YAML::Load("{order: spiral}"), "planner")); }),
            "planner.order = spiral: must be adjacent or skip");
  EXPECT_EQ(errorOf([] { PlanOptions::fromYaml(YamlReader(YAML::Load("{turn_speed_kmh: 0}"), "planner")); }),
            "planner.turn_speed_kmh = 0: must be in [0.5, 40]");
  EXPECT_EQ(errorOf([] { PlanOptions::fromYaml(YamlReader(YAML::Load("{skipp: 1}"), "planner")); }),
            "planner.skipp = <unknown key>: is not a known parameter (typo?)");
}
