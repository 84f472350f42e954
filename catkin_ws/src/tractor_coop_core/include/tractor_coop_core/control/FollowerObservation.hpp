#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/control/RouteFollower.hpp"
#include "tractor_coop_core/coop/Observation.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"

namespace tractor_coop {

/// The pass a route segment is measured against (Observation pass contract): the pass worked, or
/// for a turn the pass it leaves.
struct RoutePassRef {
  int ordinal = 0;                    ///< 0-based pass ordinal in the route
  Eigen::Vector2d start{0.0, 0.0};    ///< first point of that pass, map frame
  Eigen::Vector2d end{1.0, 0.0};      ///< last point of that pass, map frame
};

/// One RoutePassRef per segment of `route`, so a segment index maps to the pass contract in O(1).
std::vector<RoutePassRef> routePassTable(const TractorRoute& route);

/// What the cooperation needs of one route-following tractor, built ONE way for the batch simulator
/// and the ROS navigator: the vehicle view of T_F and pass (dead time behind the commands) and the
/// prediction fields (intended speed, planned stop, curvature, roll-out to a cusp) of
/// docs/cooperation.md "What callers must fill".
struct FollowerObservationInput {
  Pose2 estimate;                  ///< pose estimate the follower steers by
  double speed = 0.0;              ///< observed signed speed, m/s
  double curvature = 0.0;          ///< curvature the vehicle steers now, 1/m
  const CooperationCommand* command = nullptr;  ///< last cooperation command applied (nullptr: none)
  double max_speed = 0.0;          ///< m/s, the tractor's robot speed limit
};

/// Builds the TractorObservation of `follower` driving `route` (the route it follows), with the
/// pass contract taken from `passes` (routePassTable of the planned route, one entry per segment).
TractorObservation observeFollower(const RouteFollower& follower, const TractorRoute& route,
                                   const std::vector<RoutePassRef>& passes, const FollowerObservationInput& in);

}  // namespace tractor_coop
