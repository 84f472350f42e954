#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"

namespace tractor_coop {

/// RTK-GNSS receiver plus IMU heading, as the tractor's navigator sees them. SI: m, rad, s.
struct GnssParams {
  /// Antenna position in base_link (x forward, y left, z up), m. z only documents the mounting:
  /// the model is planar (no roll/pitch lever-arm error).
  Eigen::Vector3d antenna_offset{0.9, 0.0, 2.62};
  double rtk_noise_std = 0.025;  ///< horizontal position noise per axis with an RTK fixed solution, m
  /// Correlation time of the position noise (first-order Gauss-Markov), s; 0 = white per epoch.
  double rtk_noise_correlation_time = 0.0;
  double float_noise_std = 0.3;    ///< per-axis noise while the solution is RTK float, m
  double heading_noise_std = 0.0035;  ///< IMU heading noise (white), rad
  double heading_bias = 0.0;          ///< constant IMU heading offset, rad
  double period = 0.1;                ///< receiver epoch (10 Hz), s: the step of measure(truth)

  /// Throws InvalidInput naming `name`.<field> and its value.
  void validate(const std::string& name) const;
  /// Reads the `gnss:` map of a tractor config document (angles in *_deg keys). Validated.
  static GnssParams fromYaml(const YamlReader& tractor);
};

/// Solution status of the receiver.
enum class GnssFix : std::uint8_t { None = 0, Float = 1, RtkFixed = 2 };

/// One epoch: the base_link pose estimate (antenna position corrected back by the offset, using
/// the noisy heading) and the raw noisy antenna position.
struct GnssImuMeasurement {
  Pose2 pose;
  Eigen::Vector2d antenna{0.0, 0.0};
  GnssFix fix = GnssFix::RtkFixed;
};

/// Seeded noise model of the GNSS/IMU pair: the same seed and truth sequence give bit-identical
/// measurements on any platform (own normal sampler over std::mt19937_64, whose output the
/// standard fixes). Allocation-free.
class GnssImuSensor {
 public:
  GnssImuSensor(const GnssParams& params, std::uint64_t seed);

  /// Measures the true base_link pose; one receiver epoch of `params.period` seconds.
  GnssImuMeasurement measure(const Pose2& truth) { return measure(truth, params_.period); }
  /// Same, with the time since the previous epoch given explicitly (> 0), s.
  GnssImuMeasurement measure(const Pose2& truth, double elapsed);

  /// Fault injection: forces the fix status. None holds the last pose estimate, Float uses
  /// float_noise_std. Default RtkFixed.
  void setFix(GnssFix fix) { fix_ = fix; }
  GnssFix fix() const { return fix_; }
  /// True position of the antenna for a base_link pose (no noise).
  Eigen::Vector2d antennaPosition(const Pose2& base_link) const;
  const GnssParams& params() const { return params_; }

 private:
  double gaussian();

  GnssParams params_;
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
  Eigen::Vector2d correlated_{0.0, 0.0};
  bool correlated_started_ = false;
  GnssFix fix_ = GnssFix::RtkFixed;
  GnssImuMeasurement last_;
};

}  // namespace tractor_coop
