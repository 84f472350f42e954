#pragma once

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

namespace tractor_coop {

/// Radius of the circular safety zone centred on base_link (paper Eq. 1):
/// sqrt((l_width/2)^2 + max(l_front, l_rear)^2), the smallest such circle holding the rectangle.
double circleRadius(const TractorFootprint& fp);

/// Clearance between two circular zones (paper Eq. 2): centre distance minus both radii, in m.
/// Negative when the circles overlap. Throws InvalidInput on a non-finite pose or bad footprint.
double circleZoneDistance(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb);

}  // namespace tractor_coop
