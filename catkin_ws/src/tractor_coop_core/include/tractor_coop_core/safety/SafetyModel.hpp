#pragma once

#include <string>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

namespace tractor_coop {

/// The paper's two safety-zone shapes: Circle (Eq. 1-2, cheap, conservative) and Rectangle (Eq. 3-12, tighter).
enum class SafetyModel { Circle, Rectangle };

/// Parses "circle" or "rectangle"; anything else throws InvalidInput naming `param` and the value.
SafetyModel parseSafetyModel(const std::string& name, const std::string& param = "safety_model");

/// "circle" or "rectangle", the inverse of parseSafetyModel.
std::string toString(SafetyModel m);

/// Clearance between two tractors' zones under model m, in m. Circle: Eq. 2 (negative on overlap);
/// Rectangle: rectangleZoneDistance (>= 0, 0 on contact). Callers compare it against their distance limit.
double zoneDistance(SafetyModel m, const Pose2& a, const TractorFootprint& fa, const Pose2& b,
                    const TractorFootprint& fb);

}  // namespace tractor_coop
