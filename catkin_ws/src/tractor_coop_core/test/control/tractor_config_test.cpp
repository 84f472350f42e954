#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/control/PathTracker.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_core/vehicle/VehicleParams.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"

using namespace tractor_coop;
using tractor_coop::test_support::errorOf;

namespace {
std::string tractorFile(const std::string& id) {
  return std::string(TRACTOR_COOP_REPO_DIR) + "/config/tractors/" + id + ".yaml";
}
}  // namespace

// Every shipped tractor config loads and validates (so a broken config cannot ship).
class ShippedTractorConfig : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedTractorConfig, LoadsAndValidates) {
  const YamlReader doc = YamlReader::fromFile(tractorFile(GetParam()));
  EXPECT_EQ(doc.getString("id"), GetParam());
  const VehicleParams v = VehicleParams::fromYaml(doc);
  const GnssParams g = GnssParams::fromYaml(doc);
  const TrackerParams t = TrackerParams::fromYaml(doc);
  EXPECT_NO_THROW(v.validate("v"));
  EXPECT_NO_THROW(g.validate("g"));
  EXPECT_NO_THROW(t.validate("t"));
  EXPECT_DOUBLE_EQ(v.min_turn_radius, 4.0);          // paper
  EXPECT_NEAR(v.work_speed, 3.0 / 3.6, 1e-12);        // paper: 3.0 km/h
  EXPECT_NEAR(v.robot_max_speed, 3.5 / 3.6, 1e-12);   // paper: 3.5 km/h
  EXPECT_NEAR(v.max_speed, 15.0 / 3.6, 1e-12);        // paper: 15 km/h
  EXPECT_DOUBLE_EQ(v.dead_time, 1.8);                 // paper
  EXPECT_LE(1.0 / v.maxPlantCurvature(), v.min_turn_radius);
  EXPECT_GE(g.rtk_noise_std, 0.02);
  EXPECT_LE(g.rtk_noise_std, 0.03);
  // Keys other engineers read: keep them.
  for (const char* k : {"length", "width", "height", "mass"}) EXPECT_TRUE(doc.child("body").has(k)) << k;
  for (const char* k : {"l_width", "l_front", "l_rear"}) EXPECT_TRUE(doc.child("footprint").has(k)) << k;
}

INSTANTIATE_TEST_SUITE_P(Tractors, ShippedTractorConfig, ::testing::Values("rt1", "rt2"));

TEST(VehicleConfig, TypesMatchThePaper) {
  EXPECT_EQ(VehicleParams::fromYaml(YamlReader::fromFile(tractorFile("rt1"))).type, "wheel");
  EXPECT_EQ(VehicleParams::fromYaml(YamlReader::fromFile(tractorFile("rt2"))).type, "half_crawler");
}

TEST(VehicleConfig, ErrorsNameTheKeyAndValue) {
  const YAML::Node base = YAML::LoadFile(tractorFile("rt1"));
  auto with = [&base](const std::string& key, const std::string& value) {
    YAML::Node doc = YAML::Clone(base);
    doc["vehicle"][key] = YAML::Load(value);
    return YamlReader(doc, "tractors.rt1");
  };
  EXPECT_EQ(errorOf([&] { VehicleParams::fromYaml(with("wheelbase", "-2")); }),
            "tractors.rt1.vehicle.wheelbase = -2: must be in [0.5, 10]");
  EXPECT_EQ(errorOf([&] { VehicleParams::fromYaml(with("wheel_base", "2")); }),
            "tractors.rt1.vehicle.wheel_base = <unknown key>: is not a known parameter (typo?)");
  EXPECT_EQ(errorOf([&] { VehicleParams::fromYaml(with("robot_max_speed_kmh", "16.5")); }),
            "tractors.rt1.vehicle.robot_max_speed_kmh = 16.5: must not exceed tractors.rt1.vehicle.max_speed_kmh = 15");
  // A 4 m plan radius needs about 27 deg of lock with this wheelbase: 20 deg cannot reach it.
  const std::string e = errorOf([&] { VehicleParams::fromYaml(with("max_steer_angle_deg", "20")); });
  EXPECT_EQ(e.rfind("tractors.rt1.vehicle.min_turn_radius = 4: is tighter than the steering allows", 0), 0u) << e;

  YAML::Node doc = YAML::Clone(base);
  doc["type"] = "tracked";
  EXPECT_EQ(errorOf([&] { VehicleParams::fromYaml(YamlReader(doc, "")); }),
            "type = tracked: must be \"wheel\" or \"half_crawler\"");
  doc = YAML::Clone(base);
  doc["gnss"]["antenna_offset"] = YAML::Load("[1, 2]");
  EXPECT_EQ(errorOf([&] { GnssParams::fromYaml(YamlReader(doc, "")); }),
            "gnss.antenna_offset = <2 numbers>: must be [x, y, z] in m");
  doc = YAML::Clone(base);
  doc["tracker"]["bandwidth"] = 0;
  EXPECT_EQ(errorOf([&] { TrackerParams::fromYaml(YamlReader(doc, "")); }), "tracker.bandwidth = 0: must be in [0.05, 1.5]");
}
