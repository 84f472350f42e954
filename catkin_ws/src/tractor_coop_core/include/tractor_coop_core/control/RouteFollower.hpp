#pragma once

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "tractor_coop_core/control/PathTracker.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"
#include "tractor_coop_core/vehicle/VehicleParams.hpp"
#include "tractor_coop_core/vehicle/VehiclePlant.hpp"

namespace tractor_coop {

/// What the navigator sends to the ECU: curvature (1/m, + = left) and signed speed (m/s, < 0 reverse).
struct FollowerCommand {
  double curvature = 0.0;
  double speed = 0.0;
};

/// Executes a TractorRoute (passes and 9-state turns): pose estimate in, command out; it never
/// touches a plant. A turn is split into legs at every change of T_F or direction; each leg is
/// tracked by a PathTracker, a leg ending in a cusp (or the route end) is stopped at, and after a
/// cusp the wheels are steered before moving. With dead_time_compensation the commands are computed
/// for the pose predicted dead_time ahead (Smith predictor: two copies of the vehicle model, one
/// delayed, run on the issued commands; their difference is added to the estimate).
///
/// Two views of the state: the commanded one (segmentIndex, turnState, direction: what the
/// navigator is executing, as the paper's T_F flag) and the vehicle one (vehicle*, lateralError,
/// the pass geometry and d1: where the tractor itself is, dead_time behind). The route must outlive
/// the follower. update() is allocation-free.
class RouteFollower {
 public:
  /// Throws InvalidInput for an empty route, empty segments, non-finite points, negative speeds,
  /// s decreasing within a segment or T_F outside 0..9.
  RouteFollower(const TractorRoute& route, const VehicleParams& vehicle, const TrackerParams& tracker);

  /// One control cycle: `estimate` is the base_link pose now, `dt` the time since the previous call
  /// (the previous command was held that long; ignored on the first call). Returns the command.
  FollowerCommand update(const Pose2& estimate, double dt);

  /// External cap on the speed (cooperation layer), m/s >= 0; +inf removes it.
  void setSpeedLimit(double speed);
  /// Replaces the plan's speed on working passes (formation control's V_i), m/s >= 0; NaN clears it.
  void setSpeedSetpoint(double speed);
  void stop() { stopped_ = true; }    ///< commands zero speed until resume(); keeps its place
  void resume() { stopped_ = false; }
  bool stopped() const { return stopped_; }
  /// Abandons the current turn step and continues with the next T_F (e.g. the reverse leg 7 -> 8).
  /// Returns false (and does nothing) while working on a pass or when the route is finished.
  bool skipTurnStep();
  /// True once the last leg is reached and the vehicle model says the tractor has stopped.
  bool done() const { return done_; }

  // Commanded view.
  std::size_t segmentIndex() const { return leg_.segment; }
  TurnState turnState() const { return leg_.turn_state; }
  Direction direction() const { return leg_.direction; }
  double speedSetpoint() const { return last_cmd_.speed; }  ///< signed, m/s, as last commanded
  FollowerCommand lastCommand() const { return last_cmd_; }
  Pose2 predictedPose() const { return predicted_; }  ///< the pose the last command was computed for
  const PathProjection& commandedProjection() const { return cmd_tracker_.last(); }
  /// Distance the tractor still travels if every command from now on is a stop, by the vehicle
  /// model: what the commands in flight (dead time) still drive, plus braking from the speed they
  /// leave, m. Exact for the simulated plant; in the field as good as the model.
  double restDistance() const {
    return (model_ahead_.pose().position() - model_delayed_.pose().position()).norm() +
           vehicle_.stoppingDistance(model_ahead_.speed());
  }

  // Vehicle view.
  std::size_t vehicleSegmentIndex() const { return vleg_.segment; }
  TurnState vehicleTurnState() const { return vleg_.turn_state; }
  Direction vehicleDirection() const { return vleg_.direction; }
  /// Point range [first, last] of the segment the vehicle is tracking now.
  std::size_t vehicleLegFirst() const { return vleg_.first; }
  std::size_t vehicleLegLast() const { return vleg_.last; }
  double lateralError() const { return veh_tracker_.last().lateral_error; }  ///< m, + = left
  double headingError() const { return veh_tracker_.last().heading_error; }  ///< rad
  /// Index of the pass segment the cooperation layer measures against: the vehicle's pass, or
  /// during a turn the pass the turn leads to (the last pass once the route is finished).
  std::size_t passSegmentIndex() const { return pass_segment_; }
  int passSwath() const { return route_->segments[pass_segment_].swath; }
  Eigen::Vector2d passStart() const { return pass_start_; }  ///< (x0, y0) of Eq. 13
  Eigen::Vector2d passEnd() const { return pass_end_; }      ///< (x0', y0') of Eq. 13
  /// d1 of Eq. 13: distance from the estimate to the pass end along the pass direction (< 0 past it).
  double distanceToPassEnd() const { return d_end_; }

  const TractorRoute& route() const { return *route_; }

 private:
  struct Leg {
    std::size_t segment = 0;
    std::size_t begin = 0;  ///< first point with this (T_F, direction)
    std::size_t end = 0;    ///< one past its last point
    std::size_t first = 0;  ///< polyline start (the previous point when there is one)
    std::size_t last = 0;   ///< polyline end (= end - 1)
    TurnState turn_state = kWorking;
    Direction direction = Direction::Forward;
  };
  struct LegEvent {
    double time;
    Leg leg;
  };

  Leg legAt(std::size_t segment, std::size_t begin) const;
  bool nextLeg(const Leg& leg, Leg* next) const;
  void enterLeg(Leg leg, bool seek);  // by value: callers pass next_leg_, which it overwrites
  void updateVehicleView(const Pose2& estimate);
  void updatePass(const Pose2& estimate);

  const TractorRoute* route_;
  VehicleParams vehicle_;
  TrackerParams params_;
  PathTracker cmd_tracker_;
  PathTracker veh_tracker_;
  VehiclePlant model_delayed_;  ///< where the tractor is now, by the model
  VehiclePlant model_ahead_;    ///< where it will be dead_time from now
  double compensation_delay_;
  bool initialised_ = false;
  double time_ = 0.0;
  Leg leg_;
  Leg next_leg_;          ///< the leg after leg_ (valid when has_next_)
  bool has_next_ = false;
  bool stop_at_end_ = false;  ///< leg_ ends in a cusp or the route end
  Leg vleg_;
  bool finished_ = false;  ///< commanded: last leg completed
  bool done_ = false;
  bool steer_first_ = false;  ///< after a cusp: hold still until the wheels are turned
  bool stopped_ = false;
  double speed_limit_;
  double speed_setpoint_;
  Pose2 predicted_;
  FollowerCommand last_cmd_;
  std::size_t pass_segment_ = 0;
  Eigen::Vector2d pass_start_{0.0, 0.0};
  Eigen::Vector2d pass_end_{0.0, 0.0};
  double d_end_ = 0.0;
  // Leg switches waiting for the vehicle to get there (fixed ring; legs are rarely shorter than a
  // dead time, so 16 is plenty; if it overflows the oldest is applied early).
  std::array<LegEvent, 16> events_{};
  std::size_t ev_head_ = 0;
  std::size_t ev_count_ = 0;
};

}  // namespace tractor_coop
