// Table-driven bad-configuration test: every row takes the shipped, valid field job (scenario
// adjacent_rectangle with its field and both tractor configs, RT1's field link config, the field
// datum, a pairing key), breaks one parameter, loads it the way the nodes do at start-up, and
// asserts the load fails with tractor_coop::InvalidInput whose message names that parameter.
// Built by tractor_coop_gnss (test only); run by test/config_validation_test.sh, which also starts
// the real navigator with bad parameters and checks no CAN frame is sent.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"
#include "tractor_coop_gnss/GnssPoseConverter.hpp"
#include "tractor_coop_link/LinkConfig.hpp"
#include "tractor_coop_link/PairingKey.hpp"

namespace {

const std::string kRepo = TRACTOR_COOP_REPO_DIR;

/// Which document of the job a row breaks.
enum class Target { Scenario, Field, Rt1, Rt2, Link, Datum, KeyFile };

struct BadConfig {
  const char* label;     ///< test name suffix
  Target target;
  const char* key;       ///< dotted path in the document ("" for KeyFile rows)
  const char* value;     ///< YAML text of the new value; nullptr deletes the key
  const char* expected;  ///< the parameter name the error must contain
};

// At least 30 rows (the issue); each a different way a field job can be misconfigured.
const std::vector<BadConfig> kRows = {
    // Tractor dimensions and model (config/tractors/rt1.yaml, rt2.yaml).
    {"rt1_zone_width_negative", Target::Rt1, "footprint.l_width", "-2.3", "footprint.l_width"},
    {"rt1_zone_front_negative", Target::Rt1, "footprint.l_front", "-3.0", "footprint.l_front"},
    // Eq. 3-12 measure the zone front from the rear axle: 0 leaves the tractor's front outside it.
    {"rt1_zone_front_zero", Target::Rt1, "footprint.l_front", "0.0", "footprint.l_front"},
    {"rt2_zone_rear_nan", Target::Rt2, "footprint.l_rear", ".nan", "footprint.l_rear"},
    {"rt1_wheelbase_zero", Target::Rt1, "vehicle.wheelbase", "0.0", "vehicle.wheelbase"},
    {"rt1_wheelbase_missing", Target::Rt1, "vehicle.wheelbase", nullptr, "vehicle.wheelbase"},
    {"rt1_turn_radius_negative", Target::Rt1, "vehicle.min_turn_radius", "-4.0", "vehicle.min_turn_radius"},
    {"rt2_steer_angle_beyond_90", Target::Rt2, "vehicle.max_steer_angle_deg", "95.0", "vehicle.max_steer_angle_deg"},
    {"rt1_dead_time_nan", Target::Rt1, "vehicle.dead_time", ".nan", "vehicle.dead_time"},
    {"rt1_max_decel_zero", Target::Rt1, "vehicle.max_decel", "0.0", "vehicle.max_decel"},
    {"rt2_max_speed_negative", Target::Rt2, "vehicle.max_speed_kmh", "-15.0", "vehicle.max_speed_kmh"},
    {"rt1_unknown_model", Target::Rt1, "type", "hovercraft", "type"},
    {"rt1_id_of_another_tractor", Target::Rt1, "id", "rt2", "id"},
    {"rt1_antenna_offset_two_values", Target::Rt1, "gnss.antenna_offset", "[0.9, 0.0]", "gnss.antenna_offset"},
    {"rt2_gnss_period_zero", Target::Rt2, "gnss.period", "0.0", "gnss.period"},
    {"rt1_tracker_bandwidth_negative", Target::Rt1, "tracker.bandwidth", "-0.6", "tracker.bandwidth"},
    {"rt1_tracker_unknown_key", Target::Rt1, "tracker.bandwith", "0.6", "bandwith"},
    // Field (config/fields/paper.yaml).
    {"field_row_length_zero", Target::Field, "field.row_length", "0.0", "field.row_length"},
    {"field_no_swaths", Target::Field, "field.swaths", "0", "field.swaths"},
    {"field_swath_width_negative", Target::Field, "field.swath_width", "-2.2", "field.swath_width"},
    {"field_headland_nan", Target::Field, "field.headland_depth", ".nan", "field.headland_depth"},
    {"field_row_length_missing", Target::Field, "field.row_length", nullptr, "field.row_length"},
    {"field_swath_width_missing", Target::Field, "field.swath_width", nullptr, "field.swath_width"},
    {"field_headland_depth_missing", Target::Field, "field.headland_depth", nullptr, "field.headland_depth"},
    {"field_unknown_type", Target::Field, "field.type", "hexagon", "field.type"},
    // Planner, formation, cooperation, loop (the scenario file).
    {"unknown_pass_order", Target::Scenario, "planner.order", "zigzag", "planner.order"},
    {"skip_negative", Target::Scenario, "planner", "{order: skip, skip: -1, turn_speed_kmh: 1.9}", "planner.skip"},
    // The planner names the headland the turn of a 9 m radius cannot fit into (with the need).
    {"turn_radius_exceeds_headland", Target::Scenario, "planner.min_turn_radius", "9.0", "field.headland_depth"},
    {"turn_radius_below_tractors", Target::Scenario, "planner.min_turn_radius", "2.0", "min_turn_radius"},
    {"turn_speed_zero", Target::Scenario, "planner.turn_speed_kmh", "0.0", "planner.turn_speed_kmh"},
    {"point_spacing_zero", Target::Scenario, "planner.pass_point_spacing", "0.0", "planner.pass_point_spacing"},
    {"spacing_below_eq17", Target::Scenario, "formation.set_spacing", "6.0", "formation.set_spacing"},
    {"spacing_negative", Target::Scenario, "formation.set_spacing", "-12.0", "formation.set_spacing"},
    {"unknown_safety_model", Target::Scenario, "cooperation.safety_model", "triangle", "cooperation.safety_model"},
    {"zone_limit_negative", Target::Scenario, "cooperation.zone_limit_rectangle", "-0.5", "cooperation.zone_limit_rectangle"},
    {"prediction_horizon_nan", Target::Scenario, "cooperation.prediction_horizon", ".nan", "cooperation.prediction_horizon"},
    {"unknown_mode", Target::Scenario, "mode", "trio", "mode"},
    {"sim_dt_zero", Target::Scenario, "sim.dt", "0.0", "sim.dt"},
    {"scenario_key_typo", Target::Scenario, "planer", "{order: adjacent}", "planer"},
    {"rt2_tractor_missing", Target::Scenario, "tractors.rt2", nullptr, "tractors.rt2"},
    {"rt1_tractor_file_missing", Target::Scenario, "tractors.rt1", "tractors/no_such_tractor.yaml", "tractors.rt1"},
    {"field_file_missing", Target::Scenario, "field", "fields/no_such_field.yaml", "field"},
    // Radio link (config/field/link_rt1.yaml) and the pairing key.
    {"link_watchdog_zero", Target::Link, "link.watchdog.timeout_s", "0.0", "watchdog.timeout_s"},
    {"link_heartbeat_negative", Target::Link, "link.heartbeat_period_s", "-0.1", "link.heartbeat_period_s"},
    {"link_peer_is_self", Target::Link, "link.peer_id", "rt1", "link.peer_id"},
    {"link_self_id_not_a_tractor", Target::Link, "link.self_id", "rt9", "link.self_id"},
    {"link_unknown_key", Target::Link, "link.watchdog.timeout", "0.5", "timeout"},
    {"key_file_31_bytes", Target::KeyFile, "short", nullptr, "pair.key"},
    {"key_file_world_readable", Target::KeyFile, "mode0644", nullptr, "pair.key"},
    // GNSS datum (config/field/datum.yaml).
    {"datum_latitude_beyond_pole", Target::Datum, "gnss_input.datum.latitude_deg", "91.0", "gnss_input.datum.latitude_deg"},
    {"datum_longitude_missing", Target::Datum, "gnss_input.datum.longitude_deg", nullptr, "longitude_deg"},
    {"datum_min_fix_status_unknown", Target::Datum, "gnss_input.min_fix_status", "5", "gnss_input.min_fix_status"},
};

YAML::Node loadYaml(const std::string& file) { return YAML::LoadFile(file); }

void writeYaml(const std::string& file, const YAML::Node& node) {
  std::ofstream out(file);
  out << node << "\n";
}

/// Sets (or with value == nullptr deletes) the dotted `key` of `doc`.
void applyOverride(YAML::Node doc, const std::string& key, const char* value) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  YAML::Node node = doc;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = node[parts[i]];
    if (!next.IsMap()) {
      // An inline flow map written as a scalar key does not occur in the shipped files.
      ASSERT_TRUE(next.IsMap()) << parts[i] << " of " << key << " is not a map";
    }
    node.reset(next);
  }
  if (value == nullptr) {
    ASSERT_TRUE(node.remove(parts.back())) << key << " not present in the base config";
  } else {
    node[parts.back()] = YAML::Load(value);
  }
}

class JobFiles {
 public:
  JobFiles() {
    char tmpl[] = "/tmp/config_validation_test.XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    scenario = loadYaml(kRepo + "/config/scenarios/adjacent_rectangle.yaml");
    field = loadYaml(kRepo + "/config/fields/paper.yaml");
    rt1 = loadYaml(kRepo + "/config/tractors/rt1.yaml");
    rt2 = loadYaml(kRepo + "/config/tractors/rt2.yaml");
    link = loadYaml(kRepo + "/config/field/link_rt1.yaml");
    datum = loadYaml(kRepo + "/config/field/datum.yaml");
    ::mkdir((dir_ + "/tractors").c_str(), 0755);
    ::mkdir((dir_ + "/fields").c_str(), 0755);
    // The copy refers to its own files (the shipped one names fields/paper.yaml, tractors/rtN.yaml).
    scenario["field"] = "fields/paper.yaml";
    scenario["tractors"]["rt1"] = "tractors/rt1.yaml";
    scenario["tractors"]["rt2"] = "tractors/rt2.yaml";
    key_file = dir_ + "/pair.key";
    link["link"]["key_file"] = key_file;
  }
  ~JobFiles() { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  YAML::Node& doc(Target t) {
    switch (t) {
      case Target::Scenario: return scenario;
      case Target::Field: return field;
      case Target::Rt1: return rt1;
      case Target::Rt2: return rt2;
      case Target::Link: return link;
      default: return datum;
    }
  }

  /// Writes everything and loads it as the nodes do; returns the InvalidInput message, "" when it
  /// loaded (or the text of any other exception, prefixed, which counts as a wrong kind of failure).
  std::string load(const char* key_fault = nullptr) {
    writeYaml(dir_ + "/scenario.yaml", scenario);
    writeYaml(dir_ + "/fields/paper.yaml", field);
    writeYaml(dir_ + "/tractors/rt1.yaml", rt1);
    writeYaml(dir_ + "/tractors/rt2.yaml", rt2);
    writeYaml(dir_ + "/link.yaml", link);
    writeYaml(dir_ + "/datum.yaml", datum);
    writeKey(key_fault);
    try {
      // navigator / server: tractor_coop_ros::loadJob = fromFile + plan.
      const auto s = tractor_coop::ScenarioOptions::fromFile(dir_ + "/scenario.yaml");
      s.validate();
      tractor_coop::planFormation(s.field, s.plan);
      // link_client / server: the link config and the pairing key it names.
      const auto lc = tractor_coop::readLinkConfig(
          tractor_coop::YamlReader::fromFile(dir_ + "/link.yaml").child("link"));
      tractor_coop::PairingKey::fromFile(lc.key_file);
      // gnss_input: datum and the tractor's antenna.
      tractor_coop_gnss::GnssInputOptions::fromYaml(tractor_coop::YamlReader::fromFile(dir_ + "/datum.yaml"),
                                                   tractor_coop::YamlReader::fromFile(dir_ + "/tractors/rt1.yaml"));
    } catch (const tractor_coop::InvalidInput& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("NOT InvalidInput: ") + e.what();
    }
    return "";
  }

  std::string key_file;

 private:
  void writeKey(const char* fault) {
    ::unlink(key_file.c_str());
    const std::string bytes(fault != nullptr && std::string(fault) == "short" ? 31 : 32, '\x5a');
    std::ofstream(key_file, std::ios::binary) << bytes;
    ::chmod(key_file.c_str(), fault != nullptr && std::string(fault) == "mode0644" ? 0644 : 0600);
  }

  std::string dir_;
  YAML::Node scenario, field, rt1, rt2, link, datum;
};

TEST(ConfigValidation, TheBaseJobIsValid) {
  JobFiles job;
  EXPECT_EQ(job.load(), "");  // else every row below would pass for the wrong reason
}

TEST(ConfigValidation, TableHasAtLeast30Rows) { EXPECT_GE(kRows.size(), 30u); }

class BadConfigTest : public ::testing::TestWithParam<BadConfig> {};

TEST_P(BadConfigTest, FailsNamingTheParameter) {
  const BadConfig& row = GetParam();
  JobFiles job;
  std::string error;
  if (row.target == Target::KeyFile) {
    error = job.load(row.key);
  } else {
    applyOverride(job.doc(row.target), row.key, row.value);
    if (HasFatalFailure()) return;
    error = job.load();
  }
  ASSERT_FALSE(error.empty()) << row.key << " = " << (row.value ? row.value : "<deleted>") << " was accepted";
  EXPECT_EQ(error.rfind("NOT InvalidInput", 0), std::string::npos) << error;
  EXPECT_NE(error.find(row.expected), std::string::npos) << "error does not name " << row.expected << ": " << error;
}

INSTANTIATE_TEST_SUITE_P(Rows, BadConfigTest, ::testing::ValuesIn(kRows),
                         [](const ::testing::TestParamInfo<BadConfig>& info) { return std::string(info.param.label); });

}  // namespace
