#pragma once

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

namespace tractor_coop {

/// Which FCL 0.7 GJK implementation to use. Indep is the default here because Libccd returns wrong
/// box-box distances for some poses (measured in test/safety/fcl_crosscheck_test.cpp, see docs/safety.md).
enum class FclSolver { Indep, Libccd };

/// Distance between the two rectangular zones computed by FCL 0.7 (3D boxes of equal height at z = 0),
/// as an independent cross-check of rectangleDistance. FCL reports -1 for touching or overlapping boxes;
/// this returns 0 then, matching rectangleDistance. Throws InvalidInput on a bad pose or footprint.
double fclRectangleDistance(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb);

/// As above with an explicit solver, so tests can measure the libccd error that motivates GST_INDEP.
double fclRectangleDistance(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb,
                            FclSolver solver);

}  // namespace tractor_coop
