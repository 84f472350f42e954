#include "tractor_coop_core/vehicle/GnssImu.hpp"

#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

void GnssParams::validate(const std::string& name) const {
  const std::string p = name.empty() ? "" : name + ".";
  requireFinite(p + "antenna_offset.x", antenna_offset.x());
  requireFinite(p + "antenna_offset.y", antenna_offset.y());
  requireFinite(p + "antenna_offset.z", antenna_offset.z());
  requireNonNegative(p + "rtk_noise_std", rtk_noise_std);
  requireNonNegative(p + "rtk_noise_correlation_time", rtk_noise_correlation_time);
  requireNonNegative(p + "float_noise_std", float_noise_std);
  requireNonNegative(p + "heading_noise_std", heading_noise_std);
  requireInRange(p + "heading_bias", heading_bias, -M_PI, M_PI);
  requirePositive(p + "period", period);
}

GnssParams GnssParams::fromYaml(const YamlReader& tractor) {
  const YamlReader r = tractor.child("gnss");
  r.rejectUnknownKeys({"antenna_offset", "rtk_noise_std", "rtk_noise_correlation_time", "float_noise_std",
                       "heading_noise_std_deg", "heading_bias_deg", "period"});
  GnssParams g;
  const std::vector<double> off = r.getDoubles("antenna_offset");
  if (off.size() != 3) {
    failInput(r.name("antenna_offset"), "<" + std::to_string(off.size()) + " numbers>", "must be [x, y, z] in m");
  }
  // Within the body of a tractor (docs/simulator.md, "Parameter ranges").
  for (std::size_t i = 0; i < 3; ++i) requireInRange(r.name("antenna_offset") + "[" + std::to_string(i) + "]", off[i], -10.0, 10.0);
  g.antenna_offset = {off[0], off[1], off[2]};
  // RTK fixed is centimetre-level: above 0.1 m it is not a fix; float is metre-level.
  g.rtk_noise_std = r.getDoubleIn("rtk_noise_std", 0.0, 0.1);
  g.rtk_noise_correlation_time = r.getDoubleIn("rtk_noise_correlation_time", 0.0, 600.0, 0.0);
  g.float_noise_std = r.getDoubleIn("float_noise_std", 0.0, 5.0);
  g.heading_noise_std = r.getDoubleIn("heading_noise_std_deg", 0.0, 5.0) * kDegToRad;
  // A GNSS-aided IMU heading biased by more than 2 deg is a mounting fault, not a setting.
  g.heading_bias = r.getDoubleIn("heading_bias_deg", -2.0, 2.0, 0.0) * kDegToRad;
  g.period = r.getDoubleIn("period", 0.02, 0.5);
  g.validate(r.path());
  return g;
}

GnssImuSensor::GnssImuSensor(const GnssParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  params_.validate("gnss");
}

double GnssImuSensor::gaussian() {
  // Marsaglia polar method: portable, unlike std::normal_distribution whose algorithm is unspecified.
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  double u, v, q;
  do {
    u = 2.0 * static_cast<double>(rng_() >> 11) * kScale - 1.0;
    v = 2.0 * static_cast<double>(rng_() >> 11) * kScale - 1.0;
    q = u * u + v * v;
  } while (q >= 1.0 || q == 0.0);
  const double f = std::sqrt(-2.0 * std::log(q) / q);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

Eigen::Vector2d GnssImuSensor::antennaPosition(const Pose2& base_link) const {
  return base_link.toMap({params_.antenna_offset.x(), params_.antenna_offset.y()});
}

GnssImuMeasurement GnssImuSensor::measure(const Pose2& truth, double elapsed) {
  if (!(elapsed > 0.0) || !std::isfinite(elapsed)) requirePositive("gnss elapsed", elapsed);
  // Draw every epoch's samples regardless of status, so a fault does not shift the later noise.
  const double n_x = gaussian();
  const double n_y = gaussian();
  const double n_h = gaussian();

  Eigen::Vector2d pos_noise;
  const double tau = params_.rtk_noise_correlation_time;
  if (tau > 0.0) {
    // Gauss-Markov: stationary std rtk_noise_std whatever the epoch length.
    if (!correlated_started_) {
      correlated_ = params_.rtk_noise_std * Eigen::Vector2d(n_x, n_y);
      correlated_started_ = true;
    } else {
      const double phi = std::exp(-elapsed / tau);
      const double drive = params_.rtk_noise_std * std::sqrt(1.0 - phi * phi);
      correlated_ = phi * correlated_ + drive * Eigen::Vector2d(n_x, n_y);
    }
    pos_noise = correlated_;
  } else {
    pos_noise = params_.rtk_noise_std * Eigen::Vector2d(n_x, n_y);
  }

  if (fix_ == GnssFix::None) {
    last_.fix = GnssFix::None;
    return last_;
  }
  if (fix_ == GnssFix::Float) pos_noise = params_.float_noise_std * Eigen::Vector2d(n_x, n_y);

  GnssImuMeasurement m;
  m.fix = fix_;
  m.antenna = antennaPosition(truth) + pos_noise;
  const double yaw = wrapNear(truth.yaw + params_.heading_bias + params_.heading_noise_std * n_h);
  // Back from the antenna to base_link with the measured heading (the navigator knows no better).
  const Pose2 at_antenna{m.antenna.x(), m.antenna.y(), yaw};
  const Eigen::Vector2d base = at_antenna.toMap({-params_.antenna_offset.x(), -params_.antenna_offset.y()});
  m.pose = {base.x(), base.y(), yaw};
  last_ = m;
  return m;
}

}  // namespace tractor_coop
