#include <gtest/gtest.h>

#include <cmath>

#include "tractor_coop_core/sim/TractorSums.hpp"

namespace tractor_coop {
namespace {

TEST(TractorSums, FinishesRmsAndMeansByHand) {
  TractorSums s;
  s.addLateral(0.3, true);
  s.addLateral(-0.4, true);
  s.addLateral(-1.0, false);
  s.addTurn(50.0, 10.0);
  s.addTurn(60.0, 0.0);
  TractorMetrics m;
  m.wait_per_turn = {10.0, 0.0, 5.0};
  s.finish(m);
  EXPECT_NEAR(m.lateral_rms_pass, std::sqrt((0.09 + 0.16) / 2.0), 1e-15);
  EXPECT_NEAR(m.lateral_rms_turn, 1.0, 1e-15);
  EXPECT_NEAR(m.mean_wait_per_turn, 5.0, 1e-15);
  EXPECT_NEAR(m.turn_time_mean, 55.0, 1e-12);
  EXPECT_NEAR(m.turn_drive_time_mean, 50.0, 1e-12);
}

TEST(TractorSums, NothingCountedIsZeroNotNaN) {
  TractorMetrics m;
  m.lateral_rms_pass = m.lateral_rms_turn = m.mean_wait_per_turn = m.turn_time_mean = m.turn_drive_time_mean = 9.0;
  TractorSums{}.finish(m);
  EXPECT_EQ(m.lateral_rms_pass, 0.0);
  EXPECT_EQ(m.lateral_rms_turn, 0.0);
  EXPECT_EQ(m.mean_wait_per_turn, 0.0);
  EXPECT_EQ(m.turn_time_mean, 0.0);
  EXPECT_EQ(m.turn_drive_time_mean, 0.0);
}

}  // namespace
}  // namespace tractor_coop
