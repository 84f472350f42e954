#include <gtest/gtest.h>

#include <cmath>

#include "SafetyTestUtil.hpp"
#include "tractor_coop_core/safety/CircleZone.hpp"

using namespace tractor_coop;
using safety_test::errorOf;
using safety_test::rt1;
using safety_test::rt2;

TEST(CircleZone, RadiusIsEq1ForThePapersTractors) {
  // Eq. 1: sqrt((l_width/2)^2 + max(l_front, l_rear)^2).
  EXPECT_NEAR(circleRadius(rt1()), std::sqrt(1.15 * 1.15 + 3.0 * 3.0), 1e-12);  // 3.2128647653
  EXPECT_NEAR(circleRadius(rt2()), std::sqrt(1.15 * 1.15 + 3.3 * 3.3), 1e-12);  // 3.4946387...
  EXPECT_NEAR(circleRadius(rt1()), 3.2128647653, 1e-10);
  // max() picks the rear when it is the longer side.
  EXPECT_NEAR(circleRadius(TractorFootprint{2.0, 1.0, 4.0}), std::sqrt(1.0 + 16.0), 1e-12);
}

TEST(CircleZone, DistanceIsEq2AndIgnoresHeading) {
  const double r1 = std::sqrt(1.15 * 1.15 + 9.0), r2 = std::sqrt(1.15 * 1.15 + 3.3 * 3.3);
  // Nose to tail, 12 m apart (the paper's formation spacing): 12 - r1 - r2 = 5.2925 m.
  EXPECT_NEAR(circleZoneDistance({12, 0, 0}, rt1(), {0, 0, 0}, rt2()), 12.0 - r1 - r2, 1e-12);
  EXPECT_NEAR(circleZoneDistance({12, 0, 0}, rt1(), {0, 0, 0}, rt2()), 5.29249, 1e-5);
  // Diagonal 3-4-5 offset; yaw does not matter for a circle.
  EXPECT_NEAR(circleZoneDistance({0, 0, 0.3}, rt1(), {6, 8, -2.0}, rt2()), 10.0 - r1 - r2, 1e-12);
  // Side by side on adjacent 2.2 m swaths the circles overlap: negative clearance.
  EXPECT_NEAR(circleZoneDistance({0, 2.2, 0}, rt1(), {0, 0, 0}, rt2()), 2.2 - r1 - r2, 1e-12);
  EXPECT_LT(circleZoneDistance({0, 2.2, 0}, rt1(), {0, 0, 0}, rt2()), 0.0);
  // Symmetric in its arguments.
  EXPECT_DOUBLE_EQ(circleZoneDistance({1, 2, 0}, rt1(), {7, -3, 1}, rt2()),
                   circleZoneDistance({7, -3, 1}, rt2(), {1, 2, 0}, rt1()));
}

TEST(CircleZone, RejectsBadInputs) {
  EXPECT_EQ(errorOf([] { circleZoneDistance({NAN, 0, 0}, rt1(), {0, 0, 0}, rt2()); }),
            "pose_a.x = nan: must be a finite number");
  EXPECT_EQ(errorOf([] { circleZoneDistance({0, 0, 0}, rt1(), {0, 0, INFINITY}, rt2()); }),
            "pose_b.yaw = inf: must be a finite number");
  EXPECT_EQ(errorOf([] { circleZoneDistance({0, 0, 0}, TractorFootprint{-2.3, 3, 2}, {0, 0, 0}, rt2()); }),
            "footprint_a.l_width = -2.3: must be > 0");
  EXPECT_EQ(errorOf([] { circleRadius(TractorFootprint{2.3, -3, 2}); }), "footprint.l_front = -3: must be >= 0");
}
