#include "tractor_coop_core/vehicle/VehicleParams.hpp"

#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
constexpr double kKmhToMs = 1.0 / 3.6;
}  // namespace

double VehicleParams::maxPlantCurvature() const { return steer_gain * std::tan(max_steer_angle) / wheelbase; }

void VehicleParams::validate(const std::string& name) const {
  const std::string p = name.empty() ? "" : name + ".";
  if (type != "wheel" && type != "half_crawler") failInput(p + "type", type, "must be \"wheel\" or \"half_crawler\"");
  requirePositive(p + "wheelbase", wheelbase);
  requirePositive(p + "min_turn_radius", min_turn_radius);
  requireInRange(p + "max_steer_angle", max_steer_angle, 1e-3, 1.2);  // 1.2 rad ~ 69 deg: beyond any tractor
  requirePositive(p + "max_steer_rate", max_steer_rate);
  requireInRange(p + "steer_gain", steer_gain, 0.1, 1.5);
  requirePositive(p + "speed_time_constant", speed_time_constant);
  requireNonNegative(p + "dead_time", dead_time);
  requirePositive(p + "max_speed", max_speed);
  requirePositive(p + "max_accel", max_accel);
  requirePositive(p + "max_decel", max_decel);
  requirePositive(p + "work_speed", work_speed);
  requirePositive(p + "robot_max_speed", robot_max_speed);
  if (robot_max_speed > max_speed) {
    failInput(p + "robot_max_speed", formatValue(robot_max_speed),
              "must not exceed max_speed = " + formatValue(max_speed));
  }
  if (work_speed > robot_max_speed) {
    failInput(p + "work_speed", formatValue(work_speed),
              "must not exceed robot_max_speed = " + formatValue(robot_max_speed));
  }
  // The planner turns at min_turn_radius; the steering must reach it (with margin left for feedback).
  const double plant_radius = 1.0 / maxPlantCurvature();
  if (plant_radius > min_turn_radius) {
    failInput(p + "min_turn_radius", formatValue(min_turn_radius),
              "is tighter than the steering allows (" + p + "wheelbase / (" + p + "steer_gain * tan(" + p +
                  "max_steer_angle_deg)) = " +
                  formatValue(plant_radius) + " m)");
  }
}

VehicleParams VehicleParams::fromYaml(const YamlReader& tractor) {
  VehicleParams v;
  v.type = tractor.getString("type");
  if (v.type != "wheel" && v.type != "half_crawler") {
    failInput(tractor.name("type"), v.type, "must be \"wheel\" or \"half_crawler\"");
  }
  const YamlReader r = tractor.child("vehicle");
  r.rejectUnknownKeys({"wheelbase", "min_turn_radius", "max_steer_angle_deg", "max_steer_rate_deg", "steer_gain",
                       "speed_time_constant", "dead_time", "max_speed_kmh", "max_accel", "max_decel",
                       "work_speed_kmh", "robot_max_speed_kmh"});
  // Range checks on the raw keys so a message names the key and the value as written in the file;
  // the bounds span farm tractors from compact to the largest (docs/simulator.md, "Parameter ranges").
  v.wheelbase = r.getDoubleIn("wheelbase", 0.5, 10.0);
  v.min_turn_radius = r.getDoubleIn("min_turn_radius", 1.0, 50.0);
  v.max_steer_angle = r.getDoubleIn("max_steer_angle_deg", 0.1, 65.0) * kDegToRad;
  // Below 10 deg/s the wheels need over 3 s from straight to lock and the 9-state turns stall.
  v.max_steer_rate = r.getDoubleIn("max_steer_rate_deg", 10.0, 180.0) * kDegToRad;
  v.steer_gain = r.getDoubleIn("steer_gain", 0.1, 1.5, 1.0);
  v.speed_time_constant = r.getDoubleIn("speed_time_constant", 0.05, 10.0);
  v.dead_time = r.getDoubleIn("dead_time", 0.0, 5.0);
  const double max_kmh = r.getDoubleIn("max_speed_kmh", 1.0, 60.0);
  v.max_accel = r.getDoubleIn("max_accel", 0.05, 5.0);
  v.max_decel = r.getDoubleIn("max_decel", 0.05, 10.0);
  const double work_kmh = r.getDoubleIn("work_speed_kmh", 0.5, 40.0);
  const double robot_kmh = r.getDoubleIn("robot_max_speed_kmh", 0.5, 60.0);
  if (robot_kmh > max_kmh) {
    failInput(r.name("robot_max_speed_kmh"), formatValue(robot_kmh),
              "must not exceed " + r.name("max_speed_kmh") + " = " + formatValue(max_kmh));
  }
  if (work_kmh > robot_kmh) {
    failInput(r.name("work_speed_kmh"), formatValue(work_kmh),
              "must not exceed " + r.name("robot_max_speed_kmh") + " = " + formatValue(robot_kmh));
  }
  v.max_speed = max_kmh * kKmhToMs;
  v.work_speed = work_kmh * kKmhToMs;
  v.robot_max_speed = robot_kmh * kKmhToMs;
  v.validate(r.path());  // cross-field check: the steering limit must reach min_turn_radius
  return v;
}

}  // namespace tractor_coop
