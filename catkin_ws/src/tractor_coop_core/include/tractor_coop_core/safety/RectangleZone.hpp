#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/safety/TractorFootprint.hpp"

namespace tractor_coop {

/// Rectangular safety zone in the map frame (paper Eq. 3-4, REP 103 form). Corners are
/// counter-clockwise in the paper's numbering: [0] front-right, [1] front-left, [2] rear-left,
/// [3] rear-right. The functions below accept any rectangle given this way (corners from
/// fromPose or from elsewhere) and throw InvalidInput if the corners are not one.
struct RectangleZone {
  std::array<Eigen::Vector2d, 4> corners;

  /// Zone of a tractor at `pose`: body x in [-l_rear, l_front], body y in [-l_width/2, l_width/2],
  /// rotated counter-clockwise by pose.yaw about base_link. Throws on a non-finite pose or bad footprint.
  static RectangleZone fromPose(const Pose2& pose, const TractorFootprint& fp);

  /// True when p lies inside or on the boundary (the zone is closed).
  bool contains(const Eigen::Vector2d& p) const;

  /// Throws InvalidInput naming `name` unless the corners are finite and form a non-degenerate,
  /// counter-clockwise rectangle (to a relative tolerance of 1e-9).
  void validate(const std::string& name) const;
};

/// True when the closed zones share a point; touching counts as intersecting (separating-axis test).
bool rectanglesIntersect(const RectangleZone& a, const RectangleZone& b);

/// Exact minimum distance between the zones in m (replaces the paper's Eq. 7-12); 0 when they
/// touch or overlap. Exact for parallel edges too.
double rectangleDistance(const RectangleZone& a, const RectangleZone& b);

/// Penetration depth in m: the shortest translation that separates overlapping zones (separating-axis
/// theorem over the four edge normals, exact for rectangles); 0 when they only touch or are apart.
double rectanglePenetrationDepth(const RectangleZone& a, const RectangleZone& b);

/// Exact minimum distance between the closed segments p0-p1 and q0-q1 (the paper's Eq. 7-12 done
/// without the singular solve): 0 if they cross or touch, else the least endpoint-to-segment distance.
/// Handles parallel and zero-length segments. Inputs are not validated (a geometry primitive).
double segmentDistance(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& q0,
                       const Eigen::Vector2d& q1);

/// Rectangle-model clearance straight from poses, without building corners (the hot path of
/// zoneDistance): equal to rectangleDistance(fromPose(a, fa), fromPose(b, fb)).
double rectangleZoneDistance(const Pose2& a, const TractorFootprint& fa, const Pose2& b, const TractorFootprint& fb);

}  // namespace tractor_coop
