#include "tractor_coop_core/vehicle/VehiclePlant.hpp"

#include <algorithm>
#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {
// Times closer than this are the same instant: plant time is a sum of step sizes, so a dead time
// that is a whole number of steps lands within rounding of a step boundary.
constexpr double kTimeEps = 1e-9;
// With a zero speed command, below this the brakes hold the tractor (a first-order lag alone only
// approaches zero), m/s.
constexpr double kStandstillSpeed = 0.01;

// sin(x) / x. Per sub-step |x| = |curvature * ds| / 2 is below 0.01, where the series is exact to
// rounding (next term x^6 / 5040 < 2e-16), saving a sine per step.
double sinc(double x) {
  const double x2 = x * x;
  return std::abs(x) < 1e-2 ? 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0) : std::sin(x) / x;
}
}  // namespace

VehiclePlant::VehiclePlant(const VehicleParams& params, const Pose2& start) : params_(params), pose_(start) {
  params_.validate("vehicle");
  requireFinite("start.x", start.x);
  requireFinite("start.y", start.y);
  requireFinite("start.yaw", start.yaw);
  max_curvature_ = params_.maxPlantCurvature();
  // Room for commands at 100 Hz over the dead time, so the usual 10-50 Hz loops never grow it.
  pending_.resize(static_cast<std::size_t>(std::ceil(params_.dead_time / 0.01)) + 4);
}

void VehiclePlant::reset(const Pose2& pose) {
  pose_ = pose;
  speed_ = steer_ = tan_steer_ = 0.0;
  active_curvature_ = active_speed_ = 0.0;
  head_ = count_ = 0;
  estop_ = false;
}

double VehiclePlant::curvature() const { return params_.steer_gain * tan_steer_ / params_.wheelbase; }

void VehiclePlant::pushCommand(const Command& c) {
  if (count_ > 0) {
    Command& last = pending_[(head_ + count_ - 1) % pending_.size()];
    if (std::abs(last.stamp - c.stamp) <= kTimeEps) {
      last = c;
      return;
    }
  }
  if (count_ == pending_.size()) {
    std::vector<Command> bigger(pending_.size() * 2);
    for (std::size_t i = 0; i < count_; ++i) bigger[i] = pending_[(head_ + i) % pending_.size()];
    pending_.swap(bigger);
    head_ = 0;
  }
  pending_[(head_ + count_) % pending_.size()] = c;
  ++count_;
}

void VehiclePlant::command(double curvature, double speed) {
  // Checked before naming: the per-step path must not build strings (heap) when all is well.
  if (!std::isfinite(curvature)) requireFinite("curvature command", curvature);
  if (!std::isfinite(speed)) requireFinite("speed command", speed);
  pushCommand({time_, curvature, speed});
}

void VehiclePlant::activateDue() {
  while (count_ > 0 && pending_[head_].stamp + params_.dead_time <= time_ + kTimeEps) {
    active_curvature_ = pending_[head_].curvature;
    active_speed_ = pending_[head_].speed;
    head_ = (head_ + 1) % pending_.size();
    --count_;
  }
}

void VehiclePlant::step(double dt) {
  if (!(dt >= 0.0) || !std::isfinite(dt)) requireNonNegative("step dt", dt);
  const double t_end = time_ + dt;
  for (;;) {
    activateDue();
    double t_next = std::min(t_end, time_ + kMaxSubstep);
    if (count_ > 0) t_next = std::min(t_next, pending_[head_].stamp + params_.dead_time);
    if (t_end - time_ <= kTimeEps) break;
    if (t_next - time_ <= kTimeEps) t_next = std::min(t_end, time_ + kTimeEps * 2.0);
    integrate(t_next - time_);
    time_ = t_next;
  }
  time_ = t_end;
}

void VehiclePlant::integrate(double h) {
  const VehicleParams& p = params_;
  // Steering: the commanded curvature maps to a wheel angle, reached at most at max_steer_rate.
  const double kappa_cmd = std::clamp(active_curvature_, -max_curvature_, max_curvature_);
  const double steer_target =
      std::clamp(std::atan(kappa_cmd * p.wheelbase / p.steer_gain), -p.max_steer_angle, p.max_steer_angle);
  const double tan0 = tan_steer_;
  if (steer_ != steer_target) {
    const double max_change = p.max_steer_rate * h;
    const double diff = steer_target - steer_;
    steer_ = std::abs(diff) <= max_change ? steer_target : steer_ + std::copysign(max_change, diff);
    tan_steer_ = std::tan(steer_);
  }
  const double kappa_mean = p.steer_gain * 0.5 * (tan0 + tan_steer_) / p.wheelbase;

  // Speed: first-order lag towards the command (exact exponential), bounded by accel / decel limits.
  const double v0 = speed_;
  double v1;
  if (estop_) {
    v1 = v0 > 0.0 ? std::max(0.0, v0 - p.max_decel * h) : std::min(0.0, v0 + p.max_decel * h);
  } else {
    if (h != cached_h_) {
      cached_h_ = h;
      cached_decay_ = std::exp(-h / p.speed_time_constant);
    }
    const double target = std::clamp(active_speed_, -p.max_speed, p.max_speed);
    v1 = target + (v0 - target) * cached_decay_;
    const bool speeding_up = std::abs(v1) > std::abs(v0) && v0 * v1 >= 0.0;
    const double max_dv = (speeding_up ? p.max_accel : p.max_decel) * h;
    v1 = v0 + std::clamp(v1 - v0, -max_dv, max_dv);
    if (target == 0.0 && std::abs(v1) < kStandstillSpeed) v1 = 0.0;
  }
  speed_ = v1;
  const double ds = 0.5 * (v0 + v1) * h;  // signed distance along body x

  // Pose: exact arc (chord form) for the mean curvature over the sub-step.
  const double dyaw = kappa_mean * ds;
  const double chord = ds * sinc(0.5 * dyaw);
  const double mid = pose_.yaw + 0.5 * dyaw;
  pose_.x += chord * std::cos(mid);
  pose_.y += chord * std::sin(mid);
  pose_.yaw = wrapNear(pose_.yaw + dyaw);
  odometer_ += std::abs(ds);
}

}  // namespace tractor_coop
