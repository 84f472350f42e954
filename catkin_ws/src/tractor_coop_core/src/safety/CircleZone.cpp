#include "tractor_coop_core/safety/CircleZone.hpp"

#include <algorithm>
#include <cmath>

#include "InputChecks.hpp"

namespace tractor_coop {

double circleRadius(const TractorFootprint& fp) {
  safety_detail::checkFootprint("footprint", fp);
  return std::hypot(0.5 * fp.l_width, std::max(fp.l_front, fp.l_rear));
}

double circleZoneDistance(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb) {
  safety_detail::checkPose("pose_a", a);
  safety_detail::checkPose("pose_b", b);
  safety_detail::checkFootprint("footprint_a", fa);
  safety_detail::checkFootprint("footprint_b", fb);
  const double ra = std::hypot(0.5 * fa.l_width, std::max(fa.l_front, fa.l_rear));
  const double rb = std::hypot(0.5 * fb.l_width, std::max(fb.l_front, fb.l_rear));
  return std::hypot(a.x - b.x, a.y - b.y) - ra - rb;
}

}  // namespace tractor_coop
