#pragma once

#include <cstddef>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"

namespace tractor_coop {

/// Gains and limits of the path tracker and route follower (docs/tracking.md explains each).
struct TrackerParams {
  double bandwidth = 0.6;   ///< natural frequency of the lateral-error response per metre travelled, 1/m
  double damping = 0.8;     ///< damping ratio of that response
  double max_approach_angle = 0.6;  ///< largest heading the law asks for to close a lateral error, rad
  double curvature_preview_time = 0.5;  ///< feed-forward curvature is read this far ahead (steering lag), s
  bool dead_time_compensation = true;   ///< steer for the pose predicted dead_time ahead (Smith predictor)
  double stop_decel = 0.25;      ///< deceleration planned into stops at cusps and the route end, m/s^2
  double creep_speed = 0.05;     ///< slowest speed commanded while a stop point is still ahead, m/s
  double end_tolerance = 0.05;   ///< a stop point counts as reached this close, m
  double steer_ready_tolerance = 0.03;  ///< after a cusp, hold still until |curvature error| < this, 1/m

  /// Throws InvalidInput naming `name`.<field> and its value.
  void validate(const std::string& name) const;
  /// Reads the `tracker:` map of a tractor config document (angles in *_deg keys). Validated.
  static TrackerParams fromYaml(const YamlReader& tractor);
};

/// Where a pose is relative to a tracked polyline. Lateral error is + when base_link is left of the
/// reference pose's body x axis (for reverse legs too), heading error = pose yaw - reference yaw.
struct PathProjection {
  std::size_t index = 0;  ///< segment point index starting the polyline piece the pose projects onto
  double s = 0.0;         ///< arc length along the segment (Segment point s), extended past the ends
  double remaining = 0.0;  ///< s of the polyline's last point minus s (< 0 once past it), m
  double lateral_error = 0.0;   ///< m
  double heading_error = 0.0;   ///< rad, wrapped
  double yaw_ref = 0.0;         ///< rad
  double curvature_ref = 0.0;   ///< feed-forward curvature (read curvature_preview_time ahead), 1/m
  double speed_ref = 0.0;       ///< plan speed magnitude, m/s
  TurnState turn_state = kWorking;
  Direction direction = Direction::Forward;
};

/// Steering law for one Segment or one stretch [first, last] of its points, forward and reverse.
/// Keeps the index of the current polyline piece, so each projection is O(1) amortised along a
/// monotone run. A stretch must not double back on itself (split a turn at its cusps: RouteFollower
/// does). The Segment must outlive the tracker. Allocation-free.
class PathTracker {
 public:
  explicit PathTracker(const TrackerParams& params);

  /// Tracks the whole segment from its first point.
  void setPath(const Segment& segment);
  /// Tracks the polyline through points first..last (inclusive) of `segment`, from `first`.
  void setPath(const Segment& segment, std::size_t first, std::size_t last);
  /// Where the path carries on after `last` without stopping (next leg, same direction): the
  /// feed-forward preview reads curvature from points first..last of `next` once it looks past the
  /// end. setPath() clears it.
  void setContinuation(const Segment& next, std::size_t first, std::size_t last);
  /// Restarts the kept index at the piece nearest to `pose` (O(n) once, e.g. after a jump).
  void seekNearest(const Pose2& pose);

  /// Projects `pose` onto the polyline, moving the kept index forward (or back a little).
  /// `speed` (m/s, magnitude) sets how far ahead the feed-forward curvature is read.
  const PathProjection& project(const Pose2& pose, double speed = 0.0);
  /// Curvature command (1/m) for the last projection; `travel_sign` is +1 driving forward, -1 reversing.
  double steer(double travel_sign) const;
  /// project(pose), then the curvature command for the travel direction of the reference point.
  double steer(const Pose2& pose);

  const PathProjection& last() const { return proj_; }
  double lateralError() const { return proj_.lateral_error; }
  double progress() const { return proj_.s; }  ///< s along the segment, m
  bool hasPath() const { return segment_ != nullptr; }
  std::size_t first() const { return first_; }
  std::size_t lastIndex() const { return last_; }
  const TrackerParams& params() const { return params_; }

 private:
  bool degenerate(std::size_t i) const;
  double pieceParameter(std::size_t i, const Eigen::Vector2d& p) const;
  double previewCurvature(double s_ahead) const;

  TrackerParams params_;
  double k_heading_;  ///< inner (heading) gain, 1/m
  double k_lateral_;  ///< lateral error -> desired heading gain, 1/m
  const Segment* segment_ = nullptr;
  std::size_t first_ = 0;
  std::size_t last_ = 0;
  std::size_t index_ = 0;
  const Segment* cont_ = nullptr;
  std::size_t cont_first_ = 0;
  std::size_t cont_last_ = 0;
  PathProjection proj_;
};

}  // namespace tractor_coop
