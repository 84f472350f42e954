#include "tractor_coop_core/control/RouteFollower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {
constexpr double kTimeEps = 1e-9;
constexpr double kMovingSpeed = 0.05;  // m/s: below this the travel direction comes from the plan
constexpr double kStoppedSpeed = 1e-3;  // m/s: the vehicle model counts as standing still

VehicleParams withoutDeadTime(VehicleParams p) {
  p.dead_time = 0.0;
  return p;
}

void validateRoute(const TractorRoute& route) {
  if (route.segments.empty()) failInput("route " + route.tractor_id + ".segments", "<empty>", "needs a segment");
  for (std::size_t k = 0; k < route.segments.size(); ++k) {
    const Segment& seg = route.segments[k];
    auto sname = [&] { return "route " + route.tractor_id + ".segments[" + std::to_string(k) + "]"; };
    if (seg.points.empty()) failInput(sname() + ".points", "<empty>", "needs at least one point");
    for (std::size_t i = 0; i < seg.points.size(); ++i) {
      const TrajectoryPoint& q = seg.points[i];
      const bool finite = std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.yaw) &&
                          std::isfinite(q.curvature) && std::isfinite(q.s) && std::isfinite(q.speed);
      const bool ok = finite && q.speed >= 0.0 && q.turn_state >= 0 && q.turn_state <= 9 &&
                      (i == 0 || q.s >= seg.points[i - 1].s);
      if (ok) continue;  // names are built only for the error message (routes have 1e4+ points)
      const std::string pname = sname() + ".points[" + std::to_string(i) + "]";
      requireFinite(pname + ".x", q.x);
      requireFinite(pname + ".y", q.y);
      requireFinite(pname + ".yaw", q.yaw);
      requireFinite(pname + ".curvature", q.curvature);
      requireFinite(pname + ".s", q.s);
      requireNonNegative(pname + ".speed", q.speed);
      if (q.turn_state < 0 || q.turn_state > 9) {
        failInput(pname + ".turn_state", std::to_string(q.turn_state), "must be 0 (working) or 1..9");
      }
      failInput(pname + ".s", formatValue(q.s),
                "must not be below the previous point's s = " + formatValue(seg.points[i - 1].s));
    }
  }
}
}  // namespace

RouteFollower::RouteFollower(const TractorRoute& route, const VehicleParams& vehicle, const TrackerParams& tracker)
    : route_(&route),
      vehicle_(vehicle),
      params_(tracker),
      cmd_tracker_(tracker),
      veh_tracker_(tracker),
      model_delayed_(vehicle, Pose2{}),
      model_ahead_(withoutDeadTime(vehicle), Pose2{}),
      compensation_delay_(tracker.dead_time_compensation ? vehicle.dead_time : 0.0),
      speed_limit_(std::numeric_limits<double>::infinity()),
      speed_setpoint_(std::numeric_limits<double>::quiet_NaN()) {
  validateRoute(route);
  leg_ = legAt(0, 0);
  has_next_ = nextLeg(leg_, &next_leg_);
  stop_at_end_ = !has_next_ || next_leg_.direction != leg_.direction;
  cmd_tracker_.setPath(route.segments[0], leg_.first, leg_.last);
  if (has_next_ && !stop_at_end_) {
    cmd_tracker_.setContinuation(route.segments[next_leg_.segment], next_leg_.begin, next_leg_.last);
  }
  vleg_ = leg_;
  veh_tracker_.setPath(route.segments[0], vleg_.first, vleg_.last);
}

RouteFollower::Leg RouteFollower::legAt(std::size_t segment, std::size_t begin) const {
  const auto& pts = route_->segments[segment].points;
  Leg l;
  l.segment = segment;
  l.begin = begin;
  l.turn_state = pts[begin].turn_state;
  l.direction = pts[begin].direction;
  std::size_t end = begin + 1;
  while (end < pts.size() && pts[end].turn_state == l.turn_state && pts[end].direction == l.direction) ++end;
  l.end = end;
  // The piece from the previous point belongs to this leg: it is driven under this leg's flag.
  l.first = begin > 0 ? begin - 1 : begin;
  l.last = end - 1;
  return l;
}

bool RouteFollower::nextLeg(const Leg& leg, Leg* next) const {
  if (leg.end < route_->segments[leg.segment].points.size()) {
    *next = legAt(leg.segment, leg.end);
    return true;
  }
  if (leg.segment + 1 < route_->segments.size()) {
    *next = legAt(leg.segment + 1, 0);
    return true;
  }
  return false;
}

void RouteFollower::enterLeg(Leg leg, bool seek) {
  if (leg.direction != leg_.direction) steer_first_ = true;
  leg_ = leg;
  has_next_ = nextLeg(leg_, &next_leg_);
  stop_at_end_ = !has_next_ || next_leg_.direction != leg_.direction;
  cmd_tracker_.setPath(route_->segments[leg.segment], leg.first, leg.last);
  if (has_next_ && !stop_at_end_) {
    cmd_tracker_.setContinuation(route_->segments[next_leg_.segment], next_leg_.begin, next_leg_.last);
  }
  if (seek) cmd_tracker_.seekNearest(predicted_);
  // The tractor gets there dead_time later; queue the switch of the vehicle view.
  if (ev_count_ == events_.size()) {
    vleg_ = events_[ev_head_].leg;
    ev_head_ = (ev_head_ + 1) % events_.size();
    --ev_count_;
  }
  events_[(ev_head_ + ev_count_) % events_.size()] = {time_ + compensation_delay_, leg};
  ++ev_count_;
}

void RouteFollower::setSpeedLimit(double speed) {
  if (std::isnan(speed) || speed < 0.0) failInput("speed limit", formatValue(speed), "must be >= 0 (inf: none)");
  speed_limit_ = speed;
}

void RouteFollower::setSpeedSetpoint(double speed) {
  if (!std::isnan(speed)) requireNonNegative("speed setpoint", speed);
  speed_setpoint_ = speed;
}

bool RouteFollower::skipTurnStep() {
  if (finished_ || leg_.turn_state == kWorking) return false;
  const TurnState from = leg_.turn_state;
  Leg l = leg_;
  Leg next;
  while (nextLeg(l, &next)) {
    if (next.turn_state != from) {
      enterLeg(next, true);
      return true;
    }
    l = next;
  }
  return false;
}

void RouteFollower::updatePass(const Pose2& estimate) {
  const auto& segs = route_->segments;
  std::size_t k = vleg_.segment;
  if (segs[k].kind != Segment::Kind::Pass) {
    std::size_t j = k;
    while (j < segs.size() && segs[j].kind != Segment::Kind::Pass) ++j;
    if (j == segs.size()) {
      j = k;
      while (j > 0 && segs[j].kind != Segment::Kind::Pass) --j;
    }
    k = j;
  }
  pass_segment_ = k;
  const auto& pts = segs[k].points;
  pass_start_ = {pts.front().x, pts.front().y};
  pass_end_ = {pts.back().x, pts.back().y};
  const Eigen::Vector2d along = pass_end_ - pass_start_;
  const double len = along.norm();
  d_end_ = len > 0.0 ? (pass_end_ - estimate.position()).dot(along / len) : (pass_end_ - estimate.position()).norm();
}

void RouteFollower::updateVehicleView(const Pose2& estimate) {
  while (ev_count_ > 0 && events_[ev_head_].time <= time_ + kTimeEps) {
    vleg_ = events_[ev_head_].leg;
    veh_tracker_.setPath(route_->segments[vleg_.segment], vleg_.first, vleg_.last);
    ev_head_ = (ev_head_ + 1) % events_.size();
    --ev_count_;
  }
  veh_tracker_.project(estimate);
  updatePass(estimate);
}

FollowerCommand RouteFollower::update(const Pose2& estimate, double dt) {
  // Checked before naming: no strings (heap) on the per-step path when all is well.
  if (!std::isfinite(estimate.x + estimate.y + estimate.yaw)) {
    requireFinite("pose estimate.x", estimate.x);
    requireFinite("pose estimate.y", estimate.y);
    requireFinite("pose estimate.yaw", estimate.yaw);
  }
  if (!initialised_) {
    model_delayed_.reset(estimate);
    model_ahead_.reset(estimate);
    initialised_ = true;
  } else {
    if (!(dt >= 0.0) || !std::isfinite(dt)) requireNonNegative("follower dt", dt);
    model_delayed_.step(dt);
    model_ahead_.step(dt);
    time_ += dt;
  }

  // Smith predictor: the estimate moved on by what the model says happens over the next dead_time.
  if (params_.dead_time_compensation) {
    const Pose2 md = model_delayed_.pose();
    const Pose2 mu = model_ahead_.pose();
    const double c = std::cos(md.yaw), s = std::sin(md.yaw);
    const double dx = mu.x - md.x, dy = mu.y - md.y;
    const Eigen::Vector2d rel(c * dx + s * dy, -s * dx + c * dy);
    const Eigen::Vector2d p = estimate.toMap(rel);
    predicted_ = {p.x(), p.y(), wrapNear(estimate.yaw + (mu.yaw - md.yaw))};
  } else {
    predicted_ = estimate;
  }

  updateVehicleView(estimate);

  const double v_ahead = model_ahead_.speed();
  const double speed_now = std::abs(v_ahead);
  const PathProjection* proj = &cmd_tracker_.project(predicted_, speed_now);
  if (!finished_) {
    const bool reached = stop_at_end_ ? proj->remaining <= params_.end_tolerance : proj->remaining <= 0.0;
    if (reached) {
      if (has_next_) {
        enterLeg(next_leg_, false);
        proj = &cmd_tracker_.project(predicted_, speed_now);
      } else {
        finished_ = true;
      }
    }
  }

  // Steering: the direction of actual travel decides the sign of the law (it matters after a skip).
  const double travel = speed_now > kMovingSpeed ? (v_ahead > 0.0 ? 1.0 : -1.0) : directionSign(leg_.direction);
  const double kmax = vehicle_.maxPlantCurvature();
  const double kappa = std::clamp(cmd_tracker_.steer(travel), -kmax, kmax);

  // Speed: plan (or formation setpoint on passes), capped, slowed into stops.
  double v = proj->speed_ref;
  if (leg_.turn_state == kWorking && !std::isnan(speed_setpoint_)) v = speed_setpoint_;
  v = std::min({v, speed_limit_, vehicle_.robot_max_speed});
  if (stop_at_end_ && !finished_) {
    // Anticipate the speed lag: the model is still moving for about one time constant.
    const double d = proj->remaining - speed_now * vehicle_.speed_time_constant;
    v = std::min(v, std::sqrt(2.0 * params_.stop_decel * std::max(d, 0.0)));
    if (proj->remaining > params_.end_tolerance) {
      v = std::max(v, std::min({params_.creep_speed, speed_limit_, vehicle_.robot_max_speed}));
    }
  }
  if (steer_first_) {
    if (std::abs(model_ahead_.curvature() - kappa) <= params_.steer_ready_tolerance) {
      steer_first_ = false;
    } else {
      v = 0.0;
    }
  }
  if (stopped_ || finished_) v = 0.0;

  last_cmd_ = {kappa, v * directionSign(leg_.direction)};
  model_delayed_.command(last_cmd_.curvature, last_cmd_.speed);
  model_ahead_.command(last_cmd_.curvature, last_cmd_.speed);
  done_ = finished_ && ev_count_ == 0 && std::abs(model_delayed_.speed()) < kStoppedSpeed;
  return last_cmd_;
}

}  // namespace tractor_coop
