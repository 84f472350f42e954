#pragma once

#include "tractor_coop_core/planning/Trajectory.hpp"
#include "tractor_coop_msgs/TractorState.h"

namespace tractor_coop_viz {

/// Kinematic playback of a planned route for the visualisation demo and tests: where a tractor
/// would be after driving `distance` m along its route, with no control, plant or cooperation.
/// It stands in for the simulation that does not exist yet; it is not a simulation.
class RoutePlayback {
 public:
  /// Throws tractor_coop::InvalidInput if the route has no segment with two points.
  explicit RoutePlayback(tractor_coop::TractorRoute route);

  /// State after `distance` m of travel (clamped to [0, total length]): pose interpolated along the
  /// points, segment, pass and swath indices, T_F and direction of the point reached, d1 to the end of
  /// the current pass; speed is `speed` signed by direction, and route_done is set at the end.
  tractor_coop_msgs::TractorState stateAt(double distance, double speed) const;

  double totalLength() const { return total_; }
  /// Route distance at which segment k starts, m (k < number of segments).
  double segmentStart(std::size_t k) const { return seg_start_.at(k); }

 private:
  tractor_coop::TractorRoute route_;
  std::vector<double> seg_start_;  ///< route distance at which each segment starts
  double total_ = 0.0;
};

}  // namespace tractor_coop_viz
