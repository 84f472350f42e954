#pragma once

#include <string>

#include "tractor_coop_core/common/YamlRead.hpp"

namespace tractor_coop {

/// Kinematic parameters of one tractor (bicycle model with a steering-rate limit, a first-order
/// speed lag and an actuator dead time). SI units: m, rad, s, m/s, m/s^2. The same struct drives the
/// simulated plant and the route follower's internal prediction model, so both agree by construction.
struct VehicleParams {
  std::string type = "wheel";  ///< "wheel" (RT1) or "half_crawler" (RT2)
  double wheelbase = 2.05;     ///< front-axle to rear-axle (base_link) distance, m
  double min_turn_radius = 4.0;  ///< radius the planner uses for turns; the plant reaches at least this, m
  double max_steer_angle = 0.5236;  ///< physical front-wheel steering limit, rad
  double max_steer_rate = 0.4363;   ///< steering actuator rate limit, rad/s
  /// Effective / geometric curvature ratio: 1 for wheels; < 1 where the crawler tracks resist turning.
  double steer_gain = 1.0;
  double speed_time_constant = 0.8;  ///< first-order lag of the speed response, s
  double dead_time = 1.8;            ///< delay between a command and the start of its response, s
  double max_speed = 15.0 / 3.6;     ///< tractor top speed (either direction), m/s
  double max_accel = 0.3;            ///< speed-up limit, m/s^2
  double max_decel = 0.4;            ///< braking, m/s^2: slowing limit, also used for the ECU stop
  double work_speed = 3.0 / 3.6;     ///< default working speed (rotary tillage in the paper), m/s
  double robot_max_speed = 3.5 / 3.6;  ///< speed limit of the robot (navigator clamps to it), m/s

  /// Largest curvature the plant can realise, 1/m (from max_steer_angle, wheelbase, steer_gain).
  double maxPlantCurvature() const;
  /// Largest curvature plans may use, 1/m (= 1 / min_turn_radius).
  double maxPlanCurvature() const { return 1.0 / min_turn_radius; }
  /// Distance the speed response covers from `speed` (either sign) to standstill once a zero speed
  /// takes effect, m: slowing at max_decel down to max_decel * speed_time_constant, where the
  /// first-order lag becomes the gentler of the two, then the lag's v * T (the plant's own model).
  double stoppingDistance(double speed) const {
    const double v = speed < 0.0 ? -speed : speed;
    const double v_knee = max_decel * speed_time_constant;
    if (v <= v_knee) return v * speed_time_constant;
    return (v * v - v_knee * v_knee) / (2.0 * max_decel) + v_knee * speed_time_constant;
  }

  /// Throws InvalidInput naming `name`.<field> and its value when a field is out of range or the
  /// steering limit cannot reach min_turn_radius.
  void validate(const std::string& name) const;
  /// Reads `type` and the `vehicle:` map of a tractor config document (config/tractors/rtN.yaml root);
  /// speeds are given there in km/h (*_kmh keys), steering angles in degrees (*_deg keys). Validated.
  static VehicleParams fromYaml(const YamlReader& tractor);
};

}  // namespace tractor_coop
