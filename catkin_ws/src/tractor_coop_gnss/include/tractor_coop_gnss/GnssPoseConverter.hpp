#pragma once

#include <GeographicLib/LocalCartesian.hpp>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>

#include "tractor_coop_core/common/YamlRead.hpp"

namespace tractor_coop_gnss {

/// Where the map frame lies on the Earth and how good a fix must be to steer by. Read from
/// config/field/datum.yaml (`gnss_input:`); names in errors are the YAML paths.
struct GnssInputOptions {
  double datum_latitude_deg = 0.0;   ///< map origin (a field corner), WGS84
  double datum_longitude_deg = 0.0;
  double datum_altitude = 0.0;       ///< ellipsoidal height of the origin, m
  /// Direction of the map x axis (along the rows), counter-clockwise from east, rad. ENU -> map is
  /// a rotation about up by -map_yaw.
  double map_yaw = 0.0;
  /// Antenna phase centre in base_link (x forward, y left, z up), m: the tractor config's
  /// gnss.antenna_offset, so the pose is of the rear-axle centre the planner and tracker use.
  Eigen::Vector3d antenna_offset{0.0, 0.0, 0.0};
  /// Heading of the IMU's x axis relative to base_link x, rad (mounting correction).
  double imu_yaw_offset = 0.0;
  /// Lowest sensor_msgs/NavSatStatus status to steer by: 2 (GBAS_FIX) is how RTK receiver drivers
  /// report an RTK fixed solution; 0 would accept a plain single-point fix (metres of error).
  int min_fix_status = 2;
  /// Largest horizontal standard deviation accepted when the receiver reports a covariance, m.
  double max_horizontal_std = 0.05;
  /// Fastest the tractor can move, m/s: a fix farther from the previous one than max_speed * dt +
  /// max_jump is a jump (a wrong RTK ambiguity fix, multipath), not motion.
  double max_speed = 5.0;
  double max_jump = 0.5;  ///< m
  /// Farthest the tractor can travel after the last accepted fix while the pose is degraded, m: the
  /// navigator holds it then, so this is its stopping distance (dead time included). Caps the
  /// max_speed * dt allowance, so an offset that persists (a wrong fix that stays) is never
  /// mistaken for motion, however long the degradation lasts.
  double max_held_travel = 4.0;
  double imu_timeout = 0.5;   ///< s, older IMU orientation makes the pose degraded
  int recover_epochs = 5;     ///< consecutive good fixes needed (at start, after a degradation) to steer again

  /// Throws tractor_coop::InvalidInput naming `name`.<field>.
  void validate(const std::string& name) const;
  /// Reads the `gnss_input:` map of `root` (datum, map_yaw_deg, thresholds) and takes the antenna
  /// offset from `tractor` (a tractor config: gnss.antenna_offset). Validated.
  static GnssInputOptions fromYaml(const tractor_coop::YamlReader& root, const tractor_coop::YamlReader& tractor);
};

/// One sensor_msgs/NavSatFix as plain values.
struct FixSample {
  double stamp = 0.0;  ///< s
  int status = -1;     ///< NavSatStatus: -1 no fix, 0 fix, 1 SBAS, 2 GBAS (RTK)
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude = 0.0;
  bool covariance_known = false;  ///< position_covariance_type != UNKNOWN
  double variance_east = 0.0;     ///< m^2, position_covariance[0]
  double variance_north = 0.0;    ///< m^2, position_covariance[4]
};

/// One sensor_msgs/Imu orientation (REP 145: the IMU frame relative to ENU).
struct ImuSample {
  double stamp = 0.0;  ///< s
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// What one fix gives: the base_link pose in the map frame and whether it may be steered by.
struct PoseResult {
  bool degraded = true;     ///< true: do not steer by this pose (the node then publishes no pose)
  std::string reason;       ///< why degraded ("" when good)
  Eigen::Vector3d position{0.0, 0.0, 0.0};  ///< base_link origin in map, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< base_link in map
  double yaw = 0.0;         ///< of orientation, rad
  Eigen::Vector3d antenna{0.0, 0.0, 0.0};   ///< antenna in map, m (before the lever-arm correction)
};

/// NavSatFix + Imu -> base_link pose in the map frame, without ROS. Geodetic to local with
/// GeographicLib::LocalCartesian (ENU tangent plane at the datum), rotated into the map frame, the
/// antenna lever arm removed with the full IMU attitude (2.6 m of mast at 5 degrees of roll is
/// 23 cm sideways). A fix is degraded when its status or covariance is too poor, when it jumps
/// farther than the tractor can move, or when the IMU is silent; recover_epochs good fixes in a
/// row are needed (at start and after every degradation) before it is good again.
class GnssPoseConverter {
 public:
  explicit GnssPoseConverter(const GnssInputOptions& options);

  void onImu(const ImuSample& imu);
  PoseResult onFix(const FixSample& fix);

  /// Geodetic -> map (no lever arm): ENU at the datum rotated by -map_yaw.
  Eigen::Vector3d toMap(double latitude_deg, double longitude_deg, double altitude) const;
  /// map -> geodetic (latitude_deg, longitude_deg, altitude); the inverse of toMap.
  Eigen::Vector3d toGeodetic(const Eigen::Vector3d& map_point) const;
  /// The IMU orientation (ENU) expressed as base_link's orientation in the map frame.
  Eigen::Quaterniond toMapOrientation(const Eigen::Quaterniond& imu_enu) const;

  const GnssInputOptions& options() const { return options_; }
  /// Fixes rejected so far (diagnostics).
  std::uint64_t fixesDegraded() const { return degraded_count_; }

 private:
  GnssInputOptions options_;
  GeographicLib::LocalCartesian local_;
  Eigen::Quaterniond map_from_enu_;
  bool have_imu_ = false;
  ImuSample imu_;
  bool have_last_ = false;  ///< last accepted antenna position (jump reference)
  Eigen::Vector3d last_antenna_{0.0, 0.0, 0.0};
  double last_stamp_ = 0.0;
  int good_streak_ = 0;
  std::uint64_t degraded_count_ = 0;
};

}  // namespace tractor_coop_gnss
