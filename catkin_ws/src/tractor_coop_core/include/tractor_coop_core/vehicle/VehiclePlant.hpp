#pragma once

#include <cstddef>
#include <vector>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/vehicle/VehicleParams.hpp"

namespace tractor_coop {

/// Deterministic kinematic tractor plant (bicycle model, base_link = rear-axle centre).
/// Commands are a curvature (1/m, + = left, REP 103) and a signed speed (m/s, < 0 = reverse). Each
/// command takes effect `dead_time` after it was given (at plant time), then passes through the
/// steering-rate limit (front-wheel angle, clamped to max_steer_angle) and a first-order speed lag
/// bounded by max_accel / max_decel. Integration is fixed-step and allocation-free once the command
/// history has reached its working size; the same inputs give bit-identical trajectories.
class VehiclePlant {
 public:
  /// Throws InvalidInput if `params` do not validate. Starts at rest, wheels straight, at `start`.
  VehiclePlant(const VehicleParams& params, const Pose2& start);

  /// Queues a command stamped with the current plant time. A second command at the same time
  /// replaces the first (the ECU only sees the last one of a cycle). Non-finite values throw.
  void command(double curvature, double speed);
  /// Integrates `dt` seconds (>= 0); sub-steps at command activation instants so the dead time is
  /// exact for any step size, and at most kMaxSubstep seconds each for accuracy.
  void step(double dt);

  /// ECU stop (e.g. command loss): brakes at max_decel to standstill, bypassing dead time and lag,
  /// until clearEmergencyStop(). Steering keeps following the commands.
  void emergencyStop() { estop_ = true; }
  void clearEmergencyStop() { estop_ = false; }
  bool emergencyStopped() const { return estop_; }

  /// Back to rest at `pose`, wheels straight, pending commands dropped, time and odometer kept.
  void reset(const Pose2& pose);

  Pose2 pose() const { return pose_; }
  double speed() const { return speed_; }  ///< signed, m/s
  double curvature() const;               ///< realised curvature from the current steering angle, 1/m
  double steerAngle() const { return steer_; }  ///< front-wheel angle, rad, + = left
  double odometer() const { return odometer_; }  ///< distance travelled (either direction), m
  double time() const { return time_; }          ///< plant clock, s (sum of step dts)
  double activeCurvatureCommand() const { return active_curvature_; }  ///< after the dead time
  double activeSpeedCommand() const { return active_speed_; }          ///< after the dead time
  const VehicleParams& params() const { return params_; }

  static constexpr double kMaxSubstep = 0.05;  ///< s

 private:
  struct Command {
    double stamp;
    double curvature;
    double speed;
  };
  void activateDue();
  void integrate(double h);
  void pushCommand(const Command& c);

  VehicleParams params_;
  double max_curvature_;
  Pose2 pose_;
  double speed_ = 0.0;
  double steer_ = 0.0;
  double tan_steer_ = 0.0;
  double odometer_ = 0.0;
  double time_ = 0.0;
  double active_curvature_ = 0.0;
  double active_speed_ = 0.0;
  bool estop_ = false;
  double cached_h_ = -1.0;
  double cached_decay_ = 1.0;
  // Ring buffer of commands waiting for their dead time; grows by doubling (warm-up only).
  std::vector<Command> pending_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace tractor_coop
