#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/safety/CircleZone.hpp"
#include "tractor_coop_core/sim/PassClearance.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"

namespace tractor_coop {
namespace {

const std::string kScenarios = std::string(TRACTOR_COOP_REPO_DIR) + "/config/scenarios";

ScenarioOptions load(const std::string& name) { return ScenarioOptions::fromFile(kScenarios + "/" + name + ".yaml"); }

// The paper's field in the adjacent order: after every turn RT1's next swath lies three swaths
// (6.6 m) from RT2's, the widest pass-by a formation of two adjacent swaths per pass can have.
TEST(PassClearance, AdjacentOrderPassesThreeSwathsApart) {
  const ScenarioOptions s = load("adjacent_rectangle");
  const std::vector<PassBy> p = passBys(planFormation(s.field, s.plan));
  ASSERT_EQ(p.size(), 5u);
  for (const PassBy& b : p) {
    EXPECT_NEAR(b.distance, 6.6, 1e-9) << "turn " << b.turn;
    EXPECT_EQ(b.rt1_swath - b.rt2_swath, 3);
  }
}

// The paper's skip run (1 -> 4 -> 2 -> 5 -> 3 -> 6, RT1 on the high-y side): jumps of +3 pass 7
// swaths (15.4 m) apart, jumps of -2 three swaths (6.6 m).
TEST(PassClearance, PaperSkipOrderDistances) {
  const ScenarioOptions s = load("skip1");
  const std::vector<PassBy> p = passBys(planFormation(s.field, s.plan));
  ASSERT_EQ(p.size(), 5u);
  for (const PassBy& b : p) EXPECT_NEAR(b.distance, b.to_pass > b.from_pass ? 15.4 : 6.6, 1e-9) << "turn " << b.turn;
}

TEST(PassClearance, NeededDistancePerModel) {
  const ScenarioOptions s = load("adjacent_rectangle");
  // Rectangles: half widths 1.15 + 1.15 m, limit 0.5 m, 2 x 0.1 m allowance.
  EXPECT_NEAR(passByClearanceNeeded(SafetyModel::Rectangle, s.rt1.footprint, s.rt2.footprint, 0.5), 3.0, 1e-12);
  // Circles: Eq. 1 radii sqrt(1.15^2 + 3^2) + sqrt(1.15^2 + 3.3^2) = 6.708 m, limit 0.
  const double radii = circleRadius(s.rt1.footprint) + circleRadius(s.rt2.footprint);
  EXPECT_NEAR(radii, 6.708, 5e-4);
  EXPECT_NEAR(passByClearanceNeeded(SafetyModel::Circle, s.rt1.footprint, s.rt2.footprint, 0.0), radii + 0.2, 1e-12);
}

TEST(PassClearance, ShippedScenariosPass) {
  for (const char* name : {"adjacent_circle", "adjacent_rectangle", "skip1", "skip2", "spacing34", "field500"}) {
    SCOPED_TRACE(name);
    const ScenarioOptions s = load(name);
    EXPECT_NO_THROW(checkPassClearance(planFormation(s.field, s.plan), s.cooperation, s.rt1.footprint, s.rt2.footprint));
  }
}

// The circle model on the paper's 2.2 m swaths cannot pass: refused whatever the spacing or rows.
TEST(PassClearance, CircleOnPaperSwathsIsRefused) {
  ScenarioOptions s = load("adjacent_rectangle");
  s.cooperation.model = SafetyModel::Circle;
  try {
    checkPassClearance(planFormation(s.field, s.plan), s.cooperation, s.rt1.footprint, s.rt2.footprint);
    ADD_FAILURE() << "not refused";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("cooperation.safety_model = circle: ", 0), 0u) << m;
    EXPECT_NE(m.find("Eq. 1 radii 3.213 + 3.495 m"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace tractor_coop
