#pragma once

// Private to src/safety: cheap validity checks for hot paths. They test with plain comparisons and
// build the error message (strings) only when an input is bad.

#include <cmath>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

namespace tractor_coop {
namespace safety_detail {

/// Throws InvalidInput naming "<name>.x|y|yaw" if the pose is not finite.
inline void checkPose(const char* name, const Pose2& p) {
  if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw)) return;
  const std::string n(name);
  requireFinite(n + ".x", p.x);
  requireFinite(n + ".y", p.y);
  requireFinite(n + ".yaw", p.yaw);
}

/// Throws InvalidInput naming "<name>.<field>" if the footprint is invalid.
inline void checkFootprint(const char* name, const TractorFootprint& fp) {
  if (!fp.isValid()) fp.validate(name);
}

}  // namespace safety_detail
}  // namespace tractor_coop
