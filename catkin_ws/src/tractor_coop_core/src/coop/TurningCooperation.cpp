#include "tractor_coop_core/coop/TurningCooperation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {

// Position along a tractor's route: 2k while working on pass k, 2k + 1 while turning away from it.
int routeProgress(const TractorObservation& o) { return 2 * o.pass_index + (o.turning() ? 1 : 0); }

void addReason(std::string& reasons, const std::string& reason) {
  reasons += reasons.empty() ? reason : "; " + reason;
}

// Extrapolation along the current arc (curvature k) at a signed speed (negative: reversing), for at
// most the distance the tractor drives before its plan stops it: stop_distance in the intended
// direction, rollout_distance (to the cusp it is still rolling to) against it.
class ArcExtrapolator {
 public:
  // The heading's sine and cosine once per cycle: the prediction extrapolates each tractor up to
  // 8 times per cycle and the trigonometry was the simulator's largest cost.
  explicit ArcExtrapolator(const TractorObservation& o) : o_(o), cos_yaw_(std::cos(o.pose.yaw)), sin_yaw_(std::sin(o.pose.yaw)) {}

  Pose2 at(double speed, double t) const {
    const bool against_intended = !std::isnan(o_.intended_speed) && speed * o_.intended_speed < 0.0;
    const double cap = against_intended && std::isfinite(o_.rollout_distance) ? o_.rollout_distance : o_.stop_distance;
    const double s = std::clamp(speed * t, -cap, cap);
    const double k = o_.curvature;
    const double yaw = o_.pose.yaw;
    if (std::abs(k * s) < 1e-9) return {o_.pose.x + s * cos_yaw_, o_.pose.y + s * sin_yaw_, yaw};
    const double yaw_end = yaw + k * s;
    return {o_.pose.x + (std::sin(yaw_end) - sin_yaw_) / k, o_.pose.y + (cos_yaw_ - std::cos(yaw_end)) / k, yaw_end};
  }

 private:
  const TractorObservation& o_;
  double cos_yaw_;
  double sin_yaw_;
};

// Smallest zone distance over the horizon between RT1 driving on (observed and intended speeds
// `v1`, capped at its planned stop) and RT2 rolling to rest (rest_distance), from `zone` now.
double reverseLegZoneDistance(SafetyModel model, double horizon, double zone, const ArcExtrapolator& ahead1,
                              const TractorFootprint& fp1, const double (&v1)[2], const ArcExtrapolator& ahead2,
                              const TractorFootprint& fp2, const TractorObservation& rt2) {
  const int n1 = v1[1] == v1[0] ? 1 : 2;
  constexpr int kSamples = 4;  // as the zone prediction
  for (int i = 1; i <= kSamples; ++i) {
    const double t = horizon * i / kSamples;
    // RT2 rolls on in its direction of motion until it has covered its rest distance.
    const double s2 = std::min(std::abs(rt2.speed) * t, rt2.rest_distance);
    const Pose2 p2 = ahead2.at(std::copysign(s2, rt2.speed), 1.0);
    for (int a = 0; a < n1; ++a) zone = std::min(zone, zoneDistance(model, ahead1.at(v1[a], t), fp1, p2, fp2));
  }
  return zone;
}

// Fixed-precision text for wait reasons (3 decimals, as std::fixed with precision 3); snprintf
// instead of a stream because the reasons are built every cycle a tractor is held.
std::string fmt(double v) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%.3f", v);
  return std::string(buf, n > 0 ? std::min<std::size_t>(static_cast<std::size_t>(n), sizeof buf - 1) : 0);
}

}  // namespace

std::string toString(CoopStep step) {
  switch (step) {
    case CoopStep::Formation: return "formation";
    case CoopStep::RT1Turning: return "step1_rt1_turning";
    case CoopStep::TurningTogether: return "step2_turning_together";
    case CoopStep::RT2Turning: return "step3_rt2_turning";
    case CoopStep::FormationResumed: return "step4_formation_resumed";
    case CoopStep::Solo: return "solo";
    case CoopStep::Done: return "done";
  }
  return "unknown";
}

double CooperationOptions::zoneLimit() const {
  return model == SafetyModel::Circle ? zone_limit_circle : zone_limit_rectangle;
}

void CooperationOptions::validate(const std::string& name) const {
  requireFinite(name + ".zone_limit_rectangle", zone_limit_rectangle);
  requireFinite(name + ".zone_limit_circle", zone_limit_circle);
  // A rectangle distance is never negative, so a negative limit would never stop anything.
  requireNonNegative(name + ".zone_limit_rectangle", zone_limit_rectangle);
  requireNonNegative(name + ".zone_hysteresis", zone_hysteresis);
  requireNonNegative(name + ".prediction_horizon", prediction_horizon);
  requireFinite(name + ".rt2_d2_limit", rt2_d2_limit);
  requirePositive(name + ".rt1_wait_limit", rt1_wait_limit);
  requireInRange(name + ".parallel_tolerance", parallel_tolerance, 0.0, 1.5707963267948966);
  deadlock.validate(name + ".deadlock");
}

CooperationOptions CooperationOptions::fromYaml(const YamlReader& r, double set_spacing) {
  r.rejectUnknownKeys({"safety_model", "zone_limit_rectangle", "zone_limit_circle", "zone_hysteresis", "prediction_horizon", "rt2_d2_limit",
                       "rt1_wait_limit", "release_rt1_wait_on_zone_block", "parallel_tolerance", "deadlock"});
  CooperationOptions o;
  if (r.has("safety_model")) o.model = parseSafetyModel(r.getString("safety_model"), r.name("safety_model"));
  // Ranges: docs/simulator.md, "Parameter ranges".
  o.zone_limit_rectangle = r.getDoubleIn("zone_limit_rectangle", 0.0, 5.0, o.zone_limit_rectangle);
  o.zone_limit_circle = r.getDoubleIn("zone_limit_circle", 0.0, 5.0, o.zone_limit_circle);
  o.zone_hysteresis = r.getDoubleIn("zone_hysteresis", 0.0, 2.0, o.zone_hysteresis);
  o.prediction_horizon = r.getDoubleIn("prediction_horizon", 0.0, kMaxPredictionHorizon, o.prediction_horizon);
  o.rt2_d2_limit = r.getDoubleIn("rt2_d2_limit", 0.0, 20.0, o.rt2_d2_limit);
  o.rt1_wait_limit = r.getDoubleIn("rt1_wait_limit", 1.0, FormationOptions::kMaxSetSpacing, set_spacing);
  o.release_rt1_wait_on_zone_block = r.getBool("release_rt1_wait_on_zone_block", o.release_rt1_wait_on_zone_block);
  o.parallel_tolerance = r.getDoubleIn("parallel_tolerance", 0.0, 1.5707963267948966, o.parallel_tolerance);
  if (r.has("deadlock")) o.deadlock = DeadlockOptions::fromYaml(r.child("deadlock"));
  o.validate(r.path());
  return o;
}

TurningCooperation::TurningCooperation(const CooperationOptions& options, const FormationOptions& formation,
                                       const TractorFootprint& rt1, const TractorFootprint& rt2)
    : options_(options), fp1_(rt1), fp2_(rt2), formation_(formation), deadlock_(options.deadlock) {
  options_.validate("cooperation");
  fp1_.validate("rt1.footprint");
  fp2_.validate("rt2.footprint");
}

CooperationOutput TurningCooperation::step(double dt, const TractorObservation& rt1, const TractorObservation& rt2) {
  requirePositive("dt", dt);
  rt1.validate("rt1");
  rt2.validate("rt2");

  CooperationOutput out;
  CooperationStatus& st = out.status;
  const double v_max = formation_.options().v_max;
  out.rt1.speed_limit = v_max;
  out.rt2.speed_limit = v_max;

  const double limit = options_.zoneLimit();
  st.zone_limit = limit;
  st.zone_distance = zoneDistance(options_.model, rt1.pose, fp1_, rt2.pose, fp2_);
  st.predicted_zone_distance = st.zone_distance;
  // Candidate speeds for the prediction: the observed one, and the intended one (it leads by the
  // dead time and says where a waiting RT2 would go if let go), except for an RT1 we hold.
  double v1[2] = {rt1.speed, rt1.speed};
  double v2[2] = {rt2.speed, rt2.speed};
  if (!std::isnan(rt1.intended_speed) && !rt1_was_stopped_) v1[1] = rt1.intended_speed;
  if (!std::isnan(rt2.intended_speed)) v2[1] = rt2.intended_speed;
  const ArcExtrapolator ahead1(rt1), ahead2(rt2);
  if (options_.prediction_horizon > 0.0) {
    constexpr int kSamples = 4;  // t = H/4 .. H: 2.5 m of travel at 3.0 km/h over 3 s -> ~0.6 m steps
    // A speed equal to the other candidate gives the same poses: each distinct pose once.
    const int n1 = v1[1] == v1[0] ? 1 : 2;
    const int n2 = v2[1] == v2[0] ? 1 : 2;
    for (int i = 1; i <= kSamples; ++i) {
      const double t = options_.prediction_horizon * i / kSamples;
      Pose2 p1[2], p2[2];
      for (int a = 0; a < n1; ++a) p1[a] = ahead1.at(v1[a], t);
      for (int b = 0; b < n2; ++b) p2[b] = ahead2.at(v2[b], t);
      for (int a = 0; a < n1; ++a) {
        for (int b = 0; b < n2; ++b) {
          st.predicted_zone_distance =
              std::min(st.predicted_zone_distance, zoneDistance(options_.model, p1[a], fp1_, p2[b], fp2_));
        }
      }
    }
  }
  st.robot_distance = (rt1.pose.position() - rt2.pose.position()).norm();
  st.geometry = formationGeometry(rt1.pass_start, rt1.pass_end, rt1.pose.position(), rt2.pose.position());
  const double zone = st.predicted_zone_distance;
  const bool zone_too_close = zone < limit;

  bool stop1 = false;
  bool stop2 = false;
  std::string why1, why2;

  if (rt1.route_done) {
    stop1 = true;
    addReason(why1, "route done");
  }
  if (rt2.route_done) {
    stop2 = true;
    addReason(why2, "route done");
  }

  // Stop-and-wait on the zone distance (steps 1-3 and any time): RT2 yields, with hysteresis so it
  // does not chatter at the limit.
  if (!rt2.route_done) {
    rt2_zone_hold_ = rt2_zone_hold_ ? zone <= limit + options_.zone_hysteresis : zone_too_close;
  } else {
    rt2_zone_hold_ = false;
  }
  if (rt2_zone_hold_) {
    stop2 = true;
    st.rt2_held_by_zone = true;
    addReason(why2, "zone distance " + fmt(st.zone_distance) + " m (predicted " + fmt(zone) + " m) below " +
                        fmt(limit) + " m (" + toString(options_.model) + ")");
  }

  bool formation_now = false;
  if (rt1.route_done && rt2.route_done) {
    st.step = CoopStep::Done;
  } else if (rt1.route_done || rt2.route_done) {
    st.step = CoopStep::Solo;  // the other one drives its plan; only the zone rule applies
  } else {
    const int p1 = routeProgress(rt1);
    const int p2 = routeProgress(rt2);
    const bool same_pass = rt1.pass_index == rt2.pass_index;

    if (p2 > p1) {
      // RT2 must trail: it waits until the leader is ahead again.
      st.step = CoopStep::Solo;
      stop2 = true;
      addReason(why2, "RT2 ahead of the leader RT1");
    } else if (same_pass && !rt1.turning() && !rt2.turning()) {
      st.step = rt1.pass_index == 0 ? CoopStep::Formation : CoopStep::FormationResumed;
      const Eigen::Vector2d u1 = (rt1.pass_end - rt1.pass_start).normalized();
      const Eigen::Vector2d u2 = (rt2.pass_end - rt2.pass_start).normalized();
      formation_now = u1.dot(u2) >= std::cos(options_.parallel_tolerance);
    } else if (same_pass) {
      st.step = rt1.turn_state < 4 ? CoopStep::RT1Turning : CoopStep::TurningTogether;
    } else if (rt1.pass_index == rt2.pass_index + 1 && !rt1.turning()) {
      st.step = CoopStep::RT2Turning;
      // Step 3: RT1 on its next pass waits at d3 - d1 > limit until RT2 is on its next pass too.
      const double progress = st.geometry.rt1_progress;
      if (progress > options_.rt1_wait_limit) {
        if (options_.release_rt1_wait_on_zone_block && st.rt2_held_by_zone) {
          st.rt1_wait_released = true;  // RT2 waits for RT1 to clear: RT1 waiting too would deadlock
        } else {
          stop1 = true;
          addReason(why1, "step 3: d3 - d1 = " + fmt(progress) + " m beyond " + fmt(options_.rt1_wait_limit) +
                              " m, waiting for RT2 to finish its turn");
        }
      }
    } else {
      st.step = CoopStep::RT2Turning;
      stop1 = true;
      addReason(why1, "RT1 more than one pass ahead of RT2");
    }

    // Step 1: RT2 stops near its pass end while RT1 is still on (or just leaving) the same pass,
    // i.e. T_F < 4, the part of RT1's turn that may reverse towards RT2 (T_F 3).
    // Predicted like the zone distance, so that RT2 comes to rest near the limit instead of
    // overshooting it by its dead time and braking distance (2.4 m at 3 km/h with 1.8 s).
    if (same_pass && rt1.turn_state < 4) {
      const double d2 = signedDistanceToPassEnd(rt2.pass_start, rt2.pass_end, rt2.pose.position());
      double d2_predicted = d2;
      for (double v : v2) {
        const Pose2 ahead = ahead2.at(v, options_.prediction_horizon);
        d2_predicted = std::min(d2_predicted, signedDistanceToPassEnd(rt2.pass_start, rt2.pass_end, ahead.position()));
      }
      if (d2_predicted < options_.rt2_d2_limit) {
        stop2 = true;
        addReason(why2, "step 1: d2 = " + fmt(d2) + " m (predicted " + fmt(d2_predicted) + " m) below " +
                            fmt(options_.rt2_d2_limit) + " m while RT1 T_F = " + std::to_string(rt1.turn_state) +
                            " < 4");
      }
    }

    // Deadlock avoidance: RT2 already waiting, RT1 reversing to E (T_F 7) and the zones too close:
    // RT1 abandons the reverse leg and goes on with T_F 8. Once per turn. "Too close" is judged
    // against where the held RT2 comes to rest (its rest_distance), not where it would go if let
    // go: counting its intended speed made RT1 abandon every adjacent reverse leg, although the
    // whole leg leaves 0.61 m there (docs/cooperation.md). Unknown rest distance: the prediction.
    // Judged when the navigator starts the reverse leg (intended speed < 0 while the tractor, dead
    // time behind, still settles to F in T_F 6), not when the tractor itself starts it (T_F 7 in the
    // vehicle view): by then the reverse commands of a whole dead time were in flight and RT1 backed
    // up to 0.6 m into a waiting RT2 after the skip. And judged once per leg (again only when RT2
    // comes to rest anew): re-judged every cycle on a fresh noisy estimate, a leg that keeps 0.11 m
    // above the limit was abandoned in about one run of three (noise seeds 2 and 3).
    const bool reverse_leg = rt1.turn_state == 7 || (rt1.turn_state == 6 && rt1.intended_speed < 0.0);
    if (!reverse_leg || !rt2_was_stopped_) reverse_leg_judged_for_pass_ = -1;
    if (reverse_leg && rt2_was_stopped_ && reverse_leg_judged_for_pass_ != rt1.pass_index &&
        skip_issued_for_pass_ != rt1.pass_index) {
      reverse_leg_judged_for_pass_ = rt1.pass_index;
      if (std::isfinite(rt2.rest_distance)
              ? reverseLegZoneDistance(options_.model, options_.prediction_horizon, st.zone_distance, ahead1, fp1_, v1,
                                       ahead2, fp2_, rt2) < limit
              : zone_too_close) {
        out.rt1.skip_turn_step = true;
        st.skip_issued = true;
        skip_issued_for_pass_ = rt1.pass_index;
      }
    }
  }

  // Formation control only while both drive: a stop would otherwise wind the controller up.
  formation_now = formation_now && !stop1 && !stop2;
  if (formation_now) {
    if (!formation_was_active_) formation_.reset();
    st.formation = formation_.step(dt, st.geometry.longitudinal);
    out.rt1.speed_setpoint = st.formation.v1;
    out.rt2.speed_setpoint = st.formation.v2;
  }
  st.formation_active = formation_now;
  formation_was_active_ = formation_now;

  out.rt1.stop = stop1;
  out.rt2.stop = stop2;
  out.rt1.wait_reason = why1;
  out.rt2.wait_reason = why2;
  rt2_was_stopped_ = stop2;
  rt1_was_stopped_ = stop1;

  // Deadlock detector: neither tractor moved for the timeout -> fail loudly.
  const bool dead = deadlock_.update(dt, rt1.pose.position(), rt2.pose.position(), rt1.route_done, rt2.route_done);
  st.still_time = deadlock_.stillTime();
  if (dead) {
    st.deadlocked = true;
    std::string msg = "deadlock: neither tractor moved more than " + fmt(options_.deadlock.move_epsilon) + " m for " +
                      fmt(deadlock_.stillTime()) + " s (" + toString(st.step) + ", RT1 pass " +
                      std::to_string(rt1.pass_index) + " T_F " + std::to_string(rt1.turn_state) + " at (" +
                      fmt(rt1.pose.x) + ", " + fmt(rt1.pose.y) + ") waiting: '" + why1 + "', RT2 pass " +
                      std::to_string(rt2.pass_index) + " T_F " + std::to_string(rt2.turn_state) + " at (" +
                      fmt(rt2.pose.x) + ", " + fmt(rt2.pose.y) + ") waiting: '" + why2 +
                      "', zone distance " + fmt(st.zone_distance) + " m)";
    if (rt1.route_done && !rt2.route_done && st.rt2_held_by_zone) {
      msg += ": RT1 finished inside RT2's way; its route must end clear of RT2's last pass";
    }
    if (options_.deadlock.throw_on_deadlock) throw DeadlockError(msg);
    out.rt1.stop = true;
    out.rt2.stop = true;
    out.rt1.speed_setpoint.reset();
    out.rt2.speed_setpoint.reset();
    addReason(out.rt1.wait_reason, msg);
    addReason(out.rt2.wait_reason, msg);
  }
  st.rt1_wait_reason = out.rt1.wait_reason;
  st.rt2_wait_reason = out.rt2.wait_reason;
  return out;
}

}  // namespace tractor_coop
