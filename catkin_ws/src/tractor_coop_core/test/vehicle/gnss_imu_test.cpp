#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tractor_coop_core/vehicle/GnssImu.hpp"

using namespace tractor_coop;

namespace {
struct Stats {
  double mean_x = 0, mean_y = 0, std_x = 0, std_y = 0, mean_h = 0, std_h = 0;
};

Stats sample(const GnssParams& g, const Pose2& truth, int n, std::uint64_t seed) {
  GnssImuSensor sensor(g, seed);
  double sx = 0, sy = 0, sxx = 0, syy = 0, sh = 0, shh = 0;
  for (int i = 0; i < n; ++i) {
    const GnssImuMeasurement m = sensor.measure(truth);
    const Eigen::Vector2d e = m.antenna - sensor.antennaPosition(truth);
    const double eh = wrapAngle(m.pose.yaw - truth.yaw);
    sx += e.x();
    sy += e.y();
    sxx += e.x() * e.x();
    syy += e.y() * e.y();
    sh += eh;
    shh += eh * eh;
  }
  Stats s;
  s.mean_x = sx / n;
  s.mean_y = sy / n;
  s.std_x = std::sqrt(sxx / n - s.mean_x * s.mean_x);
  s.std_y = std::sqrt(syy / n - s.mean_y * s.mean_y);
  s.mean_h = sh / n;
  s.std_h = std::sqrt(shh / n - s.mean_h * s.mean_h);
  return s;
}
}  // namespace

TEST(GnssImuSensor, WhiteNoiseHasTheConfiguredStatistics) {
  GnssParams g;
  g.rtk_noise_std = 0.025;
  g.heading_noise_std = 0.0035;
  const int n = 40000;
  const Stats s = sample(g, {10.0, 5.0, 0.7}, n, 42);
  // Sample std of n normals is within ~3 / sqrt(2n) relative of the truth (3 sigma).
  const double rel = 3.0 / std::sqrt(2.0 * n);
  EXPECT_NEAR(s.std_x, 0.025, 0.025 * rel);
  EXPECT_NEAR(s.std_y, 0.025, 0.025 * rel);
  EXPECT_NEAR(s.std_h, 0.0035, 0.0035 * rel);
  EXPECT_NEAR(s.mean_x, 0.0, 3.0 * 0.025 / std::sqrt(n));
  EXPECT_NEAR(s.mean_y, 0.0, 3.0 * 0.025 / std::sqrt(n));
  EXPECT_NEAR(s.mean_h, 0.0, 3.0 * 0.0035 / std::sqrt(n));
}

TEST(GnssImuSensor, CorrelatedNoiseKeepsItsStdAndIsCorrelatedOverItsTime) {
  GnssParams g;
  g.rtk_noise_std = 0.025;
  g.rtk_noise_correlation_time = 2.0;
  g.period = 0.1;
  GnssImuSensor sensor(g, 7);
  const Pose2 truth{0.0, 0.0, 0.0};
  const int n = 200000;
  std::vector<double> ex(n);
  for (int i = 0; i < n; ++i) ex[i] = (sensor.measure(truth).antenna - sensor.antennaPosition(truth)).x();
  double s2 = 0, c1 = 0;
  for (int i = 0; i < n; ++i) s2 += ex[i] * ex[i];
  for (int i = 0; i + 20 < n; ++i) c1 += ex[i] * ex[i + 20];  // lag 2 s = one correlation time
  const double var = s2 / n;
  EXPECT_NEAR(std::sqrt(var), 0.025, 0.025 * 0.05);
  EXPECT_NEAR(c1 / (n - 20) / var, std::exp(-1.0), 0.05);
}

TEST(GnssImuSensor, AntennaOffsetIsCorrectedBackToBaseLink) {
  GnssParams g;
  g.antenna_offset = {1.2, 0.3, 2.6};
  g.rtk_noise_std = 0.0;
  g.heading_noise_std = 0.0;
  GnssImuSensor sensor(g, 1);
  const Pose2 truth{5.0, -3.0, 2.0};
  const GnssImuMeasurement m = sensor.measure(truth);
  const Eigen::Vector2d expected_antenna = truth.toMap({1.2, 0.3});
  EXPECT_NEAR(m.antenna.x(), expected_antenna.x(), 1e-12);
  EXPECT_NEAR(m.antenna.y(), expected_antenna.y(), 1e-12);
  EXPECT_NEAR(m.pose.x, truth.x, 1e-12);
  EXPECT_NEAR(m.pose.y, truth.y, 1e-12);
  EXPECT_NEAR(m.pose.yaw, truth.yaw, 1e-12);
  EXPECT_EQ(m.fix, GnssFix::RtkFixed);

  // A heading bias turns the lever arm: base_link comes out displaced by offset x bias.
  g.heading_bias = 0.01;
  GnssImuSensor biased(g, 1);
  const GnssImuMeasurement b = biased.measure({0.0, 0.0, 0.0});
  EXPECT_NEAR(b.pose.yaw, 0.01, 1e-12);
  EXPECT_NEAR(b.pose.y, -(1.2 * std::sin(0.01)) + 0.3 * (1.0 - std::cos(0.01)), 1e-12);
}

TEST(GnssImuSensor, SameSeedIsBitIdenticalAndOtherSeedsDiffer) {
  const GnssParams g;
  GnssImuSensor a(g, 123), b(g, 123), c(g, 124);
  bool any_diff = false;
  for (int i = 0; i < 1000; ++i) {
    const Pose2 truth{i * 0.1, 0.0, 0.0};
    const GnssImuMeasurement ma = a.measure(truth), mb = b.measure(truth), mc = c.measure(truth);
    ASSERT_EQ(ma.pose.x, mb.pose.x);
    ASSERT_EQ(ma.pose.y, mb.pose.y);
    ASSERT_EQ(ma.pose.yaw, mb.pose.yaw);
    any_diff = any_diff || ma.pose.x != mc.pose.x;
  }
  EXPECT_TRUE(any_diff);
}

TEST(GnssImuSensor, FixLossHoldsTheLastPoseAndFloatIsNoisier) {
  GnssParams g;
  GnssImuSensor sensor(g, 5);
  const GnssImuMeasurement fixed = sensor.measure({1.0, 1.0, 0.0});
  sensor.setFix(GnssFix::None);
  const GnssImuMeasurement lost = sensor.measure({50.0, 1.0, 0.0});
  EXPECT_EQ(lost.fix, GnssFix::None);
  EXPECT_EQ(lost.pose.x, fixed.pose.x);
  sensor.setFix(GnssFix::Float);
  double s2 = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const GnssImuMeasurement m = sensor.measure({0.0, 0.0, 0.0});
    EXPECT_EQ(m.fix, GnssFix::Float);
    s2 += (m.antenna - sensor.antennaPosition({0.0, 0.0, 0.0})).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(s2 / (2 * n)), g.float_noise_std, 0.02);
}
