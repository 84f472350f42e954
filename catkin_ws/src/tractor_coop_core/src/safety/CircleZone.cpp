#include "tractor_coop_core/safety/CircleZone.hpp"

#include <algorithm>
#include <cmath>

#include "InputChecks.hpp"

namespace tractor_coop {

namespace {
// Plain sqrt rather than std::hypot: inputs are metres (no overflow risk) and hypot is ~5x slower.
inline double radius(const TractorFootprint& fp) {
  const double half_w = 0.5 * fp.l_width;
  const double reach = std::max(fp.l_front, fp.l_rear);
  return std::sqrt(half_w * half_w + reach * reach);
}
}  // namespace

double circleRadius(const TractorFootprint& fp) {
  safety_detail::checkFootprint("footprint", fp);
  return radius(fp);
}

double circleZoneDistance(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb) {
  safety_detail::checkPose("pose_a", a);
  safety_detail::checkPose("pose_b", b);
  safety_detail::checkFootprint("footprint_a", fa);
  safety_detail::checkFootprint("footprint_b", fb);
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy) - radius(fa) - radius(fb);
}

}  // namespace tractor_coop
