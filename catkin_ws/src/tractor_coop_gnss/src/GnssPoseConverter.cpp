#include "tractor_coop_gnss/GnssPoseConverter.hpp"

#include <algorithm>
#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_gnss {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
}  // namespace

using tractor_coop::failInput;
using tractor_coop::requireInRange;
using tractor_coop::requirePositive;

void GnssInputOptions::validate(const std::string& name) const {
  requireInRange(name + ".datum.latitude_deg", datum_latitude_deg, -90.0, 90.0);
  requireInRange(name + ".datum.longitude_deg", datum_longitude_deg, -180.0, 180.0);
  requireInRange(name + ".datum.altitude", datum_altitude, -1000.0, 10000.0);
  requireInRange(name + ".map_yaw", map_yaw, -2.0 * M_PI, 2.0 * M_PI);
  for (int i = 0; i < 3; ++i) requireInRange(name + ".antenna_offset", antenna_offset[i], -10.0, 10.0);
  requireInRange(name + ".imu_yaw_offset", imu_yaw_offset, -M_PI, M_PI);
  if (min_fix_status < 0 || min_fix_status > 2)
    failInput(name + ".min_fix_status", std::to_string(min_fix_status), "must be 0 (fix), 1 (SBAS) or 2 (GBAS/RTK)");
  requirePositive(name + ".max_horizontal_std", max_horizontal_std);
  requirePositive(name + ".max_speed", max_speed);
  requirePositive(name + ".max_jump", max_jump);
  requirePositive(name + ".max_held_travel", max_held_travel);
  requirePositive(name + ".imu_timeout", imu_timeout);
  if (recover_epochs < 1 || recover_epochs > 1000)
    failInput(name + ".recover_epochs", std::to_string(recover_epochs), "must be 1..1000");
}

GnssInputOptions GnssInputOptions::fromYaml(const tractor_coop::YamlReader& root,
                                            const tractor_coop::YamlReader& tractor) {
  const tractor_coop::YamlReader r = root.child("gnss_input");
  r.rejectUnknownKeys({"datum", "map_yaw_deg", "imu_yaw_offset_deg", "min_fix_status", "max_horizontal_std",
                       "max_speed_kmh", "max_jump", "max_held_travel", "imu_timeout", "recover_epochs"});
  const tractor_coop::YamlReader d = r.child("datum");
  d.rejectUnknownKeys({"latitude_deg", "longitude_deg", "altitude"});
  GnssInputOptions o;
  o.datum_latitude_deg = requireInRange(d.name("latitude_deg"), d.getDouble("latitude_deg"), -90.0, 90.0);
  o.datum_longitude_deg = requireInRange(d.name("longitude_deg"), d.getDouble("longitude_deg"), -180.0, 180.0);
  o.datum_altitude = requireInRange(d.name("altitude"), d.getDouble("altitude"), -1000.0, 10000.0);
  o.map_yaw = requireInRange(r.name("map_yaw_deg"), r.getDouble("map_yaw_deg"), -360.0, 360.0) * kDegToRad;
  o.imu_yaw_offset =
      requireInRange(r.name("imu_yaw_offset_deg"), r.getDouble("imu_yaw_offset_deg", 0.0), -180.0, 180.0) * kDegToRad;
  o.min_fix_status = r.getInt("min_fix_status", o.min_fix_status);
  if (o.min_fix_status < 0 || o.min_fix_status > 2)
    failInput(r.name("min_fix_status"), std::to_string(o.min_fix_status), "must be 0 (fix), 1 (SBAS) or 2 (GBAS/RTK)");
  o.max_horizontal_std = requirePositive(r.name("max_horizontal_std"), r.getDouble("max_horizontal_std", o.max_horizontal_std));
  o.max_speed = requirePositive(r.name("max_speed_kmh"), r.getDouble("max_speed_kmh", o.max_speed * 3.6)) / 3.6;
  o.max_jump = requirePositive(r.name("max_jump"), r.getDouble("max_jump", o.max_jump));
  o.max_held_travel = requirePositive(r.name("max_held_travel"), r.getDouble("max_held_travel", o.max_held_travel));
  o.imu_timeout = requirePositive(r.name("imu_timeout"), r.getDouble("imu_timeout", o.imu_timeout));
  o.recover_epochs = r.getInt("recover_epochs", o.recover_epochs);
  if (o.recover_epochs < 1 || o.recover_epochs > 1000)
    failInput(r.name("recover_epochs"), std::to_string(o.recover_epochs), "must be 1..1000");

  const tractor_coop::YamlReader g = tractor.child("gnss");
  const std::vector<double> off = g.getDoubles("antenna_offset");
  if (off.size() != 3) failInput(g.name("antenna_offset"), std::to_string(off.size()) + " values", "must be [x, y, z]");
  for (double v : off) requireInRange(g.name("antenna_offset"), v, -10.0, 10.0);
  o.antenna_offset = Eigen::Vector3d(off[0], off[1], off[2]);
  o.validate(r.path());
  return o;
}

GnssPoseConverter::GnssPoseConverter(const GnssInputOptions& options)
    : options_(options),
      local_(options.datum_latitude_deg, options.datum_longitude_deg, options.datum_altitude),
      map_from_enu_(Eigen::AngleAxisd(-options.map_yaw, Eigen::Vector3d::UnitZ())) {
  options_.validate("gnss_input");
}

Eigen::Vector3d GnssPoseConverter::toMap(double latitude_deg, double longitude_deg, double altitude) const {
  Eigen::Vector3d enu;
  local_.Forward(latitude_deg, longitude_deg, altitude, enu.x(), enu.y(), enu.z());
  return map_from_enu_ * enu;
}

Eigen::Vector3d GnssPoseConverter::toGeodetic(const Eigen::Vector3d& map_point) const {
  const Eigen::Vector3d enu = map_from_enu_.conjugate() * map_point;
  Eigen::Vector3d geo;
  local_.Reverse(enu.x(), enu.y(), enu.z(), geo.x(), geo.y(), geo.z());
  return geo;
}

Eigen::Quaterniond GnssPoseConverter::toMapOrientation(const Eigen::Quaterniond& imu_enu) const {
  // base_link = IMU frame turned back by the mounting yaw.
  const Eigen::Quaterniond imu_from_base(Eigen::AngleAxisd(-options_.imu_yaw_offset, Eigen::Vector3d::UnitZ()));
  return (map_from_enu_ * imu_enu.normalized() * imu_from_base).normalized();
}

void GnssPoseConverter::onImu(const ImuSample& imu) {
  const auto& q = imu.orientation.coeffs();
  if (!std::isfinite(imu.stamp) || !q.allFinite() || q.norm() < 0.5) return;  // unusable sample (no orientation)
  imu_ = imu;
  have_imu_ = true;
}

PoseResult GnssPoseConverter::onFix(const FixSample& fix) {
  PoseResult out;
  const auto degrade = [&](const std::string& why) {
    out.degraded = true;
    out.reason = why;
    good_streak_ = 0;
    ++degraded_count_;
    return out;
  };
  if (!std::isfinite(fix.latitude_deg) || !std::isfinite(fix.longitude_deg) || !std::isfinite(fix.altitude) ||
      !std::isfinite(fix.stamp))
    return degrade("fix not finite");
  if (fix.status < options_.min_fix_status)
    return degrade("fix status " + std::to_string(fix.status) + " below " + std::to_string(options_.min_fix_status) +
                   (options_.min_fix_status == 2 ? " (RTK fix lost)" : ""));
  if (fix.covariance_known) {
    const double horizontal_std = std::sqrt(std::max(fix.variance_east, fix.variance_north));
    if (!(horizontal_std <= options_.max_horizontal_std))
      return degrade("horizontal std " + tractor_coop::formatValue(horizontal_std) + " m above " +
                     tractor_coop::formatValue(options_.max_horizontal_std) + " m");
  }
  if (!have_imu_) return degrade("no IMU orientation yet");
  if (std::fabs(fix.stamp - imu_.stamp) > options_.imu_timeout)
    return degrade("IMU orientation " + tractor_coop::formatValue(fix.stamp - imu_.stamp) + " s old");

  out.antenna = toMap(fix.latitude_deg, fix.longitude_deg, fix.altitude);
  out.orientation = toMapOrientation(imu_.orientation);
  out.position = out.antenna - out.orientation * options_.antenna_offset;
  const Eigen::Vector3d x_axis = out.orientation * Eigen::Vector3d::UnitX();
  out.yaw = std::atan2(x_axis.y(), x_axis.x());

  if (have_last_) {
    const double dt = std::max(0.0, fix.stamp - last_stamp_);
    const double moved = (out.antenna - last_antenna_).head<2>().norm();
    const double allowed = std::min(options_.max_speed * dt, options_.max_held_travel) + options_.max_jump;
    // The reference stays at the last accepted fix: a jump back to it is accepted at once. The
    // allowance grows with dt only up to max_held_travel: while degraded the navigator holds the
    // tractor, so an offset beyond its stopping distance stays a jump (a wrong fix), not motion.
    if (moved > allowed)
      return degrade("position jumped " + tractor_coop::formatValue(moved) + " m in " + tractor_coop::formatValue(dt) +
                     " s (allowed " + tractor_coop::formatValue(allowed) + " m)");
  }
  last_antenna_ = out.antenna;
  last_stamp_ = fix.stamp;
  have_last_ = true;
  if (good_streak_ < options_.recover_epochs) ++good_streak_;
  if (good_streak_ < options_.recover_epochs) {
    out.degraded = true;
    out.reason = "recovering: " + std::to_string(good_streak_) + "/" + std::to_string(options_.recover_epochs) +
                 " good fixes";
    return out;
  }
  out.degraded = false;
  out.reason.clear();
  return out;
}

}  // namespace tractor_coop_gnss
