#pragma once

#include <Eigen/Core>

#include <cmath>

namespace tractor_coop {

/// Planar pose in the map frame (REP 103: x east/along the rows, y left, yaw counter-clockwise
/// from +x, radians). For a tractor the origin is the rear-axle centre (base_link).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  Eigen::Vector2d position() const { return {x, y}; }
  /// Unit vector pointing forward along the body x axis.
  Eigen::Vector2d heading() const;
  /// Maps a point given in this pose's body frame (x forward, y left) into the map frame.
  Eigen::Vector2d toMap(const Eigen::Vector2d& body_point) const;
};

/// Wraps an angle to [-pi, pi).
double wrapAngle(double angle);

/// wrapAngle for an angle already within a few turns of [-pi, pi) (sums and differences of wrapped
/// angles): two compares instead of wrapAngle's fmod on the per-step paths.
inline double wrapNear(double a) {
  if (!(std::abs(a) < 20.0)) return wrapAngle(a);  // far off (or not finite): the general version
  while (a >= M_PI) a -= 2.0 * M_PI;
  while (a < -M_PI) a += 2.0 * M_PI;
  return a;
}

}  // namespace tractor_coop
