#include "tractor_coop_core/control/PathTracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
constexpr double kDegenerate2 = 1e-12;  // squared length below which a piece has no direction, m^2
}  // namespace

void TrackerParams::validate(const std::string& name) const {
  const std::string p = name.empty() ? "" : name + ".";
  requirePositive(p + "bandwidth", bandwidth);
  requirePositive(p + "damping", damping);
  requireInRange(p + "max_approach_angle", max_approach_angle, 0.05, 1.5);
  requireNonNegative(p + "curvature_preview_time", curvature_preview_time);
  requirePositive(p + "stop_decel", stop_decel);
  requireNonNegative(p + "creep_speed", creep_speed);
  requirePositive(p + "end_tolerance", end_tolerance);
  requirePositive(p + "steer_ready_tolerance", steer_ready_tolerance);
}

TrackerParams TrackerParams::fromYaml(const YamlReader& tractor) {
  const YamlReader r = tractor.child("tracker");
  r.rejectUnknownKeys({"bandwidth", "damping", "max_approach_angle_deg", "curvature_preview_time",
                       "dead_time_compensation", "stop_decel", "creep_speed", "end_tolerance",
                       "steer_ready_tolerance"});
  TrackerParams t;
  // Bounds of a tracker that still follows a 2.2 m swath (docs/simulator.md, "Parameter ranges").
  // Above 1.5 1/m the lateral loop asks for more than the steering actuator follows and oscillates.
  t.bandwidth = r.getDoubleIn("bandwidth", 0.05, 1.5);
  t.damping = r.getDoubleIn("damping", 0.3, 3.0);
  t.max_approach_angle = r.getDoubleIn("max_approach_angle_deg", 3.0, 85.0) * kDegToRad;
  t.curvature_preview_time = r.getDoubleIn("curvature_preview_time", 0.0, 5.0);
  t.dead_time_compensation = r.getBool("dead_time_compensation", true);
  t.stop_decel = r.getDoubleIn("stop_decel", 0.05, 2.0);
  t.creep_speed = r.getDoubleIn("creep_speed", 0.0, 0.5);
  t.end_tolerance = r.getDoubleIn("end_tolerance", 0.005, 1.0);
  t.steer_ready_tolerance = r.getDoubleIn("steer_ready_tolerance", 0.001, 0.5);
  t.validate(r.path());
  return t;
}

PathTracker::PathTracker(const TrackerParams& params) : params_(params) {
  params_.validate("tracker");
  // Cascade: desired heading error = -atan(k_lateral * e), heading loop gain k_heading. Linearised,
  // e'' + k_heading e' + k_heading k_lateral e = 0 per metre travelled: omega^2 and 2 zeta omega.
  k_heading_ = 2.0 * params_.damping * params_.bandwidth;
  k_lateral_ = params_.bandwidth / (2.0 * params_.damping);
}

void PathTracker::setPath(const Segment& segment) {
  if (segment.points.empty()) failInput("segment.points", "<empty>", "a tracked segment needs at least one point");
  setPath(segment, 0, segment.points.size() - 1);
}

void PathTracker::setPath(const Segment& segment, std::size_t first, std::size_t last) {
  if (last >= segment.points.size() || first > last) {
    failInput("tracked stretch", std::to_string(first) + ".." + std::to_string(last),
              "must lie within the segment's " + std::to_string(segment.points.size()) + " points");
  }
  segment_ = &segment;
  first_ = first;
  last_ = last;
  index_ = first;
  cont_ = nullptr;
  proj_ = PathProjection{};
  proj_.index = first;
}

void PathTracker::setContinuation(const Segment& next, std::size_t first, std::size_t last) {
  if (last >= next.points.size() || first > last) {
    failInput("continuation stretch", std::to_string(first) + ".." + std::to_string(last),
              "must lie within the segment's " + std::to_string(next.points.size()) + " points");
  }
  cont_ = &next;
  cont_first_ = first;
  cont_last_ = last;
}

bool PathTracker::degenerate(std::size_t i) const {
  const auto& a = segment_->points[i];
  const auto& b = segment_->points[i + 1];
  const double dx = b.x - a.x, dy = b.y - a.y;
  return dx * dx + dy * dy < kDegenerate2;
}

double PathTracker::pieceParameter(std::size_t i, const Eigen::Vector2d& p) const {
  const auto& a = segment_->points[i];
  const auto& b = segment_->points[i + 1];
  const double dx = b.x - a.x, dy = b.y - a.y;
  return ((p.x() - a.x) * dx + (p.y() - a.y) * dy) / (dx * dx + dy * dy);
}

void PathTracker::seekNearest(const Pose2& pose) {
  if (!segment_) return;
  const Eigen::Vector2d p = pose.position();
  std::size_t best = first_;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = first_; i < last_; ++i) {
    if (degenerate(i)) continue;
    const double t = std::clamp(pieceParameter(i, p), 0.0, 1.0);
    const auto& a = segment_->points[i];
    const auto& b = segment_->points[i + 1];
    const double fx = a.x + t * (b.x - a.x) - p.x(), fy = a.y + t * (b.y - a.y) - p.y();
    const double d2 = fx * fx + fy * fy;
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  index_ = best;
}

double PathTracker::previewCurvature(double s_ahead) const {
  const auto& pts = segment_->points;
  if (cont_ && s_ahead > pts[last_].s) {
    // Bounded walk: the preview distance is a few point spacings.
    const auto& c = cont_->points;
    const double target = c[cont_first_].s + (s_ahead - pts[last_].s);
    std::size_t j = cont_first_;
    while (j < cont_last_ && c[j].s < target) ++j;
    return c[j].curvature;
  }
  std::size_t j = std::min(index_ + 1, last_);
  while (j < last_ && pts[j].s < s_ahead) ++j;
  return pts[j].curvature;
}

const PathProjection& PathTracker::project(const Pose2& pose, double speed) {
  if (!segment_) failInput("path tracker", "<no path>", "setPath() must be called before project()");
  const auto& pts = segment_->points;
  const Eigen::Vector2d p = pose.position();

  // Move the kept piece forward past pieces already left behind, else back over pieces not reached.
  std::size_t i = index_;
  bool moved = false;
  while (i + 1 < last_ && (degenerate(i) || pieceParameter(i, p) > 1.0)) {
    ++i;
    moved = true;
  }
  if (!moved) {
    while (i > first_ && i < last_ && (degenerate(i) || pieceParameter(i, p) < 0.0) &&
           (degenerate(i - 1) || pieceParameter(i - 1, p) < 1.0)) {
      --i;
    }
  }
  index_ = i;

  PathProjection& r = proj_;
  r.index = i;
  if (first_ == last_ || degenerate(i)) {
    // No direction from the geometry: use the point's own heading and direction.
    const auto& b = pts[std::min(i + 1, last_)];
    const double sgn = directionSign(b.direction);
    const Eigen::Vector2d body(std::cos(b.yaw), std::sin(b.yaw));
    const Eigen::Vector2d rel = p - Eigen::Vector2d(b.x, b.y);
    const double along = sgn * rel.dot(body);
    r.s = b.s + along;
    r.lateral_error = -rel.x() * body.y() + rel.y() * body.x();
    r.yaw_ref = b.yaw;
    r.speed_ref = b.speed;
    r.turn_state = b.turn_state;
    r.direction = b.direction;
  } else {
    const auto& a = pts[i];
    const auto& b = pts[i + 1];
    double t = pieceParameter(i, p);
    const double t_in = std::clamp(t, 0.0, 1.0);
    if (!(i == first_ && t < 0.0) && !(i + 1 == last_ && t > 1.0)) t = t_in;  // extend only at the ends
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len = std::sqrt(dx * dx + dy * dy);
    const double ds = b.s > a.s ? b.s - a.s : len;
    r.s = a.s + t * ds;
    // Body x axis along the path: the travel tangent, flipped on reverse pieces.
    const double sgn = directionSign(b.direction);
    const double bx = sgn * dx / len, by = sgn * dy / len;
    const double ex = p.x() - (a.x + t * dx), ey = p.y() - (a.y + t * dy);
    r.lateral_error = -ex * by + ey * bx;
    r.yaw_ref = wrapNear(a.yaw + t_in * wrapNear(b.yaw - a.yaw));
    r.speed_ref = std::max(a.speed, b.speed);
    r.turn_state = b.turn_state;
    r.direction = b.direction;
  }
  r.heading_error = wrapNear(pose.yaw - r.yaw_ref);
  r.remaining = pts[last_].s - r.s;
  r.curvature_ref = previewCurvature(r.s + std::abs(speed) * params_.curvature_preview_time);
  return r;
}

double PathTracker::steer(double travel_sign) const {
  const double sgn = travel_sign < 0.0 ? -1.0 : 1.0;
  const double e = proj_.lateral_error;
  const double kr = proj_.curvature_ref;
  // Feed-forward that keeps the error constant on a curved path (exact for the kinematic model).
  const double ff = kr * std::cos(proj_.heading_error) / std::max(1.0 - kr * e, 0.2);
  // Reversing flips the sign of the heading that closes a lateral error and of the heading loop.
  const double desired = -sgn * std::clamp(std::atan(k_lateral_ * e), -params_.max_approach_angle,
                                           params_.max_approach_angle);
  return ff - sgn * k_heading_ * wrapNear(proj_.heading_error - desired);
}

double PathTracker::steer(const Pose2& pose) {
  project(pose);
  return steer(directionSign(proj_.direction));
}

}  // namespace tractor_coop
