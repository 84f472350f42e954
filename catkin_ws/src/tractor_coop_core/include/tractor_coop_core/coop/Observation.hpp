#pragma once

#include <Eigen/Core>

#include <limits>
#include <optional>
#include <string>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"

namespace tractor_coop {

/// What the cooperation layer knows about one tractor at one instant (from its navigator and route
/// follower, possibly over the radio link). Plain values, so the batch simulator and the ROS
/// cooperation server fill it the same way.
///
/// Pass contract: pass_index, pass_start and pass_end describe the pass being worked while
/// turn_state == 0, and the pass the tractor is turning away from while turn_state is 1..9. The
/// tractor is on its next pass (pass_index + 1, new geometry) only once turn_state is 0 again.
struct TractorObservation {
  Pose2 pose;                       ///< base_link in the map frame
  double speed = 0.0;               ///< signed speed, m/s (< 0 while reversing)
  /// Signed speed the tractor would drive now if the cooperation did not stop it: the plan's (or
  /// formation's) speed with the current leg's direction, m/s. It leads the observed speed by the
  /// actuator dead time, so the zone prediction uses it. NaN = unknown (observed speed only).
  double intended_speed = std::numeric_limits<double>::quiet_NaN();
  /// Distance the tractor still drives before its plan stops it anyway (the next cusp or the route
  /// end), m >= 0; caps the zone prediction so a tractor may approach its own stopping point near a
  /// standing one. +inf = unknown.
  double stop_distance = std::numeric_limits<double>::infinity();
  /// While the navigator already drives the leg after a cusp and the tractor, dead time behind, still
  /// rolls towards that cusp (observed and intended speed of opposite sign): the distance left to the
  /// cusp, m >= 0. Caps the prediction at the observed speed, which otherwise runs on past the cusp
  /// for the whole horizon. +inf = unknown (stop_distance caps both).
  double rollout_distance = std::numeric_limits<double>::infinity();
  /// Distance the tractor still travels if it is held from now on (its commands in flight over the
  /// dead time, then braking), m >= 0, in its direction of motion: where a held RT2 comes to rest,
  /// for the deadlock avoidance. +inf = unknown.
  double rest_distance = std::numeric_limits<double>::infinity();
  /// Curvature the tractor is steering now, 1/m (+ = left, yaw rate / speed); the zone prediction
  /// follows this arc instead of a straight line (turns are 4 m radius arcs). 0 = straight.
  double curvature = 0.0;
  int pass_index = 0;               ///< 0-based ordinal of the pass in this tractor's own route
  TurnState turn_state = kWorking;  ///< T_F: 0 working, 1..9 headland turn states
  bool route_done = false;          ///< the follower finished its last pass
  Eigen::Vector2d pass_start{0.0, 0.0};  ///< (x0, y0) of the pass, map frame
  Eigen::Vector2d pass_end{1.0, 0.0};    ///< (x0', y0') of the pass, map frame

  bool turning() const { return turn_state != kWorking; }
  /// Throws InvalidInput naming "<name>.<field>" for non-finite values (intended_speed may be NaN),
  /// T_F outside 0..9, a negative pass index or a pass shorter than 1 mm.
  void validate(const std::string& name) const;
};

/// What the cooperation layer tells one tractor's route follower each cycle.
struct CooperationCommand {
  /// Hold still (brake to standstill) until a later command clears it.
  bool stop = false;
  /// Formation control: replaces the plan's work speed, m/s (>= 0). Empty: drive the plan's speed.
  std::optional<double> speed_setpoint;
  /// Upper bound on the speed magnitude, m/s (the robot speed limit, 3.5 km/h in the paper).
  double speed_limit = std::numeric_limits<double>::infinity();
  /// Abandon the reverse leg T_F 7 and continue with T_F 8 (deadlock avoidance). Sent in one cycle
  /// only per turn: the follower must act on it only while it is in T_F 7.
  bool skip_turn_step = false;
  /// Why stop is set ("" otherwise), for logs and the operator.
  std::string wait_reason;
};

}  // namespace tractor_coop
