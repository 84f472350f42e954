#pragma once

// Private to src/safety: cheap validity checks for hot paths. The test is inline plain comparisons;
// the error message (strings) is built out of line only when an input is bad.

#include <cmath>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

namespace tractor_coop {
namespace safety_detail {

/// Throws the InvalidInput for a bad pose or footprint (cold path of the checks below).
[[noreturn, gnu::cold, gnu::noinline]] void failPose(const char* name, const Pose2& p);
[[noreturn, gnu::cold, gnu::noinline]] void failFootprint(const char* name, const TractorFootprint& fp);

/// The condition TractorFootprint::validate enforces; NaN fails every comparison, the sum rejects inf.
inline bool footprintOk(const TractorFootprint& fp) {
  return fp.l_width > 0.0 && std::isfinite(fp.l_width) && fp.l_front > 0.0 && std::isfinite(fp.l_front) &&
         fp.l_rear >= 0.0 && std::isfinite(fp.l_rear) && fp.l_front + fp.l_rear > 0.0;
}

/// Throws InvalidInput naming "<name>.x|y|yaw" if the pose is not finite.
inline void checkPose(const char* name, const Pose2& p) {
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw))) failPose(name, p);
}

/// Throws InvalidInput naming "<name>.<field>" if the footprint is invalid.
inline void checkFootprint(const char* name, const TractorFootprint& fp) {
  if (!footprintOk(fp)) failFootprint(name, fp);
}

}  // namespace safety_detail
}  // namespace tractor_coop
