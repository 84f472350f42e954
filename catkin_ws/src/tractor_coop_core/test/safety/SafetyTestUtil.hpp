#pragma once

// Shared helpers for the safety tests: the paper's two tractors and brute-force references that do
// not share code with the separating-axis kernel under test.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"
#include "tractor_coop_core/safety/RectangleZone.hpp"

namespace tractor_coop {
namespace safety_test {

/// RT1 and RT2 of the paper's simulation (section 3): l_width, l_front, l_rear in m.
inline TractorFootprint rt1() { return TractorFootprint{2.3, 3.0, 2.7}; }
inline TractorFootprint rt2() { return TractorFootprint{2.3, 3.3, 2.4}; }

using tractor_coop::test_support::errorOf;

inline double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

inline bool onSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return orient(a, b, p) == 0.0 && std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

/// Closed-segment intersection by orientation tests (textbook, independent of the library).
inline bool segmentsIntersect(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& q0,
                              const Eigen::Vector2d& q1) {
  const double d1 = orient(q0, q1, p0), d2 = orient(q0, q1, p1), d3 = orient(p0, p1, q0), d4 = orient(p0, p1, q1);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return onSegment(q0, q1, p0) || onSegment(q0, q1, p1) || onSegment(p0, p1, q0) || onSegment(p0, p1, q1);
}

/// Point in a tractor zone, tested in the tractor's body frame (independent of RectangleZone::contains).
inline bool insideBody(const Pose2& pose, const TractorFootprint& fp, const Eigen::Vector2d& p) {
  const double dx = p.x() - pose.x, dy = p.y() - pose.y;
  const double bx = std::cos(pose.yaw) * dx + std::sin(pose.yaw) * dy;
  const double by = -std::sin(pose.yaw) * dx + std::cos(pose.yaw) * dy;
  return bx >= -fp.l_rear && bx <= fp.l_front && std::fabs(by) <= 0.5 * fp.l_width;
}

/// Brute-force intersection: some pair of the 16 edge pairs meets, or a corner lies inside the other zone.
inline bool bruteIntersect(const Pose2& pa, const TractorFootprint& fa, const Pose2& pb, const TractorFootprint& fb) {
  const RectangleZone a = RectangleZone::fromPose(pa, fa), b = RectangleZone::fromPose(pb, fb);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (segmentsIntersect(a.corners[i], a.corners[(i + 1) % 4], b.corners[j], b.corners[(j + 1) % 4])) return true;
    }
  }
  return insideBody(pb, fb, a.corners[0]) || insideBody(pa, fa, b.corners[0]);
}

/// Brute-force distance: the paper's route (min over the 16 edge pairs, Eq. 7-12), 0 when intersecting.
inline double bruteDistance(const Pose2& pa, const TractorFootprint& fa, const Pose2& pb, const TractorFootprint& fb) {
  if (bruteIntersect(pa, fa, pb, fb)) return 0.0;
  const RectangleZone a = RectangleZone::fromPose(pa, fa), b = RectangleZone::fromPose(pb, fb);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      best = std::min(best, segmentDistance(a.corners[i], a.corners[(i + 1) % 4], b.corners[j], b.corners[(j + 1) % 4]));
    }
  }
  return best;
}

}  // namespace safety_test
}  // namespace tractor_coop
