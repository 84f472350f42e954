#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/common/Validate.hpp"

using namespace tractor_coop;

TEST(Validate, MessageNamesParameterAndValue) {
  try {
    requirePositive("tractors.rt1.l_width", -2.5);
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), "tractors.rt1.l_width = -2.5: must be > 0");
  }
}

TEST(Validate, RejectsNonFinite) {
  EXPECT_THROW(requireFinite("x", std::numeric_limits<double>::quiet_NaN()), InvalidInput);
  EXPECT_THROW(requireNonNegative("x", std::numeric_limits<double>::infinity()), InvalidInput);
  EXPECT_THROW(requireInRange("x", 2.0, 0.0, 1.0), InvalidInput);
  EXPECT_DOUBLE_EQ(requireInRange("x", 1.0, 0.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(requireNonNegative("x", 0.0), 0.0);
}

TEST(Pose2, ToMapRotatesCounterClockwise) {
  const Pose2 p{1.0, 2.0, M_PI / 2};
  const Eigen::Vector2d q = p.toMap({1.0, 0.0});  // one metre forward while facing +y
  EXPECT_NEAR(q.x(), 1.0, 1e-12);
  EXPECT_NEAR(q.y(), 3.0, 1e-12);
}

TEST(Pose2, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3 * M_PI), -M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(2 * M_PI + 0.1), 0.1, 1e-12);
}

TEST(Validate, FormatsValuesShortAndPlain) {
  EXPECT_EQ(formatValue(20.0), "20");
  EXPECT_EQ(formatValue(-2.5), "-2.5");
  EXPECT_EQ(formatValue(0.1), "0.1");
  EXPECT_EQ(formatValue(1e-7), "1e-07");
  EXPECT_EQ(formatValue(123456.0), "123456");
}
