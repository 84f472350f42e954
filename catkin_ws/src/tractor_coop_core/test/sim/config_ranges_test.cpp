// Hostile scenario values end as one InvalidInput naming the file, the key, the value and the
// range, before anything is planned or allocated.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tractor_coop_core/common/CommandLine.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"

namespace tractor_coop {
namespace {

const std::string kRepo = TRACTOR_COOP_REPO_DIR;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The short pair job with `field`, `planner` and `extra` lines given.
std::string pair(const std::string& field, const std::string& planner, const std::string& extra = "") {
  return "name: t\nfield: {type: rectangle, " + field + "}\nplanner: {" + planner +
         "}\nbaseline_planner: {require_turns_inside: false}\n"
         "tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}\nformation: {set_spacing: 12.0}\n"
         "cooperation: {prediction_horizon: 4.0}\n" + extra;
}

const char* kField = "row_length: 40.0, swaths: 4, swath_width: 2.2, headland_depth: 7.0";

std::string errorOfScenario(const std::string& text) {
  const std::string file = write("range_scenario.yaml", text);
  try {
    ScenarioOptions::fromFile(file, kRepo + "/config");
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    // The innermost file read: the scenario, or the tractor or field file it names.
    EXPECT_EQ(what.rfind(::testing::TempDir(), 0) == 0 || what.rfind(kRepo, 0) == 0, true)
        << "the message must start with the file: " << what;
    return what;
  }
  return "<no error>";
}

void expectNames(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
}

TEST(ConfigRanges, HugeAndTinyValuesAreRefusedWithTheirRange) {
  expectNames(errorOfScenario(pair("row_length: 40.0, swaths: 4, swath_width: 1e300, headland_depth: 7.0", "")),
              "field.swath_width = 1e+300: must be in [1, 50]");
  expectNames(errorOfScenario(pair(kField, "min_turn_radius: 1e300")), "planner.min_turn_radius = 1e+300: must be in [1, 50]");
  expectNames(errorOfScenario(pair(kField, "min_turn_radius: 1e6")), "planner.min_turn_radius = 1000000: must be in [1, 50]");
  expectNames(errorOfScenario(pair("row_length: 1e6, swaths: 4, swath_width: 2.2, headland_depth: 7.0", "")),
              "field.row_length = 1000000: must be in [1, 5000]");
  expectNames(errorOfScenario(pair("row_length: 1e9, swaths: 4, swath_width: 2.2, headland_depth: 7.0", "")),
              "field.row_length = 1000000000: must be in [1, 5000]");
  expectNames(errorOfScenario(pair("row_length: 1e10, swaths: 4, swath_width: 1e9, headland_depth: 7.0", "")),
              "field.row_length = 10000000000: must be in [1, 5000]");
  expectNames(errorOfScenario(pair(kField, "turn_speed_kmh: 1e-9")), "planner.turn_speed_kmh = 1e-09: must be in [0.5, 40]");
}

TEST(ConfigRanges, PlannedSpeedsStayWithinTheTractors) {
  for (const char* planner : {"work_speed_kmh: 100", "work_speed_kmh: 1e6", "turn_speed_kmh: 100", "work_speed_kmh: 3.6"}) {
    SCOPED_TRACE(planner);
    const std::string e = errorOfScenario(pair(kField, planner));
    expectNames(e, std::string("planner.") + std::string(planner).substr(0, std::string(planner).find(':')));
    if (std::string(planner) == "work_speed_kmh: 3.6") expectNames(e, "[0.5, 3.5] (the upper bound is rt1's vehicle.robot_max_speed_kmh)");
  }
  EXPECT_EQ(errorOfScenario(pair(kField, "work_speed_kmh: 3.5")), "<no error>");
}

TEST(ConfigRanges, PredictionHorizonCoversTheStoppingDistance) {
  // 1.8 s dead time + (3.5 / 3.6 m/s) / (2 * 0.4 m/s^2) = 3.015 s.
  const std::string e = errorOfScenario(pair(kField, "work_speed_kmh: 3.5", "").replace(
      pair(kField, "work_speed_kmh: 3.5", "").find("prediction_horizon: 4.0"), 23, "prediction_horizon: 3.0"));
  expectNames(e, "cooperation.prediction_horizon = 3: must be in [3.016, 30] (the lower bound is rt1's stopping time: "
                 "vehicle.dead_time 1.8 s + max(planner.work_speed_kmh, planner.turn_speed_kmh)");
}

TEST(ConfigRanges, PlansOverTheTimeBudgetAreRefusedUpFront) {
  // 2 passes of 4000 m at 3 km/h are 9,600 s for each tractor of the pair (19,200 s alone).
  const std::string e = errorOfScenario(pair("row_length: 4000, swaths: 4, swath_width: 2.2, headland_depth: 7.0", ""));
  expectNames(e, "sim.time_limit = 7200: is below the time the formation plan (planner) needs");
  expectNames(e, "poses");
  expectNames(e, "field.row_length = 4000");
  EXPECT_EQ(errorOfScenario(pair("row_length: 4000, swaths: 4, swath_width: 2.2, headland_depth: 7.0", "",
                                 "sim: {time_limit: 30000}\n")),
            "<no error>");
}

TEST(ConfigRanges, PlansOverThePoseBudgetAreRefusedBeforeAllocation) {
  const std::string e = errorOfScenario(pair("row_length: 5000, swaths: 500, swath_width: 2.2, headland_depth: 7.0",
                                             "pass_point_spacing: 0.05", "sim: {time_limit: 86400}\n"));
  expectNames(e, "plan size = ");
  expectNames(e, "over the budget of 2000000 poses");
  expectNames(e, "field.row_length");
  expectNames(e, "planner.pass_point_spacing");
}

TEST(ConfigRanges, MessagesNameTheTractorFile) {
  const std::string tractor = write("range_rt1.yaml", [] {
    std::ifstream in(kRepo + "/config/tractors/rt1.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return text.replace(text.find("wheelbase: 2.05"), 15, "wheelbase: 1e300");
  }());
  const std::string text = "name: t\nmode: single\nfield: {type: rectangle, " + std::string(kField) +
                           "}\ntractors: {rt1: " + tractor + "}\n";
  const std::string e = errorOfScenario(text);
  expectNames(e, tractor + ": vehicle.wheelbase = 1e+300: must be in [0.5, 10]");
}

TEST(ConfigRanges, RecorderListsTheCheckedRangesWithTheirFiles) {
  RangeRecorder recorder;
  ScenarioOptions::fromFile(kRepo + "/config/scenarios/test_short_pair.yaml");
  bool wheelbase = false, row_length = false, seed = false;
  for (const auto& r : recorder.ranges()) {
    if (r.name == "vehicle.wheelbase" && r.file.find("tractors/rt1.yaml") != std::string::npos) wheelbase = true;
    if (r.name == "field.row_length" && r.file.find("test_short_pair.yaml") != std::string::npos && r.hi == 5000) row_length = true;
    if (r.name == "sim.seed" && r.integer) seed = true;
  }
  EXPECT_TRUE(wheelbase);
  EXPECT_TRUE(row_length);
  EXPECT_TRUE(seed);
}

TEST(ConfigRanges, SingleTractorOnTwoSwathsNeedsRoomForItsTurn) {
  const std::string text = "name: t\nmode: single\nfield: {type: rectangle, row_length: 40.0, swaths: 2, swath_width: 2.2, "
                           "headland_depth: 7.0}\nplanner: {order: adjacent, require_turns_inside: true}\n"
                           "tractors: {rt1: tractors/rt1.yaml}\n";
  const std::string e = errorOfScenario(text);
  expectNames(e, "require_turns_inside");
}

TEST(StrictYaml, DuplicateKeysAreErrorsAtEveryLevel) {
  expectNames(errorOfScenario(pair(kField, "") + "name: u\n"), "name = <duplicate key>: appears twice in one map (lines 1 and 8)");
  expectNames(errorOfScenario(pair(kField, "work_speed_kmh: 3.0, work_speed_kmh: 2.0")),
              "planner.work_speed_kmh = <duplicate key>: appears twice");
  expectNames(errorOfScenario("name: t\nfield:\n  type: polygon\n  swath_width: 2.2\n  headland_depth: 7\n  vertices:\n"
                              "    - {x: 0, y: 0, x: 1}\n"),
              "field.vertices[0].x = <duplicate key>");
}

TEST(StrictYaml, KeysThatAreListsAndEmptyFilesAreNamed) {
  expectNames(errorOfScenario(pair(kField, "") + "? [a, b]\n: 1\n"), "[a, b] = <a list as key>: a key must be a plain name");
  const std::string empty = write("empty.yaml", "# nothing but a comment\n");
  try {
    ScenarioOptions::fromFile(empty);
    ADD_FAILURE() << "an empty file loaded";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), "config file = " + empty + ": is empty (no YAML content)");
  }
}

TEST(CommandLine, IntegersAreStrict) {
  EXPECT_EQ(parseUnsignedArg("--skip", "2", 50), 2u);
  EXPECT_EQ(parseUnsignedArg("--seed", "2147483647", 2147483647), 2147483647u);
  EXPECT_EQ(parseUnsignedArg("--seed", "18446744073709551615", UINT64_MAX), UINT64_MAX);
  for (const char* bad : {"-1", "4294967297", "99999999999999999999999", "", "3x", " 3", "+3", "0x10", "1e3", "51"}) {
    SCOPED_TRACE(bad);
    try {
      parseUnsignedArg("--skip", bad, 50);
      ADD_FAILURE() << "accepted";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--skip = ", 0), 0u) << e.what();
      expectNames(e.what(), "must be an integer in [0, 50]");
    }
  }
  EXPECT_THROW(parseUnsignedArg("--seed", "18446744073709551616", UINT64_MAX), InvalidInput);
}

}  // namespace
}  // namespace tractor_coop
