#include "tractor_coop_core/common/Pose2.hpp"

#include <cmath>

namespace tractor_coop {

Eigen::Vector2d Pose2::heading() const { return {std::cos(yaw), std::sin(yaw)}; }

Eigen::Vector2d Pose2::toMap(const Eigen::Vector2d& body_point) const {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {x + c * body_point.x() - s * body_point.y(), y + s * body_point.x() + c * body_point.y()};
}

double wrapAngle(double angle) {
  const double two_pi = 2.0 * M_PI;
  double a = std::fmod(angle + M_PI, two_pi);
  if (a < 0.0) a += two_pi;
  return a - M_PI;
}

}  // namespace tractor_coop
