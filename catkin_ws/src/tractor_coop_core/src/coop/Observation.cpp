#include "tractor_coop_core/coop/Observation.hpp"

#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {

// The checks below without building any name string: validate() runs twice per cooperation cycle,
// and the names (heap strings) cost more than the checks. True when validate() would not throw.
bool allValid(const TractorObservation& o) {
  return std::isfinite(o.pose.x) && std::isfinite(o.pose.y) && std::isfinite(o.pose.yaw) && std::isfinite(o.speed) &&
         (std::isnan(o.intended_speed) || std::isfinite(o.intended_speed)) && std::isfinite(o.curvature) &&
         o.stop_distance >= 0.0 && o.rollout_distance >= 0.0 && o.rest_distance >= 0.0 && o.pass_index >= 0 && o.turn_state >= 0 &&
         o.turn_state <= 9 && std::isfinite(o.pass_start.x()) && std::isfinite(o.pass_start.y()) &&
         std::isfinite(o.pass_end.x()) && std::isfinite(o.pass_end.y()) && (o.pass_end - o.pass_start).norm() >= 1e-3;
}

}  // namespace

void TractorObservation::validate(const std::string& name) const {
  if (allValid(*this)) return;
  requireFinite(name + ".pose.x", pose.x);
  requireFinite(name + ".pose.y", pose.y);
  requireFinite(name + ".pose.yaw", pose.yaw);
  requireFinite(name + ".speed", speed);
  if (!std::isnan(intended_speed)) requireFinite(name + ".intended_speed", intended_speed);
  requireFinite(name + ".curvature", curvature);
  if (!(stop_distance >= 0.0)) failInput(name + ".stop_distance", formatValue(stop_distance), "must be >= 0 (or inf)");
  if (!(rest_distance >= 0.0)) failInput(name + ".rest_distance", formatValue(rest_distance), "must be >= 0 (or inf)");
  if (!(rollout_distance >= 0.0))
    failInput(name + ".rollout_distance", formatValue(rollout_distance), "must be >= 0 (or inf)");
  if (pass_index < 0) failInput(name + ".pass_index", std::to_string(pass_index), "must be >= 0");
  if (turn_state < 0 || turn_state > 9) {
    failInput(name + ".turn_state", std::to_string(turn_state), "must be 0 (working) or a turn state 1..9");
  }
  requireFinite(name + ".pass_start.x", pass_start.x());
  requireFinite(name + ".pass_start.y", pass_start.y());
  requireFinite(name + ".pass_end.x", pass_end.x());
  requireFinite(name + ".pass_end.y", pass_end.y());
  const double length = (pass_end - pass_start).norm();
  if (!(length >= 1e-3)) failInput(name + ".pass length", formatValue(length), "must be >= 0.001 m");
}

}  // namespace tractor_coop
