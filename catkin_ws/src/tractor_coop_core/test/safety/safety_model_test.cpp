#include <gtest/gtest.h>

#include "SafetyTestUtil.hpp"
#include "tractor_coop_core/safety/CircleZone.hpp"
#include "tractor_coop_core/safety/SafetyModel.hpp"

using namespace tractor_coop;
using safety_test::errorOf;
using safety_test::rt1;
using safety_test::rt2;

TEST(SafetyModel, ParsesAndPrintsBothNames) {
  EXPECT_EQ(parseSafetyModel("circle"), SafetyModel::Circle);
  EXPECT_EQ(parseSafetyModel("rectangle"), SafetyModel::Rectangle);
  EXPECT_EQ(toString(SafetyModel::Circle), "circle");
  EXPECT_EQ(toString(SafetyModel::Rectangle), "rectangle");
  for (SafetyModel m : {SafetyModel::Circle, SafetyModel::Rectangle}) EXPECT_EQ(parseSafetyModel(toString(m)), m);
}

TEST(SafetyModel, RejectsUnknownNamesNamingTheParameter) {
  EXPECT_EQ(errorOf([] { parseSafetyModel("box"); }), "safety_model = box: must be \"circle\" or \"rectangle\"");
  EXPECT_EQ(errorOf([] { parseSafetyModel("Circle"); }), "safety_model = Circle: must be \"circle\" or \"rectangle\"");
  EXPECT_EQ(errorOf([] { parseSafetyModel("", "server.safety.model"); }),
            "server.safety.model = \"\": must be \"circle\" or \"rectangle\"");
}

TEST(SafetyModel, ZoneDistanceDispatchesToTheModel) {
  // Side by side on swaths 4.4 m apart (one path skipped): rectangle gap 4.4 - 2.3 = 2.1 m,
  // circle clearance 4.4 - r1 - r2 (negative: the circle model calls this unsafe).
  const Pose2 a{0, 4.4, 0}, b{0, 0, 0};
  EXPECT_NEAR(zoneDistance(SafetyModel::Rectangle, a, rt1(), b, rt2()), 2.1, 1e-12);
  EXPECT_DOUBLE_EQ(zoneDistance(SafetyModel::Circle, a, rt1(), b, rt2()), circleZoneDistance(a, rt1(), b, rt2()));
  EXPECT_LT(zoneDistance(SafetyModel::Circle, a, rt1(), b, rt2()), 0.0);
  // Overlap: rectangle clamps at 0, circle goes negative.
  EXPECT_EQ(zoneDistance(SafetyModel::Rectangle, {1, 0.5, 0.2}, rt1(), b, rt2()), 0.0);
  EXPECT_EQ(errorOf([] { zoneDistance(SafetyModel::Rectangle, {0, NAN, 0}, rt1(), {0, 0, 0}, rt2()); }),
            "pose_a.y = nan: must be a finite number");
  EXPECT_EQ(errorOf([] { zoneDistance(SafetyModel::Circle, {0, 0, 0}, rt1(), {0, 0, 0}, TractorFootprint{2, 1, -1}); }),
            "footprint_b.l_rear = -1: must be >= 0");
}
