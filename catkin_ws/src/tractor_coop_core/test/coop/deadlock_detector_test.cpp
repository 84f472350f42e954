#include <gtest/gtest.h>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/coop/DeadlockDetector.hpp"

using namespace tractor_coop;
using Eigen::Vector2d;

namespace {
DeadlockOptions timeout(double t) {
  DeadlockOptions o;
  o.timeout = t;
  return o;
}
}  // namespace

TEST(DeadlockDetector, FiresAfterTimeoutAndNotBefore) {
  DeadlockDetector d(timeout(10.0));
  EXPECT_FALSE(d.update(0.5, {0, 0}, {5, 5}, false, false));  // reference
  for (int i = 1; i < 20; ++i) ASSERT_FALSE(d.update(0.5, {0, 0}, {5, 5}, false, false)) << i;
  EXPECT_DOUBLE_EQ(d.stillTime(), 9.5);
  EXPECT_TRUE(d.update(0.5, {0, 0}, {5, 5}, false, false));
  EXPECT_TRUE(d.deadlocked());
  EXPECT_TRUE(d.update(0.5, {30, 0}, {5, 5}, false, false));  // latched
  d.reset();
  EXPECT_FALSE(d.deadlocked());
}

TEST(DeadlockDetector, EitherTractorMovingRestartsTheWatch) {
  DeadlockDetector d(timeout(10.0));
  d.update(1.0, {0, 0}, {5, 5}, false, false);
  for (int i = 0; i < 9; ++i) d.update(1.0, {0, 0}, {5, 5}, false, false);
  EXPECT_DOUBLE_EQ(d.stillTime(), 9.0);
  EXPECT_FALSE(d.update(1.0, {0, 0}, {5.3, 5}, false, false));  // RT2 moved 0.3 m > 0.2 m
  EXPECT_DOUBLE_EQ(d.stillTime(), 0.0);
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(d.update(1.0, {0, 0}, {5.3, 5}, false, false));
  EXPECT_TRUE(d.update(1.0, {0, 0}, {5.3, 5}, false, false));
}

TEST(DeadlockDetector, NoiseBelowEpsilonIsNotMovement) {
  DeadlockDetector d(timeout(3.0));
  d.update(1.0, {0, 0}, {5, 5}, false, false);
  EXPECT_FALSE(d.update(1.0, {0.03, -0.02}, {5.02, 5.0}, false, false));
  EXPECT_FALSE(d.update(1.0, {-0.03, 0.02}, {4.98, 5.01}, false, false));
  EXPECT_TRUE(d.update(1.0, {0.01, 0.0}, {5.0, 4.99}, false, false));
}

TEST(DeadlockDetector, OneFinishedTractorStillCountsBothFinishedNever) {
  DeadlockDetector one(timeout(2.0));
  one.update(1.0, {0, 0}, {5, 5}, true, false);
  one.update(1.0, {0, 0}, {5, 5}, true, false);
  EXPECT_TRUE(one.update(1.0, {0, 0}, {5, 5}, true, false));  // RT2 stuck although RT1 is done

  DeadlockDetector both(timeout(2.0));
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(both.update(1.0, {0, 0}, {5, 5}, true, true));
}

TEST(DeadlockDetector, RejectsBadOptionsAndInputs) {
  EXPECT_THROW(DeadlockDetector(timeout(0.0)), InvalidInput);
  DeadlockOptions o;
  o.move_epsilon = -1;
  EXPECT_THROW(DeadlockDetector{o}, InvalidInput);
  DeadlockDetector d(timeout(1.0));
  EXPECT_THROW(d.update(0.0, {0, 0}, {0, 0}, false, false), InvalidInput);
  EXPECT_THROW(d.update(0.1, {NAN, 0}, {0, 0}, false, false), InvalidInput);
}
