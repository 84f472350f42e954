#include "tractor_coop_core/coop/FormationController.hpp"

#include <algorithm>
#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {
constexpr double kKmhToMs = 1.0 / 3.6;
}  // namespace

double eq17Spacing(double rt1_l_rear, double rt2_l_front, double speed, double t_em_stop) {
  requireNonNegative("rt1.l_rear", rt1_l_rear);
  requireNonNegative("rt2.l_front", rt2_l_front);
  requireNonNegative("speed", speed);
  requireNonNegative("t_em_stop", t_em_stop);
  // Half of v * t: the distance covered while braking uniformly from v to 0 in t.
  return rt1_l_rear + rt2_l_front + 0.5 * speed * t_em_stop;
}

double FormationOptions::defaultSpacing() const {
  const double raw = eq17Spacing(rt1_l_rear, rt2_l_front, design_speed, t_em_stop);
  return round_up_to_metre ? std::ceil(raw) : raw;
}

double FormationOptions::minSpacing() const {
  const double raw = eq17Spacing(rt1_l_rear, rt2_l_front, min_speed, t_em_stop);
  return round_up_to_metre ? std::ceil(raw) : raw;
}

void FormationOptions::validate(const std::string& name) const {
  requireNonNegative(name + ".rt1_l_rear", rt1_l_rear);
  requireNonNegative(name + ".rt2_l_front", rt2_l_front);
  requirePositive(name + ".eq17.design_speed", design_speed);
  requirePositive(name + ".eq17.min_speed", min_speed);
  requirePositive(name + ".eq17.t_em_stop", t_em_stop);
  requireInRange(name + ".set_spacing", set_spacing, 0.0, kMaxSetSpacing);
  requireNonNegative(name + ".gains.kp", kp);
  requireNonNegative(name + ".gains.ki", ki);
  requireNonNegative(name + ".gains.kd", kd);
  requireNonNegative(name + ".gains.derivative_filter_tau", derivative_filter_tau);
  requirePositive(name + ".gains.integral_limit", integral_limit);
  requirePositive(name + ".v_set", v_set);
  requirePositive(name + ".v_max", v_max);
  if (v_set > v_max) failInput(name + ".v_set", formatValue(v_set), "must be <= v_max = " + formatValue(v_max) + " m/s");
  const double raw_min = eq17Spacing(rt1_l_rear, rt2_l_front, min_speed, t_em_stop);
  const double min = minSpacing();
  if (set_spacing < min) {
    failInput(name + ".set_spacing", formatValue(set_spacing),
              "is below the Eq. 17 minimum " + formatValue(min) + " m (rt1's footprint.l_rear " + formatValue(rt1_l_rear) +
                  " + rt2's footprint.l_front " + formatValue(rt2_l_front) + " + 0.5 * " + formatValue(min_speed) + " m/s * " +
                  formatValue(t_em_stop) + " s = " + formatValue(raw_min) + " m" +
                  (round_up_to_metre ? ", rounded up" : "") + ")");
  }
  // Recorded as the range [Eq. 17 minimum, kMaxSetSpacing] (the message above says why the minimum).
  requireInRange(name + ".set_spacing", set_spacing, min, kMaxSetSpacing);
}

FormationOptions FormationOptions::fromYaml(const YamlReader& r, const TractorFootprint& rt1,
                                            const TractorFootprint& rt2) {
  r.rejectUnknownKeys({"set_spacing", "v_set_kmh", "v_max_kmh", "gains", "eq17"});
  FormationOptions o;
  o.rt1_l_rear = rt1.l_rear;
  o.rt2_l_front = rt2.l_front;
  if (r.has("eq17")) {
    const YamlReader e = r.child("eq17");
    e.rejectUnknownKeys({"design_speed_kmh", "min_speed", "t_em_stop", "round_up_to_metre"});
    o.design_speed = e.getDoubleIn("design_speed_kmh", 1.0, 60.0, o.design_speed / kKmhToMs) * kKmhToMs;
    o.min_speed = e.getDoubleIn("min_speed", 0.1, 10.0, o.min_speed);
    o.t_em_stop = e.getDoubleIn("t_em_stop", 0.5, 30.0, o.t_em_stop);
    o.round_up_to_metre = e.getBool("round_up_to_metre", o.round_up_to_metre);
  }
  if (r.has("gains")) {
    const YamlReader g = r.child("gains");
    g.rejectUnknownKeys({"kp", "ki", "kd", "derivative_filter_tau", "integral_limit"});
    o.kp = g.getDoubleIn("kp", 0.0, 10.0, o.kp);
    o.ki = g.getDoubleIn("ki", 0.0, 1.0, o.ki);
    o.kd = g.getDoubleIn("kd", 0.0, 10.0, o.kd);
    o.derivative_filter_tau = g.getDoubleIn("derivative_filter_tau", 0.0, 10.0, o.derivative_filter_tau);
    o.integral_limit = g.getDoubleIn("integral_limit", 0.001, 1.0, o.integral_limit);
  }
  // Ranges: docs/simulator.md, "Parameter ranges"; the Eq. 17 minimum spacing is checked in validate().
  o.v_set = r.getDoubleIn("v_set_kmh", 0.5, 40.0, o.v_set / kKmhToMs) * kKmhToMs;
  o.v_max = r.getDoubleIn("v_max_kmh", 0.5, 60.0, o.v_max / kKmhToMs) * kKmhToMs;
  o.set_spacing = r.getDoubleIn("set_spacing", 0.0, kMaxSetSpacing, o.defaultSpacing());
  o.validate(r.path());
  return o;
}

FormationController::FormationController(const FormationOptions& options) : options_(options) {
  options_.validate("formation");
}

void FormationController::reset() {
  integral_ = 0.0;
  filtered_derivative_ = 0.0;
  previous_error_ = 0.0;
  has_previous_ = false;
}

FormationOutput FormationController::step(double dt, double longitudinal_spacing) {
  requirePositive("dt", dt);
  requireFinite("longitudinal_spacing", longitudinal_spacing);
  const FormationOptions& o = options_;

  FormationOutput out;
  out.spacing = longitudinal_spacing;
  // e = d_set - d: RT2 lagging (d > d_set) gives e < 0, so temp < 0 slows RT1 and speeds up RT2.
  const double e = o.set_spacing - longitudinal_spacing;
  out.error = e;

  if (has_previous_) {
    const double raw = (e - previous_error_) / dt;
    const double alpha = o.derivative_filter_tau > 0.0 ? dt / (o.derivative_filter_tau + dt) : 1.0;
    filtered_derivative_ += alpha * (raw - filtered_derivative_);
  } else {
    filtered_derivative_ = 0.0;  // no history yet: no derivative kick on the first cycle
  }
  previous_error_ = e;
  has_previous_ = true;

  auto clampIntegral = [&](double integral) {
    if (o.ki <= 0.0) return 0.0;
    const double bound = o.integral_limit / o.ki;
    return std::clamp(integral, -bound, bound);
  };
  auto evaluate = [&](double integral) {
    out.p_term = o.kp * e;
    out.i_term = o.ki * integral;
    out.d_term = o.kd * filtered_derivative_;
    out.temp = out.p_term + out.i_term + out.d_term;
    const double v1_raw = o.v_set + 0.5 * out.temp;
    const double v2_raw = o.v_set - 0.5 * out.temp;
    out.v1 = std::clamp(v1_raw, 0.0, o.v_max);
    out.v2 = std::clamp(v2_raw, 0.0, o.v_max);
    out.saturated = out.v1 != v1_raw || out.v2 != v2_raw;
  };

  const double candidate = clampIntegral(integral_ + e * dt);
  evaluate(candidate);
  // Conditional integration: keep the old integral when a clamp is active and integrating would push
  // temp further into it (the achieved difference v1 - v2 falls short of temp in the sign of e).
  const double shortfall = out.temp - (out.v1 - out.v2);
  const bool winding = out.saturated && (candidate - integral_) * shortfall > 0.0;
  if (winding) {
    evaluate(integral_);
  } else {
    integral_ = candidate;
  }
  return out;
}

FormationOutput FormationController::step(double dt, const TractorObservation& rt1, const TractorObservation& rt2) {
  const FormationGeometry g = formationGeometry(rt1.pass_start, rt1.pass_end, rt1.pose.position(), rt2.pose.position());
  return step(dt, g.longitudinal);
}

}  // namespace tractor_coop
