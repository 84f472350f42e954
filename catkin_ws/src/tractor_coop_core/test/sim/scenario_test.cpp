#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/sim/Metrics.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"

namespace tractor_coop {
namespace {

const std::string kRepo = TRACTOR_COOP_REPO_DIR;
const std::string kScenarios = kRepo + "/config/scenarios";

// Writes `text` as a scenario file next to the shipped ones' config dir and loads it from there.
std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string expectInvalid(const std::string& text) {
  const std::string file = writeTemp("bad_scenario.yaml", text);
  try {
    ScenarioOptions::fromFile(file, kRepo + "/config");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidInput for:\n" << text;
  return "";
}

const char* kGood =
    "name: t\nfield: fields/paper.yaml\ntractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}\n";

TEST(Scenario, EveryShippedScenarioLoads) {
  for (const char* name : {"adjacent_circle", "adjacent_rectangle", "skip1", "skip2", "spacing34", "field500", "single",
                           "test_short_pair", "test_short_single"}) {
    SCOPED_TRACE(name);
    const ScenarioOptions s = ScenarioOptions::fromFile(kScenarios + "/" + name + ".yaml");
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.field.swaths().empty());
    EXPECT_EQ(s.rt1.footprint.l_front, 3.0);  // the paper's RT1 zone
    if (s.mode == ScenarioOptions::Mode::Formation) {
      EXPECT_EQ(s.rt2.footprint.l_front, 3.3);
      EXPECT_EQ(s.plan.longitudinal_spacing, s.formation.set_spacing);  // RT2 starts at the kept spacing
    }
  }
}

TEST(Scenario, PaperParameters) {
  const ScenarioOptions s = ScenarioOptions::fromFile(kScenarios + "/adjacent_rectangle.yaml");
  EXPECT_EQ(s.field.swaths().size(), 12u);
  EXPECT_DOUBLE_EQ(s.field.swaths().front().length(), 100.0);
  EXPECT_DOUBLE_EQ(s.field.spec().swath_width, 2.2);
  EXPECT_DOUBLE_EQ(s.plan.work_speed_kmh, 3.0);
  EXPECT_DOUBLE_EQ(s.formation.v_max * 3.6, 3.5);
  EXPECT_DOUBLE_EQ(s.formation.set_spacing, 12.0);
  EXPECT_EQ(s.cooperation.model, SafetyModel::Rectangle);
  EXPECT_DOUBLE_EQ(s.cooperation.zoneLimit(), 0.5);
  EXPECT_EQ(ScenarioOptions::fromFile(kScenarios + "/adjacent_circle.yaml").cooperation.model, SafetyModel::Circle);
  EXPECT_DOUBLE_EQ(ScenarioOptions::fromFile(kScenarios + "/spacing34.yaml").formation.set_spacing, 34.0);
  EXPECT_DOUBLE_EQ(ScenarioOptions::fromFile(kScenarios + "/field500.yaml").field.swaths().front().length(), 500.0);
}

TEST(Scenario, BaselineKeepsFieldAndUsesOverlay) {
  const ScenarioOptions s = ScenarioOptions::fromFile(kScenarios + "/skip1.yaml");
  EXPECT_EQ(s.plan.order, PlanOptions::Order::Skip);
  const ScenarioOptions b = s.singleBaseline();
  EXPECT_EQ(b.mode, ScenarioOptions::Mode::Single);
  EXPECT_EQ(b.plan.order, PlanOptions::Order::Adjacent);
  EXPECT_FALSE(b.plan.require_turns_inside);
  EXPECT_EQ(b.field.swaths().size(), s.field.swaths().size());
  EXPECT_FALSE(b.sim.baseline);
}

TEST(Scenario, ErrorsNameTheParameter) {
  EXPECT_NE(expectInvalid(std::string(kGood) + "colour: red\n").find("colour"), std::string::npos);
  EXPECT_NE(expectInvalid(std::string(kGood) + "mode: trio\n").find("mode = trio"), std::string::npos);
  EXPECT_NE(expectInvalid(std::string(kGood) + "sim: {dt: -1}\n").find("sim.dt"), std::string::npos);
  EXPECT_NE(expectInvalid(std::string(kGood) + "sim: {dt: 0.05, coop_period: 0.12}\n").find("sim.coop_period"),
            std::string::npos);
  EXPECT_NE(expectInvalid(std::string(kGood) + "sim: {record_period: 0.07}\n").find("sim.record_period"),
            std::string::npos);
  EXPECT_NE(expectInvalid(std::string(kGood) + "sim: {seed: -3}\n").find("sim.seed"), std::string::npos);
  EXPECT_NE(expectInvalid(std::string(kGood) + "cooperation: {safety_model: blob}\n").find("cooperation.safety_model"),
            std::string::npos);
  EXPECT_NE(expectInvalid(std::string(kGood) + "formation: {set_spacing: 3.0}\n").find("set_spacing"),
            std::string::npos);
  EXPECT_NE(expectInvalid(std::string(kGood) + "planner: {min_turn_radius: 2.0}\n").find("min_turn_radius"),
            std::string::npos);
  EXPECT_NE(expectInvalid("name: t\nfield: fields/nope.yaml\ntractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}\n")
                .find("field = fields/nope.yaml"),
            std::string::npos);
  EXPECT_NE(expectInvalid("name: t\nfield: fields/paper.yaml\ntractors: {rt1: tractors/rt2.yaml, rt2: tractors/rt2.yaml}\n")
                .find("tractors.rt1"),
            std::string::npos);
  EXPECT_NE(expectInvalid("name: t\nfield: fields/paper.yaml\ntractors: {rt1: tractors/rt1.yaml}\n").find("tractors.rt2"),
            std::string::npos);
  EXPECT_NE(expectInvalid("name: t\nmode: single\nfield: fields/paper.yaml\n"
                          "tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}\n")
                .find("single mode"),
            std::string::npos);
}

// One spacing: RT2's planned start offset must be the spacing formation control keeps (a 2 m start
// with a 12 m set spacing was accepted and the bodies touched at the start).
TEST(Scenario, StartSpacingMustEqualTheSetSpacing) {
  for (const char* bad : {"2", "0", "12.5"}) {
    SCOPED_TRACE(bad);
    const std::string e = expectInvalid(std::string(kGood) + "formation: {set_spacing: 12.0}\nplanner: {longitudinal_spacing: " + bad + "}\n");
    EXPECT_NE(e.find("planner.longitudinal_spacing = " + std::string(bad) + ": must equal formation.set_spacing, range [12, 12] m"),
              std::string::npos) << e;
  }
  EXPECT_NO_THROW(ScenarioOptions::fromYaml(YamlReader(YAML::Load(std::string(kGood) + "formation: {set_spacing: 15}\n"
                                                                  "planner: {longitudinal_spacing: 15}\n"), ""),
                                            kRepo + "/config", kRepo + "/config"));
}

// The pass-by check: configurations whose zones cannot pass each other after a turn are refused at
// load, naming the key, its value, the distance and the range.
TEST(Scenario, PassByTooNarrowIsRefusedWithTheNumbers) {
  // The paper's 2.2 m swaths with the circle model: RT1's next pass 6.6 m from RT2's, radii 6.708 m.
  const std::string circle = expectInvalid(std::string(kGood) + "cooperation: {safety_model: circle}\n");
  EXPECT_NE(circle.find("cooperation.safety_model = circle: after turn 1 (formation pass 1 -> 2)"), std::string::npos)
      << circle;
  EXPECT_NE(circle.find("6.600 m away"), std::string::npos) << circle;
  EXPECT_NE(circle.find("[6.908, inf) m"), std::string::npos) << circle;
  EXPECT_NE(circle.find("swaths of at least 2.303 m"), std::string::npos) << circle;
  // Skip 1 on 8 swaths with RT1 on the high-y side: the jump 3 -> 2 puts RT1's next swath beside RT2's.
  const std::string skip = expectInvalid(
      "name: t\nfield: {type: rectangle, row_length: 100.0, swaths: 8, swath_width: 2.2, headland_depth: 7.0}\n"
      "tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}\n"
      "planner: {order: skip, skip: 1, turn_type: u_turn, formation_side: fixed}\n");
  EXPECT_NE(skip.find("planner.order = skip (skip 1, formation_side fixed): after turn 2 (formation pass 3 -> 2)"),
            std::string::npos) << skip;
  EXPECT_NE(skip.find("2.200 m away"), std::string::npos) << skip;
  EXPECT_NE(skip.find("[3.000, inf) m"), std::string::npos) << skip;
  // The same field with RT1 on the inside of the turns passes 4.4 m away: accepted.
  EXPECT_NO_THROW(ScenarioOptions::fromYaml(
      YamlReader(YAML::Load("name: t\nfield: {type: rectangle, row_length: 100.0, swaths: 8, swath_width: 2.2, headland_depth: 7.0}\n"
                            "tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}\n"
                            "planner: {order: skip, skip: 1, turn_type: u_turn, formation_side: inner}\n"), ""),
      kRepo + "/config", kRepo + "/config"));
}

TEST(Metrics, JsonIsPlainAndNullForMissing) {
  RunMetrics m;
  m.scenario = "a \"quoted\" name";
  m.total_time = 7200.0;
  m.efficiency_improvement = 0.742;
  TractorMetrics t;
  t.id = "rt1";
  t.wait_per_turn = {25.5, 1.0 / 3.0};
  m.tractors.push_back(t);
  const std::string j = metricsToJson(m);
  EXPECT_NE(j.find("\"total_time\": 7200,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"efficiency_improvement\": 0.742,"), std::string::npos);
  EXPECT_NE(j.find("\"min_zone_distance\": null,"), std::string::npos);  // NaN is not JSON
  EXPECT_NE(j.find("\"scenario\": \"a \\\"quoted\\\" name\""), std::string::npos);
  EXPECT_NE(j.find("[25.5, 0.3333333333333333]"), std::string::npos);  // round-trip precision
  EXPECT_EQ(j.find("nan"), std::string::npos);
}

TEST(Metrics, CsvHasHeaderAndOneLinePerRow) {
  std::vector<TimeSeriesRow> rows(3);
  rows[1].t = 0.5;
  rows[1].v[1] = 1.0;
  std::ostringstream two, one;
  writeTimeSeriesCsv(two, rows, 2);
  writeTimeSeriesCsv(one, rows, 1);
  std::istringstream in(two.str());
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,rt1_x,rt1_y,rt1_yaw,rt1_v,rt1_v_kmh,rt1_tf,rt1_held,rt1_lateral_error,rt2_x", 0), 0u);
  EXPECT_NE(header.find(",antenna_distance,zone_distance,rect_distance,spacing,coop_step"), std::string::npos);
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 3);
  EXPECT_NE(two.str().find("0.500,"), std::string::npos);
  EXPECT_NE(two.str().find(",3.6,"), std::string::npos);  // rt2 1 m/s in km/h
  EXPECT_EQ(one.str().find("rt2_"), std::string::npos);
}

}  // namespace
}  // namespace tractor_coop
